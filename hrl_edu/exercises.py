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


def check_td_target(fn) -> bool:
    """Exercise 01: ``fn(reward, terminated, q_next, gamma)`` must equal r + gamma (1 - d) Q'."""
    rng = np.random.default_rng(0)
    r = -rng.integers(0, 2, 8).astype(np.float32)
    d = rng.integers(0, 2, 8).astype(np.float32)
    q = rng.uniform(-20, 0, 8).astype(np.float32)
    ok, got = _attempt(fn, r, d, q, 0.98)
    if not ok:
        return False
    want = r + 0.98 * (1 - d) * q
    got = np.asarray(got, dtype=np.float64).reshape(-1)
    assert got.shape == want.shape, f"expected shape {want.shape}; got {got.shape}"
    bad = np.flatnonzero(~np.isclose(got, want, atol=1e-5))
    assert not len(bad), (
        f"wrong at rows {bad.tolist()}: e.g. r={r[bad[0]]}, terminated={d[bad[0]]}, q_next={q[bad[0]]:.3f} "
        f"gives {want[bad[0]]:.3f}, you returned {got[bad[0]]:.3f} (no bootstrap after a terminal state)"
    )
    print("correct: r + gamma * (1 - terminated) * Q(s', a')")
    return True


def check_final_strategy(fn) -> bool:
    """Exercise 02: ``fn(idx, ep_start, ep_len, capacity)`` returns each transition's episode-final slot."""
    capacity = 10
    ep_start = np.array([8, 8, 8, 8, 2, 2, 2, 5, 5, 8])  # episode at 8 wraps: slots 8, 9, 0, 1
    ep_len = np.array([4, 4, 4, 4, 3, 3, 3, 2, 2, 4])
    idx = np.array([0, 1, 2, 3, 4, 5, 6, 7, 8, 9])
    ok, got = _attempt(fn, idx, ep_start, ep_len, capacity)
    if not ok:
        return False
    want = (ep_start + ep_len - 1) % capacity
    got = np.asarray(got).reshape(-1)
    bad = np.flatnonzero(got != want)
    assert not len(bad), (
        f"slot {idx[bad[0]]} (episode starting at {ep_start[bad[0]]}, length {ep_len[bad[0]]}): expected "
        f"{want[bad[0]]}, got {got[bad[0]]} (remember the ring wraps: take it modulo capacity)"
    )
    print("correct: the last slot of each transition's own episode, modulo the capacity")
    return True


def check_superiority(fn) -> bool:
    """Exercise 07: ``fn(a, b)`` = share of pairs (one seed of a, one of b) where a's value beats b's, ties 1/2."""
    cases = [
        ([0.5, 0.6, 0.7], [0.1, 0.2, 0.3], 1.0),  # every a above every b
        ([0.1, 0.2], [0.5, 0.6], 0.0),
        ([0.3, 0.3], [0.3, 0.3], 0.5),  # ties count half
        ([0.2, 0.8], [0.5], 0.5),
        ([0.1, 0.4, 0.9], [0.4, 0.5], 2.5 / 6),
    ]
    for a, b, want in cases:
        ok, got = _attempt(fn, np.array(a), np.array(b))
        if not ok:
            return False
        assert abs(float(got) - want) < 1e-9, (
            f"a={a}, b={b}: expected {want:.3f}, got {float(got):.3f} (compare every a with every b; a tie counts 1/2)"
        )
    print("correct: the probability that a random seed of a beats a random seed of b")
    return True
