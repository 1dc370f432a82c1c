"""Look inside a trained 2-level HAC agent: one greedy episode, subgoal by subgoal.

:meth:`hrl_edu.hac.HAC.run_episode` reports an episode's success and the share of subgoals reached;
to tell *why* a task is not learned we also need where each subgoal was, where level 0 started and
ended its attempt, and what the env did meanwhile (was the causal button pressed?). :func:`greedy_trace`
replays HAC's greedy evaluation (no noise, no subgoal tests, the top level proposing until the env's
time limit, as ``eval_until_timeout``) written out for two levels, and records every attempt. It makes
the same calls in the same order as ``run_episode(train=False)``, so on the same reset seed it plays the
same episode (``tests/test_trace.py`` checks steps, success and subgoal hits against it).

    from hrl_edu import train, trace
    run = train.load_run("data/runs/learn_ant_s0")
    env = run.make_env()
    ep = trace.greedy_trace(run.agent, env, seed=0)
    ep["is_success"], ep["hit_rate"], ep["attempts"][0]["start"], ep["attempts"][0]["subgoal"]

Per attempt (one subgoal given to level 0): ``subgoal (U,)``; ``start`` and ``end`` = ``project_to_subgoal``
of the state before and after (U,); ``steps`` used (<= H_0); ``reached`` (level 0's subgoal test
passed at its last step); ``first_step`` (env steps before it). Per episode: ``goal`` (the task goal),
``steps``, ``is_success``,
``hit_rate`` (reached / attempts), ``attempts`` and, for each name in ``probes``, the value
``probes[name](env)`` after every env step (a list, one entry per step).
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

__all__ = ["greedy_trace", "summarise"]


def greedy_trace(agent, env: gym.Env, seed: int | None = None,
                 probes: dict[str, Callable[[gym.Env], object]] | None = None) -> dict:
    """Play one greedy episode of a 2-level :class:`hrl_edu.hac.HAC` ``agent`` on ``env`` and record each subgoal."""
    cfg = agent.config
    if cfg.levels != 2:
        raise ValueError(f"greedy_trace follows 2-level HAC only; this agent has {cfg.levels} levels")
    low, top = agent.levels
    probes = dict(probes or {})
    obs, _ = env.reset(seed=seed)
    goal = np.asarray(obs["desired_goal"])
    state = obs["observation"]
    limited = getattr(env.spec, "max_episode_steps", None) is not None
    top_unbounded = cfg.eval_until_timeout and limited
    steps, done, goal_reached, info = 0, False, False, {}
    attempts: list[dict] = []
    seen = {name: [] for name in probes}
    n_top = 0
    while True:
        subgoal = top.learner.act(state, goal, False)  # the top level proposes (greedy)
        start = np.asarray(agent.project(state), np.float64).copy()
        first, used, reached = steps, 0, False
        while True:  # level 0 pursues the subgoal for at most H_0 actions
            action = low.learner.act(state, subgoal, False)
            obs, _, terminated, truncated, info = env.step(action.astype(agent.action_dtype, copy=False))
            steps += 1
            used += 1
            state = obs["observation"]
            for name, probe in probes.items():
                seen[name].append(probe(env))
            goal_reached = agent.top_reward(obs["achieved_goal"], goal, None) == 0.0
            reached = low.reward_fn(agent.project(state), subgoal) == 0.0
            done = bool(terminated or truncated)
            if done or used >= low.H or reached or goal_reached:
                break
        n_top += 1
        attempts.append({
            "subgoal": np.asarray(subgoal, np.float64).copy(),
            "start": start,
            "end": np.asarray(agent.project(state), np.float64).copy(),
            "steps": used,
            "reached": bool(reached),
            "first_step": first,
        })
        if done or goal_reached or (n_top >= top.H and not top_unbounded):
            break
    hits = sum(a["reached"] for a in attempts)
    return {
        "goal": goal.astype(np.float64).copy(),
        "steps": steps,
        "is_success": float(info.get("is_success", 0.0)),
        "hit_rate": hits / len(attempts),
        "attempts": attempts,
        **seen,
    }


def summarise(episodes: list[dict], dims=None, threshold=None) -> dict:
    """Means over traced episodes: ``success``, ``hit_rate`` (over all attempts), ``attempts`` per episode,
    ``subgoal_distance`` (mean Euclidean distance from an attempt's start to its subgoal), ``moved`` (mean
    distance from start to end) and ``closer`` (mean reduction of the distance to the subgoal over an attempt;
    > 0 means level 0 heads towards its subgoals). Distances use the subgoal coordinates ``dims`` (a slice or
    index list; default all), e.g. ``slice(0, 2)`` for the ant's xy. With the subgoal ``threshold`` (U,) also
    ``dim_hit``: per subgoal dimension, the share of attempts that ended within its threshold."""
    att = [a for ep in episodes for a in ep["attempts"]]
    d = slice(None) if dims is None else dims
    dist = np.array([np.linalg.norm((a["subgoal"] - a["start"])[d]) for a in att])
    left = np.array([np.linalg.norm((a["subgoal"] - a["end"])[d]) for a in att])
    moved = np.array([np.linalg.norm((a["end"] - a["start"])[d]) for a in att])
    extra = {}
    if threshold is not None:
        thr = np.asarray(threshold, np.float64)
        within = np.array([np.abs(a["end"] - a["subgoal"]) < thr for a in att])
        extra["dim_hit"] = within.mean(axis=0).tolist()
    return {
        "episodes": len(episodes),
        "success": float(np.mean([ep["is_success"] for ep in episodes])),
        "hit_rate": float(np.mean([a["reached"] for a in att])),
        "attempts": len(att) / len(episodes),
        "subgoal_distance": float(dist.mean()),
        "moved": float(moved.mean()),
        "closer": float((dist - left).mean()),
        **extra,
    }
