"""The exact feedback every exercise checker gives: for the right answer, each typical wrong one, the stub and a
function that returns None.

The feedback is what a student reads, so it is pinned word for word, numbers included: a checker whose probe data,
reference or hint changes gives different feedback, and this test fails until the new feedback is reviewed and
written again (``python tests/test_exercise_feedback.py --write`` rewrites ``tests/data/exercise_feedback.json``).
The answers are those of ``tests/test_exercise_checkers.py`` (written from the equations, never the library's
function), plus one wrong answer per further hint a checker names.
"""

from __future__ import annotations

import contextlib
import functools
import io
import json
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

import hrl_edu  # noqa: F401  registers the envs
from hrl_edu import exercises as ex
from hrl_edu import report

sys.path.insert(0, str(Path(__file__).resolve().parent))
import test_exercise_checkers as tc  # noqa: E402  (the right and typical wrong answers)

GOLDEN = Path(__file__).resolve().parent / "data" / "exercise_feedback.json"


def _more_wrong_answers() -> dict[str, dict]:
    """checker -> {name: a wrong answer}, one per hint the checker names beyond the typical one."""
    mn = np.minimum

    def future_near(idx, s, n, c, rng):   # t + floor(U^2 (T - t)): biased to the near slots
        t = (idx - s[idx]) % c
        return (s[idx] + t + (rng.random(len(idx)) ** 2 * (n[idx] - t)).astype(int)) % c

    def normalise(e, lo, hi, empty):
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.asarray(e, dtype=float)
            return np.full(len(e), -1.0) if empty(lo, hi) else np.clip((e - lo) / (hi - lo), 0, 1) - 1

    def frozen(batches, freeze_after, counts):   # counts(seen, batch, freeze_after): whether the batch counts
        lo, hi, seen = np.inf, -np.inf, 0
        for b in batches:
            if freeze_after is None or counts(seen, b, freeze_after):
                lo, hi = min(lo, min(b)), max(hi, max(b))
            seen += len(b)
        return lo, hi

    def mean_sign(a, b):
        d = np.mean(a) - np.mean(b)
        return "better" if d > 0 else "worse" if d < 0 else "inconclusive"

    def closest_columns(o, g):
        return np.array([int(np.argmin(np.abs(o - g[:, [k]]).sum(0))) for k in range(g.shape[1])])

    def bisect_from(lo):
        def fn(reward, achieved):
            a, b = lo, 1e3
            for _ in range(80):
                mid = (a + b) / 2
                a, b = (mid, b) if float(reward(achieved, achieved + np.array([mid, 0.0]))) == 0.0 else (a, mid)
            return a
        return fn

    slow = tc.ANSWERS["check_slowness"][0]
    probs = tc.ANSWERS["check_curriculum_probs"][0]
    threshold = tc.ANSWERS["check_threshold"][0]
    return {
        "check_td_target": {
            "bootstraps after a terminal state": lambda r, d, q, g: r + g * q,
            "mask inverted": lambda r, d, q, g: r + g * d * q,
            "no discount": lambda r, d, q, g: r + (1 - d) * q,
            "no reward": lambda r, d, q, g: g * (1 - d) * q,
            "off by 0.5": lambda r, d, q, g: r + g * (1 - d) * q + 0.5,
        },
        "check_sac_target": {
            "+ alpha log pi": lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * (mn(q1, q2) + al * lp),
            "bootstraps through terminals": lambda r, d, q1, q2, lp, al, g: r + g * (mn(q1, q2) - al * lp),
            "entropy outside the discount": lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * mn(q1, q2) - al * lp,
            "no entropy term": lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * mn(q1, q2),
        },
        "check_final_strategy": {"one past the end": lambda i, s, n, c: (s + n) % c,
                                 "wrong at slots 3 and 4": lambda i, s, n, c: np.where(np.isin(i, [3, 4]), (s + n) % c,
                                                                                       (s + n - 1) % c)},
        "check_future_strategy": {
            "anywhere in the episode": lambda idx, s, n, c, rng: (s[idx] + rng.integers(0, n[idx])) % c,
            "no wrap": lambda idx, s, n, c, rng: s[idx] + (idx - s[idx]) % c,
            "floats": lambda idx, s, n, c, rng: idx.astype(float),
            "biased to the near slots": future_near,
        },
        "check_superiority": {"ties count 0": lambda a, b: float(np.mean([x > y for x in a for y in b])),
                              "means compared": lambda a, b: float(np.mean(a) > np.mean(b)),
                              "difference of the means": lambda a, b: float(np.mean(a) - np.mean(b)),
                              "a against b's mean": lambda a, b: float(np.mean([(x > np.mean(b)) + 0.5 * (x == np.mean(b))
                                                                                for x in a]))},
        "check_sparse_reward": {"0/1 instead of -1/0": lambda a, d, t: np.all(np.abs(np.asarray(a) - d) < t, axis=-1) * 1.0,
                                "<= threshold": lambda a, d, t: np.all(np.abs(np.asarray(a) - d) <= t, axis=-1) - 1.0,
                                "ints, <= threshold": lambda a, d, t: np.all(np.abs(np.asarray(a) - d) <= t, axis=-1).astype(int) - 1,
                                "the first coordinate only": lambda a, d, t: (np.abs(np.asarray(a) - d)[..., 0] < t[0]) - 1.0,
                                "signed difference": lambda a, d, t: np.all(np.asarray(d) - a < t, axis=-1) - 1.0,
                                "batches not handled": lambda a, d, t: (np.all(np.abs(np.asarray(a) - d) < t, axis=-1) - 1.0
                                                                        if np.ndim(a) == 2 else np.zeros(np.shape(a)[:-1]))},
        "check_penalty": {"penalty when not tested": lambda t, m, h: (-float(h), 1.0) if m else None,
                          "penalty -1": lambda t, m, h: (-1.0, 1.0) if t and m else None},
        "check_bounded_critic": {"unbounded": lambda x, H, q0: np.asarray(x, dtype=float) + q0,
                                 "wrong sign": lambda x, H, q0: H / (1 + np.exp(-np.asarray(x))),
                                 "offset without the -1": lambda x, H, q0: -H / (1 + np.exp(-(np.asarray(x) - np.log(H / -q0)))),
                                 "linear, clipped at 0": lambda x, H, q0: np.minimum(np.asarray(x, dtype=float) + q0, 0.0)},
        "check_hindsight_action": {"always what was achieved": lambda lvl, a, reached, ach: ach,
                                   "ignores the level": lambda lvl, a, reached, ach: a if reached else ach,
                                   "only level 1 relabels": lambda lvl, a, reached, ach: a if lvl != 1 or reached else ach,
                                   "a blend": lambda lvl, a, reached, ach: (a + 2 * ach) / 3},
        "check_normalise": {"not shifted to [-1, 0]": lambda e, lo, hi: np.clip((np.asarray(e) - lo) / (hi - lo), 0, 1),
                            "clipped below only": lambda e, lo, hi: (np.maximum((np.asarray(e) - lo) / (hi - lo) - 1, -1)
                                                                     if hi > lo else np.full(len(e), -1.0)),
                            "empty only when hi < lo": lambda e, lo, hi: normalise(e, lo, hi, lambda a, b: b < a),
                            "empty only when hi == lo": lambda e, lo, hi: normalise(e, lo, hi, lambda a, b: b == a)},
        "check_frozen_minmax": {
            "seen <= freeze_after": lambda bs, f: frozen(bs, f, lambda seen, b, f: seen <= f),
            "stops before the limit": lambda bs, f: frozen(bs, f, lambda seen, b, f: seen + len(b) <= f),
        },
        "check_slowness": {
            "no hinge": lambda zt, zn, zf, m: ((zt - zn) ** 2).mean(-1) + (m - ((zt - zf) ** 2).mean(-1)),
            "far pair pulled": lambda zt, zn, zf, m: ((zt - zn) ** 2).mean(-1) + ((zt - zf) ** 2).mean(-1),
            "not squared": lambda zt, zn, zf, m: (zt - zn).mean(-1) + torch.relu(m - (zt - zf).mean(-1)),
            "the latent axis kept": lambda zt, zn, zf, m: (zt - zn) ** 2 + torch.relu(m - (zt - zf) ** 2),
            "norms": lambda zt, zn, zf, m: (zt - zn).norm(dim=-1) + torch.relu(m - (zt - zf).norm(dim=-1)),
            "off by 0.5": lambda zt, zn, zf, m: slow(zt, zn, zf, m) + 0.5,
        },
        "check_anchors": {"highest losses": lambda losses, k: list(np.argsort(losses)[::-1][: int(k * len(losses))])},
        "check_auc": {"sum": lambda s: float(np.sum(s))},
        "check_curriculum_probs": {
            "no max subtracted": lambda D, tau: np.exp(-np.asarray(D) / tau) / np.exp(-np.asarray(D) / tau).sum(),
            "tau multiplies": lambda D, tau: tc.ANSWERS["check_curriculum_probs"][0](np.asarray(D) * tau * tau, tau),
            "tau at least 0.1": lambda D, tau: probs(D, max(tau, 0.1)),
            "tau at most 100": lambda D, tau: probs(D, min(tau, 100.0)),
        },
        "check_ng_shaping": {"no gamma": lambda p, pn, g, d: (1 - d) * pn - p,
                             "the paper's difference": lambda p, pn, g, d: pn - p,
                             "Phi(s') - Phi(s_0)": lambda p, pn, g, d: pn - p[0]},
        "check_saturation": {"share below 3": lambda u: float(np.mean(np.abs(u) < 3)),
                             "u > 3, no abs": lambda u: float(np.mean(np.asarray(u) > 3))},
        "check_verdict": {f"{k}={v}": (lambda kw: (lambda a, b: tc._verdict(a, b, **kw)))({k: v})
                          for k, v in (("z", True), ("pooled", True), ("ddof", 0))}
                         | {"always inconclusive": lambda a, b: "inconclusive", "always better": lambda a, b: "better",
                            "the sign of the mean difference": mean_sign,
                            "calls the library": lambda a, b: report.verdict(report.welch_diff_ci(a, b))},
        "check_goal_dims": {"first dims": lambda o, g: np.arange(g.shape[1]),   # None: the "returns None" answer
                            "closest columns, never None": closest_columns,
                            "one past the last entry": lambda o, g: np.full(g.shape[1], o.shape[1])},
        "check_threshold": {"zero": lambda r, a: 0.0,
                            "bracket [0, 1]": lambda r, a: threshold(r, a, hi=1.0),
                            "bracket from 0.1": bisect_from(0.1),
                            "twice the threshold": lambda r, a: 2 * threshold(r, a)},
    }


def _answers() -> dict[str, dict]:
    out = {}
    more = _more_wrong_answers()
    for name, (right, wrong, _) in tc.ANSWERS.items():
        out[name] = {"right": right, "typical wrong": wrong, "stub": tc.stub, "returns None": tc.returns_none,
                     # callables without a __name__ (a partial, a callable object): the feedback says "your function"
                     "stub without a name": functools.partial(tc.stub),
                     "returns None without a name": functools.partial(tc.returns_none),
                     **more.get(name, {})}
    return out


def feedback(check, fn) -> list:
    """What ``check(fn)`` gives: ["returned", value, printed] or ["raised", type name, message, printed]."""
    out = io.StringIO()
    torch.manual_seed(0)
    with contextlib.redirect_stdout(out):
        try:
            value = check(fn)
        except Exception as e:  # noqa: BLE001  any exception a checker lets through is feedback too
            return ["raised", type(e).__name__, str(e), out.getvalue()]
    return ["returned", value, out.getvalue()]


def everything() -> dict:
    return {name: {k: feedback(getattr(ex, name), fn) for k, fn in answers.items()}
            for name, answers in sorted(_answers().items())}


def _golden() -> dict:
    if not GOLDEN.exists():
        pytest.fail(f"{GOLDEN} is missing: write it with `python tests/test_exercise_feedback.py --write`")
    return json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("name", sorted(tc.ANSWERS))
def test_each_answer_gets_the_feedback_written_down(name):
    want = _golden()[name]
    got = {k: feedback(getattr(ex, name), fn) for k, fn in _answers()[name].items()}
    assert set(got) == set(want), "answers changed: rewrite the golden file"
    for k in want:
        assert got[k] == want[k], f"{name}, {k} answer:\n got {got[k]}\nwant {want[k]}"


def test_the_feedback_separates_right_from_wrong():
    # the golden file itself must make sense: right answers pass with a "correct" line, stubs return False with
    # "not solved yet", every other answer raises an AssertionError with a message
    for name, answers in _golden().items():
        assert answers["right"][:2] == ["returned", True] and answers["right"][2].startswith("correct"), name
        for k in ("stub", "stub without a name"):
            assert answers[k][:2] == ["returned", False] and "not solved yet" in answers[k][2], (name, k)
        assert answers["stub without a name"][2].startswith("your function: not solved yet"), name
        for k, v in answers.items():
            if k not in ("right", "stub", "stub without a name"):
                assert v[:2] == ["raised", "AssertionError"] and v[2], (name, k, v)


if __name__ == "__main__":
    if "--write" in sys.argv:
        GOLDEN.write_text(json.dumps(everything(), indent=1, ensure_ascii=False) + "\n")
        print("wrote", GOLDEN)
