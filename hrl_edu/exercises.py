"""Checking functions for the tutorials' exercises.

Each ``check_*`` takes the learner's function, runs it on cases with known answers, and
prints ``correct`` or raises ``AssertionError`` saying what is off. A stub that still raises
``NotImplementedError`` is reported as "not solved yet" (returns False) so a notebook still runs
top to bottom.
"""

from __future__ import annotations

import numpy as np


def _attempt(fn, *args):
    try:
        return True, fn(*args)
    except NotImplementedError:
        print(f"{fn.__name__}: not solved yet (it raises NotImplementedError). Replace the stub and run again.")
        return False, None


def check_go_to_goal(policy, episodes: int = 20, seed: int = 0) -> bool:
    """Exercise 00: a hand-written ``policy(obs) -> action`` must solve PointReach-v0 in >= 90% of episodes."""
    import gymnasium as gym

    env = gym.make("hrl_edu/PointReach-v0")
    obs, _ = env.reset(seed=seed)
    ok, action = _attempt(policy, obs)
    if not ok:
        return False
    action = np.asarray(action)
    assert action.shape == env.action_space.shape, f"the action must have shape {env.action_space.shape}; got {action.shape}"
    successes = []
    for ep in range(episodes):
        obs, _ = env.reset(seed=seed + ep)
        done = False
        while not done:
            a = np.asarray(policy(obs), dtype=np.float32)
            assert env.action_space.contains(a), f"action {a} leaves the action space [-1, 1]^2: bound it (np.clip)"
            obs, r, term, trunc, info = env.step(a)
            done = term or trunc
        successes.append(info["is_success"])
    rate = float(np.mean(successes))
    assert rate >= 0.9, f"success {rate:.2f} over {episodes} episodes; needs >= 0.9 (does the point stop at the goal?)"
    print(f"correct: success {rate:.2f} over {episodes} episodes")
    return True
