"""The two policies every learning claim must beat on its own evaluation set: do nothing, and act at random.

An evaluation set (``episodes`` seeded ``seed + i``) can be easier than it looks: some goals are solved at reset,
a goal next to the start is reached by drifting. A success rate means something only next to what these two
score on the same episodes::

    from hrl_edu import baselines, train
    env = train.make_env("PointReach-v0")
    baselines.scores(env, episodes=20, seed=10_000)
    # {'do_nothing': {...'eval_success_rate': 0.0...}, 'random': {...}}

Both are agents in the sense of :func:`hrl_edu.train.evaluate` (they have ``run_episode``), so they are scored by
exactly the code that scores a trained agent.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np


class FixedPolicyAgent:
    """An agent whose action is ``policy(obs, rng)``; it never learns (``train`` is ignored)."""

    def __init__(self, policy: Callable[[dict, np.random.Generator], np.ndarray], seed: int = 0):
        self.policy = policy
        self.rng = np.random.default_rng(seed)

    def run_episode(self, env: gym.Env, train: bool = False, seed: int | None = None,
                    on_step: Callable | None = None) -> dict:
        obs, info = env.reset(seed=seed)
        total, steps, done = 0.0, 0, False
        while not done:
            if on_step is not None:
                on_step([])
            action = np.asarray(self.policy(obs, self.rng), dtype=env.action_space.dtype)
            obs, reward, terminated, truncated, info = env.step(action)
            total, steps, done = total + float(reward), steps + 1, terminated or truncated
        return {"steps": steps, "return": total, "is_success": float(info.get("is_success", 0.0))}


def do_nothing(env: gym.Env) -> FixedPolicyAgent:
    """The zero action every step (for the tasks here: no force, no joint motion, no velocity)."""
    zero = np.zeros(env.action_space.shape, env.action_space.dtype)
    return FixedPolicyAgent(lambda obs, rng: zero)


def random_actions(env: gym.Env, seed: int = 0) -> FixedPolicyAgent:
    """Uniform random actions in the action box, from its own seeded generator."""
    low, high = env.action_space.low, env.action_space.high
    return FixedPolicyAgent(lambda obs, rng: rng.uniform(low, high), seed=seed)


def scores(env: gym.Env, episodes: int, seed: int, random_seed: int = 0) -> dict[str, dict[str, float]]:
    """:func:`hrl_edu.train.evaluate` of :func:`do_nothing` and :func:`random_actions` on the evaluation set
    ``seed, ..., seed + episodes - 1``: ``{"do_nothing": {...}, "random": {...}}``."""
    from hrl_edu import train

    return {"do_nothing": train.evaluate(do_nothing(env), env, episodes, seed),
            "random": train.evaluate(random_actions(env, random_seed), env, episodes, seed)}
