"""HESS pieces: slowness loss, stability term, selection, prioritisation, novelty, interval."""

import dataclasses

import numpy as np
import pytest
import torch

from hrl_edu.regularisation import (
    LatentCounts,
    LatentPotential,
    RegularisationConfig,
    Representation,
    TopShare,
    active_probability,
    choose_subgoal,
    future_counts,
    prioritised_indices,
    select_stable,
    slowness_loss,
    stability_loss,
)


def test_slowness_loss_zero_when_separated_by_exactly_the_margin():
    z_t = torch.zeros(5, 2)
    z_next = torch.zeros(5, 2)            # near pairs identical: no pull
    z_far = torch.ones(5, 2)              # mean squared distance exactly 1 = margin: no push
    assert torch.allclose(slowness_loss(z_t, z_next, z_far, margin=1.0), torch.zeros(5))
    assert (slowness_loss(z_t, z_next, 0.5 * z_far, margin=1.0) > 0).all()   # too close: pushed apart
    assert (slowness_loss(z_t, z_next + 0.1, z_far, margin=1.0) > 0).all()   # successor drifted: pulled in


def test_stability_zero_for_phi_equal_old_and_counts_only_selected():
    z = torch.randn(10, 2)
    assert stability_loss(z, z.clone(), 0.1) == 0
    losses = np.arange(10.0)
    chosen = select_stable(losses, k=0.3, mode="paper")
    assert sorted(chosen.tolist()) == [0, 1, 2]                  # the 30% best fitted
    code = select_stable(losses, k=0.3, mode="code")
    assert sorted(code.tolist()) == list(range(3, 10))          # HESS's released slice: all but those
    z_old = z.clone()
    z_old[5] += 10.0                                            # a change outside the selected rows ...
    assert stability_loss(z[chosen], z_old[chosen], 0.1) == 0   # ... is not counted


def test_prioritised_sampling_draws_from_the_high_loss_half():
    p = np.arange(100.0)
    idx = prioritised_indices(p, 2000, np.random.default_rng(0), hi_ratio=0.5)
    assert idx.min() >= 50 and len(np.unique(idx)) == 50


def test_the_sorted_pool_draws_what_a_fresh_stable_sort_would_through_ties_and_repeated_updates():
    rng = np.random.default_rng(3)
    p = np.ones(40)                       # all tied at the start, as a round begins: ties go by index
    members = np.flatnonzero(rng.random(40) < 0.7)
    pool = TopShare(p, members, hi_ratio=0.5)
    draws_a, draws_b = np.random.default_rng(9), np.random.default_rng(9)
    for step in range(60):
        want = members[prioritised_indices(p[members], 7, draws_a, 0.5)]
        np.testing.assert_array_equal(pool.draw(7, draws_b), want, err_msg=f"step {step}")
        idx = rng.integers(0, 40, 6)
        idx[1] = idx[0]                   # a repeated index: NumPy keeps the last value, and so must the pool
        p[idx] = np.round(rng.random(6), 1)   # coarse values: new ties
        pool.update(idx, p[idx])
    with pytest.raises(ValueError, match="no states"):
        TopShare(p, np.array([], int))
    with pytest.raises(ValueError, match="finite priorities >= 0"):
        TopShare(-p, members)
    with pytest.raises(ValueError, match="finite priorities >= 0"):
        pool.update([members[0]], [np.nan])
    with pytest.raises(ValueError, match="one value per index"):
        pool.update([members[0], members[1]], [0.5])
    outside = [m for m in (-1, 0, 39, 40, 10**6) if m not in set(members.tolist())]
    before = pool.order.copy()
    pool.update(outside, np.full(len(outside), 9.0))   # not candidates: nothing to re-file, nothing wraps around
    np.testing.assert_array_equal(pool.order, before)
    zero = TopShare(np.array([0.0, -0.0, 0.0, 1.0]), np.arange(4))   # -0.0 files as 0.0: ties by index
    np.testing.assert_array_equal(zero.draw(6, np.random.default_rng(0)),
                                  prioritised_indices(np.array([0.0, -0.0, 0.0, 1.0]), 6, np.random.default_rng(0)))


@pytest.mark.parametrize("stable_coeff", [0.0, 0.1])
def test_a_round_with_the_sorted_pool_is_bit_identical_to_re_sorting_every_step(stable_coeff, monkeypatch):
    from hrl_edu import regularisation

    monkeypatch.setattr(regularisation, "SORTED_POOL_MIN", 0)   # the pool even for a tiny store
    rng = np.random.default_rng(0)
    states = np.concatenate([np.cumsum(rng.normal(0, 0.3, (40, 3)), 0) for _ in range(6)])
    ep_ids = np.repeat(np.arange(6), 40)
    out = {}
    for sorted_pool in (True, False):
        cfg = RegularisationConfig(c=5, steps_per_update=30, batch_size=16, hidden=(8,), stable_coeff=stable_coeff,
                                   stable_switch=0, sorted_pool=sorted_pool)
        rep = Representation(obs_dim=3, config=cfg, seed=1)
        first = rep.update(states, ep_ids)
        second = rep.update(states, ep_ids, first["priorities"])   # a second round: phi_old and the anchors
        out[sorted_pool] = (first, second, rep(states))
    for k in ("slowness_loss", "stability_loss", "priorities"):
        for r in (0, 1):
            np.testing.assert_array_equal(out[True][r][k], out[False][r][k], err_msg=k)
    np.testing.assert_array_equal(out[True][2], out[False][2])
    assert len(set(np.round(out[True][1]["priorities"], 6))) > 10   # the priorities did change, so the pool moved


def test_novelty_counts_grow_with_visits_and_future_counts():
    c = LatentCounts(cell=1.0)
    z = np.array([[0.2, 0.3], [0.7, 0.1], [5.0, 5.0]])
    c.add(z[:2])
    c.add(z[:1])
    assert c.count(z).tolist() == [3.0, 3.0, 0.0]
    np.testing.assert_allclose(future_counts(np.array([1.0, 1.0, 1.0]), gamma=0.5), [1.75, 1.5, 1.0])
    pot = LatentPotential(cell=1.0)
    pot.add([0.1, 0.1], 2.0)
    pot.add([0.2, 0.2], 1.0)
    assert pot.value([[0.5, 0.5]]).tolist() == [3.0]


def test_choose_subgoal_and_active_probability():
    z_now = np.zeros(2)
    cand = np.array([[1.0, 0.0], [0.0, 2.0], [100.0, 0.0]])
    g = choose_subgoal(z_now, cand, novelty=[5, 1, 0], potential=[0, 0, 0], radius=20, delta=1.0)
    np.testing.assert_allclose(g, [0.0, 3.0])     # least visited within the radius, pushed 1 further
    assert choose_subgoal(z_now, cand[2:], [0], [0], radius=20) is None
    assert active_probability(0.0) > 0.7 and active_probability(1.0) < 1e-4


def test_update_interval_and_the_representation_learns():
    cfg = RegularisationConfig(c=5, interval=50, steps_per_update=150, batch_size=64, lr=3e-3, hidden=(32,))
    rep = Representation(obs_dim=2, config=cfg, seed=0)
    assert [e for e in range(1, 201) if rep.due(e)] == [10, 60, 110, 160]
    late = Representation(4, RegularisationConfig(first_update=2, interval=3), seed=0)
    assert [e for e in range(1, 10) if late.due(e)] == [2, 5, 8]
    # random-walk trajectories: nearby-in-time states should map close, 5-apart ones further
    rng = np.random.default_rng(0)
    trajs = [np.cumsum(rng.normal(0, 0.3, (60, 2)), 0) for _ in range(10)]
    states = np.concatenate(trajs)
    ep_ids = np.repeat(np.arange(10), 60)
    first = rep.update(states, ep_ids)
    assert np.mean(first["slowness_loss"][-20:]) < np.mean(first["slowness_loss"][:20])
    z_before = rep(states)
    # the geometry the stability term claims: anchored states drift less from phi_old with it than without.
    # Two copies of phi after round one; round two differs only in lambda (the same triplets and anchors are drawn).
    # (lambda = 1e-12, not 0: lambda = 0 switches the term off, anchors included, and the anchors are compared)
    free = Representation(obs_dim=2, config=dataclasses.replace(cfg, stable_coeff=1e-12), seed=0)
    free.load_state_dict(rep.state_dict())
    rep.config = dataclasses.replace(cfg, stable_coeff=1.0)
    second = rep.update(states, ep_ids, first["priorities"])
    unanchored = free.update(states, ep_ids, first["priorities"])
    assert second["stability_loss"], "the second round must regularise towards phi_old"
    anchors = second["stable"]
    np.testing.assert_array_equal(anchors, unanchored["stable"])
    drift = np.linalg.norm(rep(states[anchors]) - z_before[anchors], axis=1).mean()
    drift_free = np.linalg.norm(free(states[anchors]) - z_before[anchors], axis=1).mean()
    print(f"anchored states' drift: {drift:.4f} with the stability term, {drift_free:.4f} without")
    assert drift < 0.7 * drift_free, (drift, drift_free)


def test_bad_config():
    with pytest.raises(ValueError, match="stable_selection"):
        RegularisationConfig(stable_selection="best")
    with pytest.raises(ValueError, match="k must be a fraction"):
        select_stable(np.ones(3), k=2.0)
    rep = Representation(2, RegularisationConfig(c=50))
    with pytest.raises(ValueError, match="longer than c=50"):
        rep.update(np.zeros((10, 2)), np.zeros(10))


def test_state_dict_round_trip_copies_and_does_not_share_optimiser_buffers():
    rng = np.random.default_rng(0)
    states = np.cumsum(rng.normal(0, 0.3, (120, 2)), 0).astype(np.float32)
    ids = np.repeat(np.arange(4), 30)
    cfg = RegularisationConfig(c=5, steps_per_update=20, batch_size=16, hidden=(16,))
    a = Representation(2, cfg, seed=0)
    a.update(states, ids)
    a.update(states, ids)  # phi_old exists now
    b = Representation(2, cfg, seed=1)
    b.load_state_dict(a.state_dict())
    np.testing.assert_array_equal(a(states), b(states))
    np.testing.assert_array_equal(a.phi_old(torch.as_tensor(states)).detach(), b.phi_old(torch.as_tensor(states)).detach())
    assert b.updates == a.updates == 2
    moments = lambda r: [v.clone() for s in r.opt.state.values() for v in s.values() if torch.is_tensor(v)]  # noqa: E731
    before = moments(a)
    b.update(states, ids)  # training the copy must leave the original's Adam moments alone
    assert all(torch.equal(x, y) for x, y in zip(before, moments(a), strict=True))


def test_the_pool_benchmark_runs_and_finds_the_same_priorities(capsys):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "benchmarks" / "bench_phi_pool.py"
    spec = importlib.util.spec_from_file_location("bench_phi_pool", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    bench.main(["--quick"])
    rows = [ln.split() for ln in capsys.readouterr().out.splitlines() if ln.strip()[:1].isdigit()]
    assert [r[0] for r in rows] == ["2,000", "20,000"] and all(r[-1] == "True" for r in rows)
