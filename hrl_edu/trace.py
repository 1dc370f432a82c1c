"""Look inside a trained 2-level HAC agent: one greedy episode, subgoal by subgoal.

:meth:`hrl_edu.hac.HAC.run_episode` reports an episode's success and the share of subgoals reached;
to tell *why* a task is not learned we also need where each subgoal was, where level 0 started and
ended its attempt, and what the env did meanwhile (was the causal button pressed?). :func:`greedy_trace`
records every attempt of HAC's own greedy evaluation for two levels, listening at the agent's seams, so
it is exactly the episode ``run_episode(train=False)`` plays (``tests/test_trace.py`` checks steps,
success and subgoal hits against it).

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

__all__ = ["cos_to_goal", "greedy_trace", "segment_crosses_box", "summarise", "walk_summary"]


def greedy_trace(agent, env: gym.Env, seed: int | None = None,
                 probes: dict[str, Callable[[gym.Env], object]] | None = None) -> dict:
    """Play one greedy episode of a 2-level :class:`hrl_edu.hac.HAC` ``agent`` on ``env`` and record each subgoal.

    The episode is HAC's own ``run_episode(train=False)``: the recorder only listens, through the agent's two
    seams (``_lower_goal``, called when the top level hands level 0 a subgoal, and ``_step_env``, every
    primitive step), wrapped on this instance for the one episode and restored after.
    """
    cfg = agent.config
    if cfg.levels != 2:
        raise ValueError(f"greedy_trace follows 2-level HAC only; this agent has {cfg.levels} levels")
    low = agent.levels[0]
    probes = dict(probes or {})
    seen = {name: [] for name in probes}
    attempts: list[dict] = []
    counter = {"steps": 0}
    lower_goal, step_env = agent._lower_goal, agent._step_env

    def close_attempt():
        if attempts and "end" not in attempts[-1]:
            a = attempts[-1]
            a["end"] = np.asarray(agent._sub, np.float64).copy()
            a["steps"] = counter["steps"] - a["first_step"]
            a["reached"] = bool(low.reward_fn(agent._sub, a["goal_for_level0"]) == 0.0)
            del a["goal_for_level0"]

    def on_lower_goal(level, action, start):
        close_attempt()
        goal = lower_goal(level, action, start)
        # "subgoal" is the point level 0 is sent to (for relative subgoals: start + offset), "action" what
        # the top level output
        attempts.append({"subgoal": np.asarray(goal, np.float64).copy(), "action": np.asarray(action, np.float64).copy(),
                         "start": np.asarray(start, np.float64).copy(), "first_step": counter["steps"],
                         "goal_for_level0": np.asarray(goal).copy()})
        return goal

    def on_step(action):
        step_env(action)
        counter["steps"] += 1
        for name, probe in probes.items():
            seen[name].append(probe(env))

    agent._lower_goal, agent._step_env = on_lower_goal, on_step
    try:
        stats = agent.run_episode(env, train=False, seed=seed)
        close_attempt()
    finally:
        del agent._lower_goal, agent._step_env  # back to the class's methods
    obs_goal = np.asarray(agent._goals[-1], np.float64).copy()
    hits = sum(a["reached"] for a in attempts)
    return {
        "goal": obs_goal,
        "steps": stats["steps"],
        "is_success": stats["is_success"],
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


def cos_to_goal(episodes: list[dict], dims=slice(0, 2)) -> list[float]:
    """Per attempt, the cosine between the subgoal's direction from the attempt's start and the goal's direction
    (coordinates ``dims``); attempts with a zero offset or already at the goal are left out."""
    cos = []
    for ep in episodes:
        g = np.asarray(ep["goal"], np.float64)[dims]
        for a in ep["attempts"]:
            d, t = (a["subgoal"] - a["start"])[dims], g - a["start"][dims]
            if np.linalg.norm(d) > 1e-9 and np.linalg.norm(t) > 1e-9:
                cos.append(float(np.dot(d, t) / np.linalg.norm(d) / np.linalg.norm(t)))
    return cos


def segment_crosses_box(p, q, box, margin: float = 0.0) -> bool:
    """Does the straight segment p -> q (x, y) pass through the axis-aligned box ``(cx, cy, hx, hy)`` grown by
    ``margin`` on every side? (Liang-Barsky clipping; a segment inside the box counts.)"""
    (px, py), (qx, qy) = np.asarray(p, np.float64)[:2], np.asarray(q, np.float64)[:2]
    cx, cy, hx, hy = box
    lo_t, hi_t = 0.0, 1.0
    for d, start, lo, hi in ((qx - px, px, cx - hx - margin, cx + hx + margin),
                             (qy - py, py, cy - hy - margin, cy + hy + margin)):
        if abs(d) < 1e-12:
            if start < lo or start > hi:
                return False
            continue
        t0, t1 = (lo - start) / d, (hi - start) / d
        lo_t, hi_t = max(lo_t, min(t0, t1)), min(hi_t, max(t0, t1))
        if lo_t > hi_t:
            return False
    return True


def _quadrant(p) -> tuple[bool, bool]:
    return bool(p[0] > 0), bool(p[1] > 0)


def walk_summary(episodes: list[dict], dims=slice(0, 2), walls=None, margin: float = 0.3) -> dict:
    """Where traced episodes went, in the coordinates ``dims`` of the subgoal (default the first two: x, y).

    To tell a slow level 0 from a top level that does not steer: ``moved`` (per attempt) and ``attempts`` (per
    episode) as in :func:`summarise`, ``bound`` = attempts x moved (how far an episode walks at that pace),
    ``cos_to_goal`` (mean of :func:`cos_to_goal`: ~1 the top level points at the goal, ~0 anywhere),
    ``start_to_goal`` and ``end_to_goal`` (mean distances; the start is the first attempt's start, the end the last
    attempt's end), ``progress`` = their mean difference, and ``ends_in_goal_quadrant``: the share of episodes that
    end in the goal's quadrant around the origin (the goal's room, in a four-rooms arena centred there), also for
    episodes that start one quadrant away (``_adjacent``) and diagonally opposite (``_diagonal``; None when there
    is no such episode). A bound well above start_to_goal with little progress: the ant walks, nobody steers it.

    With ``walls`` (boxes ``(cx, cy, hx, hy)`` in x, y) also ``blocked``: the share of attempts whose straight line
    from start to subgoal crosses a wall grown by ``margin`` (the body's half-width), and the hit rate of level 0 on
    blocked and on clear attempts (``hit_rate_blocked``, ``hit_rate_clear``; None without such attempts). A low hit
    rate on blocked attempts only says the top level sends the ant into walls, not that level 0 walks badly.
    """
    if not episodes:
        raise ValueError("walk_summary needs at least one traced episode")
    s = summarise(episodes, dims=dims)
    start = np.array([ep["attempts"][0]["start"][dims] for ep in episodes], np.float64)
    end = np.array([ep["attempts"][-1]["end"][dims] for ep in episodes], np.float64)
    goal = np.array([np.asarray(ep["goal"], np.float64)[dims] for ep in episodes])
    d0, d1 = np.linalg.norm(start - goal, axis=1), np.linalg.norm(end - goal, axis=1)
    apart = np.array([sum(a != b for a, b in zip(_quadrant(p), _quadrant(g), strict=True)) for p, g in zip(start, goal, strict=True)])
    home = np.array([_quadrant(e) == _quadrant(g) for e, g in zip(end, goal, strict=True)])

    def share(mask):
        return float(home[mask].mean()) if mask.any() else None

    cos = cos_to_goal(episodes, dims)
    extra = {}
    if walls is not None:
        att = [a for ep in episodes for a in ep["attempts"]]
        blocked = np.array([any(segment_crosses_box(a["start"][dims], a["subgoal"][dims], w, margin) for w in walls)
                            for a in att])
        reached = np.array([bool(a["reached"]) for a in att])
        extra = {"blocked": float(blocked.mean()),
                 "hit_rate_blocked": float(reached[blocked].mean()) if blocked.any() else None,
                 "hit_rate_clear": float(reached[~blocked].mean()) if (~blocked).any() else None}

    return {
        "episodes": s["episodes"], "success": s["success"], "hit_rate": s["hit_rate"], "attempts": s["attempts"],
        "moved": s["moved"], "subgoal_distance": s["subgoal_distance"], "bound": s["attempts"] * s["moved"],
        "cos_to_goal": float(np.mean(cos)) if cos else float("nan"),
        "start_to_goal": float(d0.mean()), "end_to_goal": float(d1.mean()), "progress": float((d0 - d1).mean()),
        "ends_in_goal_quadrant": float(home.mean()),
        "ends_in_goal_quadrant_adjacent": share(apart == 1), "ends_in_goal_quadrant_diagonal": share(apart == 2),
        **extra,
    }
