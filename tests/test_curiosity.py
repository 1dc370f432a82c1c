"""CHAC curiosity: bounded, exact when eta = 1, and its forward model learns."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrl_edu.curiosity import (
    Curiosity,
    CuriosityConfig,
    RunningMinMax,
    WindowRange,
    mix,
    normalise,
    prediction_error,
)


def _batch(rng, n=128, obs=4, act=2):
    s = rng.normal(size=(n, obs)).astype(np.float32)
    a = rng.uniform(-1, 1, (n, act)).astype(np.float32)
    s2 = s + 0.1 * np.concatenate([a, a], -1)  # a simple linear dynamics to learn
    return {"obs": s, "action": a, "next_obs": s2.astype(np.float32), "reward": -rng.integers(0, 2, n).astype(np.float32)}


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.0, 1.0))
def test_curiosity_reward_within_minus_one_and_zero(seed, eta):
    rng = np.random.default_rng(seed)
    cur = Curiosity(4, 2, CuriosityConfig(eta=eta, hidden=(16,), normalisation="minmax"), capacity=200,
                    seed=seed % 100)
    for _ in range(4):  # later batches fall outside the frozen min/max: still bounded
        b = _batch(rng)
        b["next_obs"] *= rng.uniform(0.1, 10)
        mixed, diag = cur.reward(b)
        assert -1 <= diag["curiosity_p10"] and diag["curiosity_p90"] <= 0
        # r = eta r_e + (1 - eta) r_c, r_c = clip((e - lo) / (hi - lo), 0, 1) - 1, written out here
        err, lo, hi = cur.error(b["obs"], b["action"], b["next_obs"]), cur.minmax.lo, cur.minmax.hi
        r_c = np.clip((err - lo) / (hi - lo), 0, 1) - 1 if hi > lo else np.full(len(err), -1.0)
        np.testing.assert_allclose(mixed, eta * b["reward"] + (1 - eta) * r_c, rtol=1e-5, atol=1e-6)
        assert (mixed >= -1).all() and (mixed <= 0).all()
    assert cur.minmax.frozen


def test_eta_one_gives_the_extrinsic_reward_exactly():
    r = np.array([-1.0, 0.0, -1.0, -27.0], np.float32)
    np.testing.assert_array_equal(mix(r, np.array([-0.3, -0.9, 0.0, -1.0]), 1.0), r)
    cur = Curiosity(4, 2, CuriosityConfig(eta=1.0, hidden=(16,)))
    b = _batch(np.random.default_rng(0))
    mixed, _ = cur.reward(b)
    np.testing.assert_array_equal(mixed, b["reward"])


def test_normalisation_step_by_step():
    err = np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(normalise(err, 1.0, 3.0), [-1.0, -0.5, 0.0])
    np.testing.assert_allclose(normalise(np.array([5.0, 0.0]), 1.0, 3.0), [0.0, -1.0])  # clipped outside the range
    assert (normalise(err, 2.0, 2.0) == -1).all()
    assert prediction_error(np.zeros((2, 3)), np.ones((2, 3))).tolist() == [1.0, 1.0]


def test_minmax_freezes_after_capacity():
    mm = RunningMinMax(freeze_after=4)
    mm.update(np.array([1.0, 2.0]))
    mm.update(np.array([0.5, 3.0]))
    mm.update(np.array([-10.0, 10.0]))  # ignored: frozen
    assert (mm.lo, mm.hi, mm.frozen) == (0.5, 3.0, True)
    free = RunningMinMax(None)
    free.update(np.arange(10.0))
    free.update(np.array([100.0]))
    assert free.hi == 100 and not free.frozen


def test_forward_model_loss_falls_on_a_fixed_batch():
    cur = Curiosity(4, 2, CuriosityConfig(hidden=(64, 64)), seed=0)
    b = _batch(np.random.default_rng(1))
    losses = [cur.train_step(b) for _ in range(200)]
    assert losses[-1] < 0.1 * losses[0]
    err_after = cur.error(b["obs"], b["action"], b["next_obs"]).mean()
    assert err_after < 0.1 * losses[0]


def test_no_penalty_switch_keeps_penalties_untouched():
    cur = Curiosity(4, 2, CuriosityConfig(eta=0.5, hidden=(16,), apply_to="no_penalty"))
    b = _batch(np.random.default_rng(2))
    b["reward"][:10] = -27.0
    mask = b["reward"] == -27.0
    mixed, _ = cur.reward(b, penalty_mask=mask)
    assert (mixed[mask] == -27.0).all() and not np.array_equal(mixed[~mask], b["reward"][~mask])


def test_bad_config():
    with pytest.raises(ValueError, match="eta must be in"):
        CuriosityConfig(eta=1.5)
    with pytest.raises(ValueError, match="apply_to"):
        CuriosityConfig(apply_to="some")


def test_constant_signal_is_the_rescaling_without_surprise():
    cfg = CuriosityConfig(eta=0.5, hidden=(16,), signal="constant")
    cur = Curiosity(4, 2, cfg, seed=0)
    b = _batch(np.random.default_rng(1))
    before = [p.detach().clone() for p in cur.model.parameters()]
    mixed, info = cur.reward(b)
    np.testing.assert_allclose(mixed, 0.5 * b["reward"] - 0.5)  # eta r_e + (1 - eta)(-1)
    assert cur.train_step(b) == 0.0
    assert all((p == q).all() for p, q in zip(before, cur.model.parameters(), strict=True))  # nothing learned
    assert info["curiosity_mean"] == -1.0


def _shrinking_errors(normalisation):
    """A forward model that learns: each batch's errors are 10x smaller than the last, spread the same way.
    Returns the per-batch r_c of the last batch under ``normalisation`` (CHAC's frozen min/max or the window)."""
    cur = Curiosity(4, 2, CuriosityConfig(hidden=(16,), normalisation=normalisation, window=100, window_trim=0.0),
                    capacity=200)
    base = np.linspace(1.0, 2.0, 100)
    out = []
    for k in range(6):
        err = base * 10.0 ** -k
        cur.minmax.update(err)
        out.append(normalise(err, cur.minmax.lo, cur.minmax.hi))
    return out[-1]


def test_window_keeps_the_surprise_informative_where_chacs_range_freezes():
    # CHAC's range froze on the untrained model's large errors: late errors all map to -1, a constant
    late_chac = _shrinking_errors("minmax")
    np.testing.assert_allclose(late_chac, -1.0, atol=1e-3)
    # the window follows the model: the late batch spans the whole [-1, 0] and ranks its transitions
    late_win = _shrinking_errors("window")
    assert late_win.min() == -1.0 and late_win.max() == 0.0
    assert np.all(np.diff(late_win) > 0)


def test_window_range_holds_the_last_errors_only():
    w = WindowRange(size=4, trim=0.0)
    w.update(np.array([100.0, -100.0]))
    w.update(np.array([1.0, 2.0, 3.0, 4.0]))  # the extremes leave the window
    assert (w.lo, w.hi) == (1.0, 4.0)
    w.update(np.array([5.0]))
    assert (w.lo, w.hi) == (2.0, 5.0)
    with pytest.raises(ValueError, match="window_trim"):
        WindowRange(10, trim=0.5)


def test_error_accepts_float64_batches():
    cur = Curiosity(4, 2, CuriosityConfig(hidden=(16,)))
    rng = np.random.default_rng(0)
    b64 = {k: v.astype(np.float64) for k, v in _batch(rng).items()}
    e64 = cur.error(b64["obs"], b64["action"], b64["next_obs"])
    e32 = cur.error(*(b64[k].astype(np.float32) for k in ("obs", "action", "next_obs")))
    np.testing.assert_allclose(e64, e32)
    mixed, info = cur.reward(b64)
    assert mixed.shape == (len(b64["reward"]),) and info["curiosity_p10"] <= info["curiosity_p90"]


def test_a_checkpoint_of_the_other_normalisation_is_refused():
    a = Curiosity(4, 2, CuriosityConfig(hidden=(16,), normalisation="minmax"))
    b = Curiosity(4, 2, CuriosityConfig(hidden=(16,)))
    with pytest.raises(ValueError, match="normalisation='minmax'"):
        b.load_state_dict(a.state_dict())


def test_a_run_saved_before_the_window_normalisation_loads_as_it_was_made():
    """A config.json without ``normalisation`` (made when CHAC's min/max was the only one) loads with min/max."""
    from hrl_edu import train

    run = train.load_run(Path(__file__).resolve().parents[1] / "data" / "rchac" / "runs" / "point_rchac" / "Point_rchac_s0")
    assert run.sections["curiosity"].normalisation == "minmax"
    assert run.sections["regularisation"].stable_reduce == "sum"
    assert run.sections["hac_reg"].novelty == "visits"


def _surprise_and_control(signal, normalisation, n=4096):
    """r_c of one fixed batch from twin forward models (same seed): the surprise itself and the ``signal`` control."""
    b = _batch(np.random.default_rng(7), n=n)
    out = {}
    for sig in ("surprise", signal):
        cur = Curiosity(4, 2, CuriosityConfig(eta=0.0, hidden=(16,), signal=sig, normalisation=normalisation,
                                              window=n), capacity=10 * n, seed=3)
        out[sig], _ = cur.reward(b)  # eta = 0: the mixed reward is r_c itself
    return out["surprise"], out[signal]


@pytest.mark.parametrize("normalisation", ["window", "minmax"])
def test_matched_control_has_the_surprise_moments_but_not_its_pairing(normalisation):
    surprise, matched = _surprise_and_control("matched", normalisation)
    assert surprise.std() > 0.05  # a signal with spread to match
    assert abs(matched.mean() - surprise.mean()) < 0.02
    assert abs(matched.std() - surprise.std()) < 0.02
    assert abs(np.corrcoef(matched, surprise)[0, 1]) < 0.1  # independent of the transition


@pytest.mark.parametrize("normalisation", ["window", "minmax"])
def test_shuffled_control_is_a_permutation_of_the_surprise(normalisation):
    surprise, shuffled = _surprise_and_control("shuffled", normalisation)
    np.testing.assert_allclose(np.sort(shuffled), np.sort(surprise))  # the same values ...
    assert np.mean(shuffled != surprise) > 0.9  # ... in another order
    assert abs(np.corrcoef(shuffled, surprise)[0, 1]) < 0.1


@pytest.mark.parametrize("signal", ["matched", "shuffled"])
def test_controls_train_the_forward_model_and_resume_their_draws(signal):
    cur = Curiosity(4, 2, CuriosityConfig(hidden=(16,), signal=signal), seed=0)
    b = _batch(np.random.default_rng(1))
    before = [p.detach().clone() for p in cur.model.parameters()]
    assert cur.train_step(b) > 0.0
    assert any((p != q).any() for p, q in zip(before, cur.model.parameters(), strict=True))
    twin = Curiosity(4, 2, CuriosityConfig(hidden=(16,), signal=signal), seed=5)
    twin.load_state_dict(cur.state_dict())
    np.testing.assert_array_equal(cur.reward(b)[0], twin.reward(b)[0])  # the control's generator resumes too


def test_bad_signal_is_refused():
    with pytest.raises(ValueError, match="signal 'noise' unknown; allowed: surprise, constant, matched, shuffled"):
        CuriosityConfig(signal="noise")
