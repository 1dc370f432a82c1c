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

sys.path.insert(0, str(Path(__file__).resolve().parent))
import test_exercise_checkers as tc  # noqa: E402  (the right and typical wrong answers)

GOLDEN = Path(__file__).resolve().parent / "data" / "exercise_feedback.json"


def _more_wrong_answers() -> dict[str, dict]:
    """checker -> {name: a wrong answer}, one per hint the checker names beyond the typical one."""
    mn = np.minimum
    return {
        "check_td_target": {
            "bootstraps after a terminal state": lambda r, d, q, g: r + g * q,
            "mask inverted": lambda r, d, q, g: r + g * d * q,
            "no discount": lambda r, d, q, g: r + (1 - d) * q,
            "no reward": lambda r, d, q, g: g * (1 - d) * q,
        },
        "check_sac_target": {
            "+ alpha log pi": lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * (mn(q1, q2) + al * lp),
            "bootstraps through terminals": lambda r, d, q1, q2, lp, al, g: r + g * (mn(q1, q2) - al * lp),
            "entropy outside the discount": lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * mn(q1, q2) - al * lp,
            "no entropy term": lambda r, d, q1, q2, lp, al, g: r + g * (1 - d) * mn(q1, q2),
        },
        "check_final_strategy": {"one past the end": lambda i, s, n, c: (s + n) % c},
        "check_future_strategy": {
            "anywhere in the episode": lambda idx, s, n, c, rng: (s[idx] + rng.integers(0, n[idx])) % c,
            "no wrap": lambda idx, s, n, c, rng: s[idx] + (idx - s[idx]) % c,
            "floats": lambda idx, s, n, c, rng: idx.astype(float),
        },
        "check_superiority": {"ties count 0": lambda a, b: float(np.mean([x > y for x in a for y in b])),
                              "means compared": lambda a, b: float(np.mean(a) > np.mean(b))},
        "check_sparse_reward": {"0/1 instead of -1/0": lambda a, d, t: np.all(np.abs(np.asarray(a) - d) < t, axis=-1) * 1.0,
                                "<= threshold": lambda a, d, t: np.all(np.abs(np.asarray(a) - d) <= t, axis=-1) - 1.0},
        "check_penalty": {"penalty when not tested": lambda t, m, h: (-float(h), 1.0) if m else None,
                          "penalty -1": lambda t, m, h: (-1.0, 1.0) if t and m else None},
        "check_bounded_critic": {"unbounded": lambda x, H, q0: np.asarray(x, dtype=float) + q0,
                                 "wrong sign": lambda x, H, q0: H / (1 + np.exp(-np.asarray(x)))},
        "check_hindsight_action": {"always what was achieved": lambda lvl, a, reached, ach: ach},
        "check_normalise": {"not shifted to [-1, 0]": lambda e, lo, hi: np.clip((np.asarray(e) - lo) / (hi - lo), 0, 1)},
        "check_slowness": {
            "no hinge": lambda zt, zn, zf, m: ((zt - zn) ** 2).mean(-1) + (m - ((zt - zf) ** 2).mean(-1)),
            "far pair pulled": lambda zt, zn, zf, m: ((zt - zn) ** 2).mean(-1) + ((zt - zf) ** 2).mean(-1),
        },
        "check_anchors": {"highest losses": lambda losses, k: list(np.argsort(losses)[::-1][: int(k * len(losses))])},
        "check_auc": {"sum": lambda s: float(np.sum(s))},
        "check_curriculum_probs": {
            "no max subtracted": lambda D, tau: np.exp(-np.asarray(D) / tau) / np.exp(-np.asarray(D) / tau).sum(),
            "tau multiplies": lambda D, tau: tc.ANSWERS["check_curriculum_probs"][0](np.asarray(D) * tau * tau, tau),
        },
        "check_ng_shaping": {"no gamma": lambda p, pn, g, d: (1 - d) * pn - p,
                             "the paper's difference": lambda p, pn, g, d: pn - p},
        "check_saturation": {"share below 3": lambda u: float(np.mean(np.abs(u) < 3))},
        "check_verdict": {f"{k}={v}": (lambda kw: (lambda a, b: tc._verdict(a, b, **kw)))({k: v})
                          for k, v in (("z", True), ("pooled", True), ("ddof", 0))},
        "check_goal_dims": {"first dims": lambda o, g: np.arange(g.shape[1])},   # None: the "returns None" answer
        "check_threshold": {"zero": lambda r, a: 0.0},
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
