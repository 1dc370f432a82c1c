"""The exercise checkers at their edges: answers just inside and just outside a tolerance, right answers in other
shapes and dtypes, and the probe data a checker hands to the learner.

Each answer is written here from the exercise's equation (never the library function it teaches). A tolerance is
tried with an answer off by a little less than it (accepted) and one off by it or a little more (rejected).
"""

from __future__ import annotations

import contextlib
import functools
import io
import sys

import gymnasium as gym
import numpy as np
import pytest
import torch

import hrl_edu  # noqa: F401  registers the envs
from hrl_edu import exercises as ex
from hrl_edu.report import welch_diff_ci


def accepts(check, fn, *args):
    assert check(fn, *args) is True


def rejects(check, fn, *args, match):
    with pytest.raises(AssertionError, match=match):
        check(fn, *args)


def printed(check, fn, *args) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert check(fn, *args) is True
    return out.getvalue()


class Spy:
    """A callable without a ``__name__`` that records its arguments and answers with ``fn``."""

    def __init__(self, fn):
        self.fn, self.calls = fn, []

    def __call__(self, *args):
        self.calls.append(args)
        return self.fn(*args)


def _consistent_ring(ep_start, ep_len, capacity):
    """Whether every slot's (start, length) is that of the episode the slot lies in, on a ring of ``capacity``."""
    for slot in range(capacity):
        start, length = int(ep_start[slot]), int(ep_len[slot])
        if not 0 <= (slot - start) % capacity < length:
            return False
        if any(ep_start[(start + j) % capacity] != start or ep_len[(start + j) % capacity] != length
               for j in range(length)):
            return False
    return True


# ------------------------------------------------------------------------------------ tutorial 00: go to goal
def _reach(obs):
    return np.clip(10.0 * (obs["desired_goal"] - obs["achieved_goal"]), -1, 1)


def test_go_to_goal_accepts_float64_and_list_actions():
    # the checker casts the action to the env's float32 itself
    accepts(ex.check_go_to_goal, lambda obs: _reach(obs).astype(np.float64))
    accepts(ex.check_go_to_goal, lambda obs: [float(v) for v in _reach(obs)])


def _giving_up_on(seeds):
    """The reaching policy, except that it stands still in the episodes reset with ``seeds``."""
    env = gym.make("hrl_edu/PointReach-v0")
    goals = [env.reset(seed=s)[0]["desired_goal"].copy() for s in seeds]
    env.close()

    def policy(obs):
        if any(np.allclose(obs["desired_goal"], g) for g in goals):
            return np.zeros(2, np.float32)
        return _reach(obs).astype(np.float32)

    return policy


def test_go_to_goal_needs_90_percent_of_episodes_0_to_19():
    # 18 of the 20 episodes (seeds 0..19): exactly the 0.9 needed
    assert "correct: success 0.90 over 20 episodes" in printed(ex.check_go_to_goal, _giving_up_on([0, 7]))
    rejects(ex.check_go_to_goal, _giving_up_on([0, 7, 13]), match="success 0.85 over 20 episodes")


# ------------------------------------------------------------------------------------ tutorial 01: TD targets
def _td(r, d, q, g):
    return r + g * (1 - d) * q


def test_td_target_hands_float32_arrays_like_the_replay_buffer():
    spy = Spy(_td)
    accepts(ex.check_td_target, spy)
    r, d, q, g = spy.calls[0]
    assert [x.dtype for x in (r, d, q)] == [np.float32] * 3 and g == 0.98
    assert 0 < d.sum() < len(d), "terminal and non-terminal rows both"


def test_td_target_tolerance_is_1e_5_absolute():
    accepts(ex.check_td_target, lambda r, d, q, g: _td(r, d, q, g) + 8e-6)   # float32 rounding, near targets of 0
    rejects(ex.check_td_target, lambda r, d, q, g: _td(r, d, q, g) + 2e-5, match="wrong at rows")
    # a sign error computed in low precision is still named
    rejects(ex.check_td_target, lambda r, d, q, g: r - g * (1 - d) * q + 8e-6, match="sign error")


def test_td_target_accepts_a_column():
    accepts(ex.check_td_target, lambda r, d, q, g: _td(r, d, q, g)[:, None])
    accepts(ex.check_td_target, lambda r, d, q, g: torch.as_tensor(_td(r, d, q, g))[:, None])


# ------------------------------------------------------------------------------------ tutorial 01: SAC target
def _sac(r, d, q1, q2, lp, al, g):
    return r + g * (1 - d) * (np.minimum(q1, q2) - al * lp)


def test_sac_target_hands_float64_arrays():
    spy = Spy(_sac)
    accepts(ex.check_sac_target, spy)
    r, d, q1, q2, lp, al, g = spy.calls[0]
    assert all(x.dtype == np.float64 for x in (r, d, q1, q2, lp)) and (al, g) == (0.2, 0.98)
    assert set(np.unique(d)) == {0.0, 1.0}


def test_sac_target_right_answer_in_other_forms():
    accepts(ex.check_sac_target, lambda r, d, q1, q2, lp, al, g: _sac(r, d, q1, q2, lp, al, g)[:, None])
    # np.where on the terminal flag, as a learner may write it: needs terminated to be 0 or 1
    accepts(ex.check_sac_target, lambda r, d, q1, q2, lp, al, g:
            np.where(d.astype(bool), r, r + g * (np.minimum(q1, q2) - al * lp)))


def test_sac_target_tolerance_is_1e_6_absolute():
    accepts(ex.check_sac_target, lambda *a: _sac(*a) + 8e-7)
    rejects(ex.check_sac_target, lambda *a: _sac(*a) + 2e-6, match="row 5:")
    r_max = lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * (np.maximum(q1, q2) - al * lp)  # noqa: E731
    rejects(ex.check_sac_target, lambda *a: r_max(*a) + 8e-7, match="max of the two critics")

    def off_at_row_6(*a):   # within the tolerance everywhere but row 6: the message names row 6
        y = _sac(*a) + 8e-7
        y[6] += 1.0
        return y

    rejects(ex.check_sac_target, off_at_row_6, match=r"^row 6: ")


# ------------------------------------------------------------------------------------ tutorial 02: HER
def test_final_strategy_asks_every_slot_once():
    spy = Spy(lambda i, s, n, c: (s[i] + n[i] - 1) % c)   # the buffer's way: per-slot arrays indexed by idx
    accepts(ex.check_final_strategy, spy)
    idx, ep_start, ep_len, capacity = spy.calls[0]
    assert isinstance(idx, np.ndarray) and idx.tolist() == list(range(capacity))
    assert ((ep_start + ep_len) > capacity).any(), "an episode wraps"


def test_final_strategy_accepts_a_column():
    accepts(ex.check_final_strategy, lambda i, s, n, c: ((s[i] + n[i] - 1) % c)[:, None])


def _future(idx, ep_start, ep_len, capacity, rng):
    start = ep_start[idx]
    t = (idx - start) % capacity
    return (start + t + rng.integers(0, ep_len[idx] - t)) % capacity


def test_future_strategy_probe_is_a_ring():
    spy = Spy(_future)
    accepts(ex.check_future_strategy, spy)
    idx, ep_start, ep_len, capacity, rng = spy.calls[0]
    assert _consistent_ring(ep_start, ep_len, capacity)
    assert isinstance(rng, np.random.Generator)


def test_future_strategy_accepts_a_column():
    accepts(ex.check_future_strategy, lambda *a: _future(*a)[:, None])


def _future_counted(counts_of_slot_8):
    """Slot 8's 400 goals in the given counts of its future slots 8, 9, 0, 1; every other slot's goals cycle evenly."""

    def fn(idx, ep_start, ep_len, capacity, rng):
        out = np.empty_like(idx)
        for slot in np.unique(idx):
            at = np.flatnonzero(idx == slot)
            start, length = ep_start[slot], ep_len[slot]
            t = (slot - start) % capacity
            future = [(start + j) % capacity for j in range(t, length)]
            if slot == 8:
                picks = np.repeat(future, counts_of_slot_8)
            else:
                picks = np.resize(future, len(at))
            out[at] = picks
        return out

    return fn


def test_future_strategy_uniformity_needs_more_than_60_of_400():
    accepts(ex.check_future_strategy, _future_counted([113, 113, 113, 61]))
    rejects(ex.check_future_strategy, _future_counted([114, 113, 113, 60]), match=r"drawn \[114, 113, 113, 60\]")
    # and fewer than 130: a draw rounded to the nearest slot gives its middle slots about 133 each
    accepts(ex.check_future_strategy, _future_counted([129, 91, 90, 90]))
    rejects(ex.check_future_strategy, _future_counted([130, 90, 90, 90]), match=r"drawn \[130, 90, 90, 90\]")


# ------------------------------------------------------------------------------------ tutorial 07: superiority
def _superiority(a, b):
    pairs = [(x > y) + 0.5 * (x == y) for x in a for y in b]
    return sum(pairs) / len(pairs)


def test_superiority_tolerance_is_strict_1e_9():
    rejects(ex.check_superiority, lambda a, b: _superiority(a, b) + (1e-9 if _superiority(a, b) == 0 else 0.0),
            match="expected 0.000")


# ------------------------------------------------------------------------------------ tutorial 00: sparse reward
def test_sparse_reward_rejects_a_signed_difference():
    # without the absolute value a desired goal below the achieved one counts as reached
    rejects(ex.check_sparse_reward, lambda a, d, t: np.all(np.asarray(d) - a < t, axis=-1) - 1.0, match="np.abs")
    rejects(ex.check_sparse_reward, lambda a, d, t: np.all(np.abs(np.abs(a) - np.abs(d)) < t, axis=-1) - 1.0,
            match="np.abs")


def test_sparse_reward_the_hint_of_the_below_goal():
    with pytest.raises(AssertionError) as info:
        ex.check_sparse_reward(lambda a, d, t: np.all(np.asarray(d) - a < t, axis=-1) - 1.0)
    assert "achieved [0.1, 0.0], desired [-0.1, 0.0]" in str(info.value) and "got [0.0]" in str(info.value)


# ------------------------------------------------------------------------------------ tutorial 03: HAC
def test_penalty_only_when_tested_and_missed():
    rejects(ex.check_penalty, lambda t, m, h: (-float(h), 1.0) if t else None, match="tested=True, missed=False")


def _bounded(x, H, q0):
    b = -np.log(H / (-q0) - 1)   # -H sigmoid(b) = q0
    return -H / (1 + np.exp(-(np.asarray(x, dtype=float) + b)))


def test_bounded_critic_tolerance_is_1e_6_absolute():
    def off_near_zero(x, H, q0, by):
        y = _bounded(x, H, q0)
        return np.where(y > -1e-3, y - by, y)   # outputs near 0 moved down, still inside [-H, 0]

    accepts(ex.check_bounded_critic, functools.partial(off_near_zero, by=8e-7))
    rejects(ex.check_bounded_critic, functools.partial(off_near_zero, by=3e-6), match="differs from -H sigmoid")
    # a slope 2% too steep: right at x = 0 and inside [-H, 0], off by more than 1e-6 but less than 1
    steep = lambda x, H, q0: _bounded(1.02 * np.asarray(x, dtype=float), H, q0)  # noqa: E731
    x = np.linspace(-30, 30, 13)
    assert all(1e-3 < np.abs(steep(x, H, q0) - _bounded(x, H, q0)).max() < 1 for H, q0 in ((10, -0.067), (25, -0.067)))
    worst = np.abs(steep(x, 10, -0.067) - _bounded(x, 10, -0.067)).max()
    rejects(ex.check_bounded_critic, steep, match=rf"^H=10: differs from -H sigmoid\(x \+ b\) by up to {worst:.2e}$")


def test_bounded_critic_accepts_a_squeezed_output():
    # one input gives a 0-d array here: x = 0's value is still read
    accepts(ex.check_bounded_critic, lambda x, H, q0: np.squeeze(_bounded(x, H, q0)))


def test_bounded_critic_bounds_are_minus_h_and_0_to_1e_9():
    def with_extremes(lo, hi):
        def fn(x, H, q0):
            y = _bounded(x, H, q0)
            if len(y) > 1:
                y[np.argmin(y)], y[np.argmax(y)] = -H + lo, hi
            return y
        return fn

    accepts(ex.check_bounded_critic, with_extremes(-1e-9, 1e-9))     # on the bounds: inside
    rejects(ex.check_bounded_critic, with_extremes(-5e-7, 0.0), match=r"leave \[-H, 0\]")
    rejects(ex.check_bounded_critic, with_extremes(0.0, 5e-7), match=r"leave \[-H, 0\]")


def test_hindsight_action_level_0_keeps_its_action():
    rejects(ex.check_hindsight_action, lambda lvl, a, reached, ach: a if reached else ach,
            match="level 0 stores what it executed")


# ------------------------------------------------------------------------------------ tutorial 05: curiosity
def _normalise(e, lo, hi, empty=lambda lo, hi: hi <= lo):
    e = np.asarray(e, dtype=float)
    return np.full(len(e), -1.0) if empty(lo, hi) else np.clip((e - lo) / (hi - lo), 0, 1) - 1


def test_normalise_zero_span_and_reversed_span_are_both_empty():
    with np.errstate(divide="ignore", invalid="ignore"):
        rejects(ex.check_normalise, functools.partial(_normalise, empty=lambda lo, hi: hi < lo), match="a zero span")
    rejects(ex.check_normalise, functools.partial(_normalise, empty=lambda lo, hi: hi == lo), match="hi < lo")


# ------------------------------------------------------------------------------------ tutorial 06: HESS
def _slowness(z_t, z_next, z_far, margin):
    near = ((z_t - z_next) ** 2).mean(-1)
    return near + torch.relu(margin - ((z_t - z_far) ** 2).mean(-1))


def test_slowness_accepts_a_float64_numpy_answer():
    accepts(ex.check_slowness, lambda zt, zn, zf, m: _slowness(zt.double(), zn.double(), zf.double(), m).numpy())


def test_slowness_tolerance_is_1e_5_absolute():
    accepts(ex.check_slowness, lambda *a: _slowness(*a) + 8e-6)
    rejects(ex.check_slowness, lambda *a: _slowness(*a) + 3e-5, match="differs from the library")
    summed = lambda zt, zn, zf, m: ((zt - zn) ** 2).sum(-1) + torch.relu(m - ((zt - zf) ** 2).sum(-1))  # noqa: E731
    rejects(ex.check_slowness, lambda *a: summed(*a) + 8e-6, match="mean, not sum")


def test_slowness_probe_does_not_depend_on_torch_global_seed():
    messages = []
    for seed in (0, 1):
        torch.manual_seed(seed)
        with pytest.raises(AssertionError) as info:
            ex.check_slowness(lambda zt, zn, zf, m: _slowness(zt, zn, zf, m) * 1.1)
        messages.append(str(info.value))
    assert messages[0] == messages[1]


# ------------------------------------------------------------------------------------ tutorial 07: AUC
def test_auc_reads_the_results_dir_it_is_given(tmp_path):
    import csv
    import shutil

    from hrl_edu import budget

    root = budget.data_path("rchac")
    with open(root / "results.csv") as fh:
        rows = list(csv.DictReader(fh))[:6]
    for r in rows:
        shutil.copytree(root / r["run"], tmp_path / r["run"])
    rows[0]["auc"] = str(float(rows[0]["auc"]) + 0.5)     # this copy's first AUC is not its runs' mean
    with open(tmp_path / "results.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    rejects(ex.check_auc, lambda s: float(np.mean(s)), tmp_path, match="in results.csv")


# ------------------------------------------------------------------------------------ tutorial 08: DCL
def _probs(D, tau):
    s = -np.asarray(D, dtype=float) / tau
    e = np.exp(s - s.max())
    return e / e.sum()


def test_curriculum_probs_tolerance_is_1e_9_absolute():
    accepts(ex.check_curriculum_probs, lambda D, tau: _probs(D, tau) + 4e-10)
    rejects(ex.check_curriculum_probs, lambda D, tau: _probs(D, tau) + 5e-9, match="normalise so")
    rejects(ex.check_curriculum_probs, lambda D, tau: _probs(-np.asarray(D), tau) + 4e-10, match="favours the hardest")
    # the hint's own tolerance is 1e-9 too (and 1e-5 relative): 3e-8 off at p = 0.0024 is not that slip any more
    rejects(ex.check_curriculum_probs, lambda D, tau: _probs(-np.asarray(D), tau) + 3e-8, match="normalise so")


# ------------------------------------------------------------------------------------ tutorial 09: diagnostics
def test_saturation_tolerance_is_strict_1e_9():
    def off(u):
        share = float(np.mean(np.abs(u) > 3))
        return share + 1e-9 if share == 0 else share

    rejects(ex.check_saturation, off, match="expected 0.0000")


def test_t_quantile_of_the_checker_matches_closed_forms():
    # df = 1: Cauchy, t_p = tan(pi (p - 1/2)); df = 2: t_p = (2p - 1) / sqrt(2 p (1 - p))
    for p in (0.6, 0.9, 0.95, 0.975):
        assert abs(ex._t_ppf(p, 1) - np.tan(np.pi * (p - 0.5))) < 1e-6 * max(1.0, np.tan(np.pi * (p - 0.5)))
        assert abs(ex._t_ppf(p, 2) - (2 * p - 1) / np.sqrt(2 * p * (1 - p))) < 1e-6
    assert ex._t_cdf(0.0, 3) == 0.5
    for x in (0.3, 1.0, 2.5, -1.7):
        assert abs(ex._t_cdf(x, 1) - (0.5 + np.arctan(x) / np.pi)) < 1e-9
        assert abs(ex._t_cdf(x, 2) - (0.5 + x / (2 * np.sqrt(2 + x * x)))) < 1e-9


def _welch(a, b):
    from hrl_edu import report

    a, b = np.asarray(a, float), np.asarray(b, float)
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    d, half = a.mean() - b.mean(), report.t_quantile(0.975, df) * np.sqrt(va + vb)
    return "better" if d - half > 0 else "worse" if d + half < 0 else "inconclusive"


def test_verdict_accepts_a_callable_without_code():
    accepts(ex.check_verdict, functools.partial(_welch))


def test_verdict_gives_the_same_cases_every_call():
    spy = Spy(_welch)
    accepts(ex.check_verdict, spy)
    first = [tuple(map(tuple, c)) for c in spy.calls]
    spy.calls.clear()
    accepts(ex.check_verdict, spy)
    assert [tuple(map(tuple, c)) for c in spy.calls] == first


def _through_a_helper(a, b):
    from hrl_edu import report

    return report.verdict(report.welch_diff_ci(a, b))


def test_verdict_refuses_the_library_interval_behind_a_helper_or_a_global():
    rejects(ex.check_verdict, lambda a, b: _through_a_helper(a, b), match="calls report.welch_diff_ci")
    from hrl_edu import report

    rejects(ex.check_verdict, lambda a, b: report.verdict(welch_diff_ci(a, b)), match="calls report.welch_diff_ci")


_interval = welch_diff_ci   # an alias taken before the check swaps in its spy: only the profile hook sees the call


def test_verdict_refuses_the_library_interval_under_another_name():
    from hrl_edu import report

    before = sys.getprofile()
    rejects(ex.check_verdict, lambda a, b: report.verdict(_interval(a, b)),
            match=r"calls report.welch_diff_ci \(under another name\)")
    assert sys.getprofile() is before   # the hook is removed again


# ------------------------------------------------------------------------------------ predict, then measure
def test_measurement_unknown_key():
    with pytest.raises(ValueError, match="unknown measurement 'nope'; known: random_button_rate, random_reach_rate$"):
        ex.check_measurement("nope", lambda: 0.1, lambda: 0.1)


def test_measurement_range_includes_its_ends():
    lo, hi = ex.EXPECTED["random_reach_rate"][:2]
    accepts(ex.check_measurement, "random_reach_rate", lambda: lo, lambda: lo)
    accepts(ex.check_measurement, "random_reach_rate", lambda: hi, lambda: hi)
    with pytest.raises(AssertionError, match=r"check the measuring code \(number of episodes, what counts as a hit\)$"):
        ex.check_measurement("random_reach_rate", lambda: hi + 0.01, lambda: 0.1)


@pytest.mark.parametrize("prediction, verdict", [(0.2, "close to it"), (0.1, "close to it"), (0.09, "off: why?"),
                                                 (0.9, "off: why?")])
def test_measurement_compares_the_prediction(prediction, verdict):
    out = printed(ex.check_measurement, "random_reach_rate", lambda: 0.2, lambda: prediction)
    assert out == (f"correct measurement: {ex.EXPECTED['random_reach_rate'][2]} = 0.200 (a correct measurement lands "
                   f"in [0.0, 0.25]); your prediction {prediction:.3f} was {verdict}\n")


def test_measurement_names_the_functions(capsys):
    def stub():
        raise NotImplementedError

    def nothing():
        return None

    nameless_stub, nameless_none = functools.partial(stub), functools.partial(nothing)
    assert ex.check_measurement("random_reach_rate", lambda: 0.1, nameless_stub) is False
    assert capsys.readouterr().out.startswith("your prediction (write your prediction first): not solved yet")
    assert ex.check_measurement("random_reach_rate", lambda: 0.1, stub) is False
    assert capsys.readouterr().out.startswith("stub (write your prediction first): not solved yet")
    assert ex.check_measurement("random_reach_rate", stub, lambda: 0.1) is False
    assert capsys.readouterr().out.startswith("stub: not solved yet")
    assert ex.check_measurement("random_reach_rate", nameless_stub, lambda: 0.1) is False
    assert capsys.readouterr().out.startswith("your measurement: not solved yet")
    rejects(ex.check_measurement, "random_reach_rate", lambda: 0.1, nothing, match="^nothing: your function returned None")
    rejects(ex.check_measurement, "random_reach_rate", nothing, lambda: 0.1, match="^nothing: your function returned None")
    rejects(ex.check_measurement, "random_reach_rate", lambda: 0.1, nameless_none,
            match="^your function: your function returned None")
    rejects(ex.check_measurement, "random_reach_rate", nameless_none, lambda: 0.1,
            match="^your function: your function returned None")


# ------------------------------------------------------------------------------------ tutorial 10: your own task
def _goal_dims(obs, achieved):
    dims = []
    for k in range(achieved.shape[1]):
        same = [j for j in range(obs.shape[1]) if np.allclose(obs[:, j], achieved[:, k], rtol=0, atol=1e-9)]
        if not same:
            return None
        dims.append(same[0])
    return np.array(dims, dtype=int)


def test_goal_dims_accepts_a_column():
    accepts(ex.check_goal_dims, lambda o, g: None if _goal_dims(o, g) is None else _goal_dims(o, g)[:, None])


def _threshold_vectorised(reward, achieved):
    """A grid of 11 offsets per round, each round 10 times finer: every reward call takes a batch of goals."""
    lo, hi = 0.0, 1e3
    for _ in range(12):
        grid = np.linspace(lo, hi, 11)
        goals = achieved + np.stack([grid, np.zeros_like(grid)], axis=-1)
        reached = np.asarray(reward(np.repeat(achieved[None], len(grid), axis=0), goals)) == 0
        last = int(np.flatnonzero(reached).max())
        lo, hi = grid[last], grid[min(last + 1, len(grid) - 1)]
    return float(lo)


def _threshold_missed_below_zero(reward, achieved):
    lo, hi = 0.0, 1e3
    for _ in range(80):
        mid = (lo + hi) / 2
        if float(reward(achieved, achieved + np.array([mid, 0.0]))) < 0:
            hi = mid
        else:
            lo = mid
    return lo


def test_threshold_right_answers_in_other_forms():
    accepts(ex.check_threshold, _threshold_vectorised)       # rewards of a batch of goals, one per row
    accepts(ex.check_threshold, _threshold_missed_below_zero)  # "missed" read as a reward below 0
