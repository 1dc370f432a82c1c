"""Every exercise checker, tried with a right answer, a typical wrong one and the stub.

The right answers are written here from the equations (never the library function the exercise teaches), so a
checker that grades against a broken library function rejects them, and one that accepts anything accepts the
wrong answers: both fail here.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
import torch

import hrl_edu  # noqa: F401  registers the envs
from hrl_edu import exercises as ex
from hrl_edu import report


def stub(*args, **kwargs):
    raise NotImplementedError


def returns_none(*args, **kwargs):
    return None


def accepts(check, fn, *args):
    assert check(fn, *args) is True


def rejects(check, fn, *args, match):
    with pytest.raises(AssertionError, match=match):
        check(fn, *args)


# ------------------------------------------------------------------------------------ every checker, all at once
def _right_answers():
    """checker -> (right, wrong, the message the wrong one must get); each right answer from its equation."""

    def go_to_goal(obs):
        return np.clip(10.0 * (obs["desired_goal"] - obs["achieved_goal"]), -1, 1).astype(np.float32)

    def future(idx, ep_start, ep_len, capacity, rng):
        start = ep_start[idx]
        t = (idx - start) % capacity
        return (start + t + rng.integers(0, ep_len[idx] - t)) % capacity

    def future_exclusive(idx, ep_start, ep_len, capacity, rng):  # t' > t: the transition itself never drawn
        start = ep_start[idx]
        t = (idx - start) % capacity
        return (start + np.minimum(t + 1 + rng.integers(0, np.maximum(ep_len[idx] - t - 1, 1)), ep_len[idx] - 1)) % capacity

    def superiority(a, b):
        pairs = [(x > y) + 0.5 * (x == y) for x in a for y in b]
        return sum(pairs) / len(pairs)

    def bounded(x, H, q0):
        b = -math.log(H / (-q0) - 1)  # -H sigmoid(b) = q0
        return -H / (1 + np.exp(-(np.asarray(x) + b)))

    def frozen(batches, freeze_after):
        lo, hi, seen = math.inf, -math.inf, 0
        for b in batches:
            if freeze_after is None or seen < freeze_after:
                lo, hi, seen = min(lo, min(b)), max(hi, max(b)), seen + len(b)
        return lo, hi

    def never_frozen(batches, freeze_after):
        return min(min(b) for b in batches), max(max(b) for b in batches)

    def slowness(z_t, z_next, z_far, margin):
        near = ((z_t - z_next) ** 2).mean(-1)
        return near + torch.relu(margin - ((z_t - z_far) ** 2).mean(-1))

    def probs(D, tau):
        s = -np.asarray(D) / tau
        e = np.exp(s - s.max())
        return e / e.sum()

    def sim_seconds(env):
        return env.unwrapped.model.opt.timestep * env.unwrapped.frame_skip

    def goal_dims(obs, achieved, every=True):
        rows = obs if every else obs[:1]          # every=False: the slip of matching the first state only
        dims = []
        for k in range(achieved.shape[1]):
            same = [j for j in range(obs.shape[1]) if np.allclose(rows[:, j], achieved[: len(rows), k], rtol=0, atol=1e-9)]
            if not same:
                return None
            dims.append(same[0])
        return np.array(dims, dtype=int)

    def threshold(reward, achieved, hi=1e3):
        lo = 0.0
        for _ in range(80):
            mid = (lo + hi) / 2
            if float(reward(achieved, achieved + np.array([mid, 0.0]))) == 0.0:
                lo = mid
            else:
                hi = mid
        return lo

    return {
        "check_go_to_goal": (go_to_goal, lambda obs: np.zeros(2, np.float32), "success 0.00"),
        "check_td_target": (lambda r, d, q, g: r + g * (1 - d) * q, lambda r, d, q, g: r - g * (1 - d) * q, "sign error"),
        "check_final_strategy": (lambda i, s, n, c: (s + n - 1) % c, lambda i, s, n, c: s + n - 1, "modulo capacity"),
        "check_superiority": (superiority, lambda a, b: np.mean([x > y for x in a for y in b]), "a tie counts 1/2"),
        "check_sparse_reward": (
            lambda a, d, t: np.all(np.abs(np.asarray(a) - d) < t, axis=-1) - 1.0,
            lambda a, d, t: (np.linalg.norm(np.asarray(a) - d, axis=-1) < np.max(t)) - 1.0,
            "a single coordinate beyond its threshold means failure"),
        "check_sac_target": (
            lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * (np.minimum(q1, q2) - al * lp),
            lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * (np.maximum(q1, q2) - al * lp), "max of the two critics"),
        "check_future_strategy": (future, future_exclusive, "t itself included"),
        "check_penalty": (lambda t, m, h: (-float(h), 1.0) if t and m else None,
                          lambda t, m, h: (-float(h), 0.0) if t and m else None, "does not bootstrap"),
        "check_bounded_critic": (bounded, lambda x, H, q0: -H / (1 + np.exp(-np.asarray(x))), "x = 0 must give q_init"),
        "check_hindsight_action": (lambda lvl, a, reached, ach: a if lvl == 0 or reached else ach,
                                   lambda lvl, a, reached, ach: a, "a missed one is replaced by what was achieved"),
        "check_sim_seconds": (sim_seconds, lambda env: env.unwrapped.model.opt.timestep, "frame_skip"),
        "check_normalise": (
            lambda e, lo, hi: np.clip((np.asarray(e) - lo) / (hi - lo), 0, 1) - 1 if hi > lo else np.full(len(e), -1.0),
            lambda e, lo, hi: (np.asarray(e) - lo) / (hi - lo) - 1, "clipped"),
        "check_frozen_minmax": (frozen, never_frozen, "count errors, not batches"),
        "check_slowness": (slowness, lambda zt, zn, zf, m: ((zt - zn) ** 2).sum(-1) + torch.relu(m - ((zt - zf) ** 2).sum(-1)),
                           r"mean, not sum"),
        "check_anchors": (lambda losses, k: sorted(range(len(losses)), key=lambda i: (losses[i], i))[: int(k * len(losses))],
                          lambda losses, k: np.argsort(losses)[-int(k * len(losses)):], "lowest losses"),
        "check_auc": (lambda s: float(np.mean(s)), lambda s: float(np.trapezoid(s)), "plain mean"),
        "check_curriculum_probs": (probs, lambda D, tau: probs(-np.asarray(D), tau), "favours the hardest"),
        "check_ng_shaping": (lambda p, pn, g, d: g * (1 - d) * pn - p, lambda p, pn, g, d: g * pn - p,
                             r"multiply gamma Phi\(s'\) by \(1 - terminated\)"),
        "check_saturation": (lambda u: float(np.mean(np.abs(u) > 3)), lambda u: float(np.mean(np.abs(u) >= 3)),
                             "strictly"),
        "check_verdict": (lambda a, b: _verdict(a, b), lambda a, b: _verdict(a, b, level=0.90), "a 90% interval"),
        "check_goal_dims": (goal_dims, lambda o, g: goal_dims(o, g, every=False), "it must match at every state"),
        "check_threshold": (threshold, lambda r, a: threshold(r, a, hi=10.0), "start the bracket wide enough"),
    }


def _verdict(a, b, level=0.95, ddof=1, pooled=False, z=False):
    """Welch's interval, as the exercise asks (the library's t quantile is the one the students are given)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    va, vb = a.var(ddof=ddof) / len(a), b.var(ddof=ddof) / len(b)
    df = len(a) + len(b) - 2 if pooled else (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    q = 1.96 if z else report.t_quantile(1 - (1 - level) / 2, df)
    d, half = a.mean() - b.mean(), q * math.sqrt(va + vb)
    return "better" if d - half > 0 else "worse" if d + half < 0 else "inconclusive"


ANSWERS = _right_answers()
FUNCTION_CHECKERS = sorted(ANSWERS)


def test_every_checker_of_the_course_is_tried():
    checkers = {name for items in ex.EXERCISES.values() for name, _ in items}
    assert checkers - {"check_measurement"} <= set(ANSWERS), sorted(checkers - set(ANSWERS) - {"check_measurement"})


@pytest.mark.parametrize("name", FUNCTION_CHECKERS)
def test_checker_accepts_the_right_answer(name):
    accepts(getattr(ex, name), ANSWERS[name][0])


@pytest.mark.parametrize("name", FUNCTION_CHECKERS)
def test_checker_rejects_a_typical_wrong_answer_and_names_it(name):
    _, wrong, message = ANSWERS[name]
    rejects(getattr(ex, name), wrong, match=message)


@pytest.mark.parametrize("name", FUNCTION_CHECKERS)
def test_checker_reports_a_stub_as_not_solved(name, capsys):
    assert getattr(ex, name)(stub) is False
    assert "not solved yet" in capsys.readouterr().out


# None is an answer of these two: no penalty; no entry holds the achieved goal
@pytest.mark.parametrize("name", sorted(set(FUNCTION_CHECKERS) - {"check_penalty", "check_goal_dims"}))
def test_checker_says_a_function_returned_none(name):
    rejects(getattr(ex, name), returns_none, match="your function returned None")


# ------------------------------------------------------------------------------------ the TD target's hints
@pytest.mark.parametrize("wrong, mistake", [
    (lambda r, d, q, g: r - g * (1 - d) * q, "sign error"),
    (lambda r, d, q, g: r + g * q, "bootstrapping after a terminal state"),
    (lambda r, d, q, g: r + g * d * q, "mask inverted"),
    (lambda r, d, q, g: r + (1 - d) * q, "discount left out"),
    (lambda r, d, q, g: g * (1 - d) * q, "reward left out"),
])
def test_td_target_hint_names_the_actual_mistake(wrong, mistake):
    with pytest.raises(AssertionError) as info:
        ex.check_td_target(wrong)
    assert mistake in str(info.value)
    others = ["sign error", "after a terminal", "mask inverted", "discount left out", "reward left out"]
    assert sum(o in str(info.value) for o in others) == 1, str(info.value)


# ------------------------------------------------------------------------------------ check_verdict's slips
@pytest.mark.parametrize("kwargs, mistake", [
    ({"z": True}, "z = 1.96"),
    ({"pooled": True}, "pooled degrees of freedom"),
    ({"level": 0.90}, "90% interval"),
    ({"ddof": 0}, "ddof=0"),
])
def test_check_verdict_rejects_each_slip_and_names_it(kwargs, mistake):
    with pytest.raises(AssertionError) as info:
        ex.check_verdict(lambda a, b: _verdict(a, b, **kwargs))
    assert mistake in str(info.value), str(info.value)
    assert sum(m in str(info.value) for m in ("z = 1.96", "pooled", "90%", "ddof=0")) == 1, str(info.value)


def test_check_verdict_refuses_the_library_interval():
    rejects(ex.check_verdict, lambda a, b: report.verdict(report.welch_diff_ci(a, b)), match="calls report.welch_diff_ci")
    from hrl_edu.report import verdict, welch_diff_ci

    rejects(ex.check_verdict, lambda a, b: verdict(welch_diff_ci(a, b)), match="calls report.welch_diff_ci")


# ------------------------------------------------------------------------------------ predict, then measure
def _random_reach_rate(episodes=50, seed=0):
    env, rng, hits = gym.make("hrl_edu/PointReach-v0"), np.random.default_rng(seed), []
    for ep in range(episodes):
        env.reset(seed=seed * 1000 + ep)
        done = hit = False
        while not done:
            _, r, term, trunc, _ = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            hit, done = hit or r == 0.0, term or trunc
        hits.append(hit)
    env.close()
    return float(np.mean(hits))


def test_check_measurement_right_wrong_stub_and_none(capsys):
    assert ex.check_measurement("random_reach_rate", _random_reach_rate, lambda: 0.1) is True
    # a typical slip: the number of episodes that touched the goal, not their share
    rejects(ex.check_measurement, "random_reach_rate", lambda: 50 * _random_reach_rate(), lambda: 0.1, match="outside")
    assert ex.check_measurement("random_reach_rate", stub, lambda: 0.1) is False
    assert ex.check_measurement("random_reach_rate", _random_reach_rate, stub) is False
    assert "write your prediction first" in capsys.readouterr().out
    rejects(ex.check_measurement, "random_reach_rate", returns_none, lambda: 0.1, match="returned None")
