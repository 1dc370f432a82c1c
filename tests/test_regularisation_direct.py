"""hrl_edu.regularisation on tiny hand-made inputs: the losses and the schedule written out, the selection and the
sampling at their edges and ties, novelty and potential tables, the active choice, the config's messages, and one
representation round with phi a fixed linear map, so that every loss, priority and drift has a closed form.

Each test pins one behaviour that tests/test_regularisation.py leaves open (mutation testing found them: see
data/benchmarks/mutation.md). Expected values are written out by hand.
"""

import copy
import math

import numpy as np
import pytest
import torch
from messages import full
from torch import nn

from hrl_edu import regularisation
from hrl_edu.regularisation import (
    LatentCounts,
    LatentPotential,
    RegularisationConfig,
    Representation,
    TopShare,
    active_probability,
    attempt_reach,
    cell_future_counts,
    choose_subgoal,
    dense_reward,
    future_counts,
    prioritised_indices,
    select_stable,
    slowness_loss,
    stability_loss,
    stability_weight,
)


# ------------------------------------------------------------------------- the losses
def test_slowness_loss_is_per_row_with_the_default_margin_one():
    z_t = torch.tensor([[1.0, 1.0], [1.0, 1.0]])
    z_next = torch.tensor([[1.0, 1.0], [1.0, 3.0]])
    z_far = torch.tensor([[1.5, 1.5], [3.0, 1.0]])
    # row 0: near 0, far 1 - (.25 + .25) / 2 = .75; row 1: near (0 + 4) / 2 = 2, far max(0, 1 - 2) = 0
    assert slowness_loss(z_t, z_next, z_far).tolist() == [0.75, 2.0]


def test_stability_loss_mean_and_sum_over_three_rows_of_two_dims():
    z = torch.tensor([[1.0, 2.0], [0.0, 0.0], [3.0, 0.0]])
    old = torch.zeros(3, 2)
    # squared drift [[1, 4], [0, 0], [9, 0]]: row means (2.5, 0, 4.5), row sums (5, 0, 9)
    assert float(stability_loss(z, old, 0.5)) == pytest.approx(0.5 * 7.0 / 3.0, rel=1e-6)
    assert float(stability_loss(z, old, 0.5, "mean")) == pytest.approx(0.5 * 7.0 / 3.0, rel=1e-6)
    assert float(stability_loss(z, old, 0.5, "sum")) == pytest.approx(0.5 * 14.0 / 3.0, rel=1e-6)
    assert float(stability_loss(z[:1], old[:1], 0.5)) == pytest.approx(1.25)  # a single row counts
    empty = stability_loss(torch.zeros(0, 2), torch.zeros(0, 2), 0.5)
    assert float(empty) == 0.0  # no rows: 0, not nan
    with pytest.raises(ValueError, match=full("stable_reduce 'max' unknown; allowed: mean, sum")):
        stability_loss(z, old, 0.5, "max")


def test_stability_weight_schedule_and_its_defaults():
    assert stability_weight(500, 0.1) == 0.01 * 0.1  # factor 0.01 up to episode 500 included
    assert stability_weight(501, 0.1) == 0.1
    assert stability_weight(5, 0.5, 0.2, 5) == 0.1 and stability_weight(6, 0.5, 0.2, 5) == 0.5
    assert stability_weight(None, 0.5, 0.2, 5) == 0.5
    assert type(stability_weight(3, 1, 1, 5)) is float


# ------------------------------------------------------------------------- selection, sampling
def test_select_stable_default_k_the_edges_and_ties_by_index():
    assert select_stable(np.arange(10.0)).tolist() == [0, 1, 2]  # k = 0.3, paper
    assert select_stable(np.arange(4.0), k=0.0).tolist() == []
    assert select_stable(np.arange(4.0), k=0.0, mode="code").tolist() == [0, 1, 2, 3]
    assert select_stable(np.arange(4.0), k=1.0).tolist() == [0, 1, 2, 3]
    assert select_stable(np.arange(4.0), k=1.0, mode="code").tolist() == []
    ties = np.r_[np.ones(20), np.zeros(20)]  # equal losses keep their order
    np.testing.assert_array_equal(select_stable(ties, k=0.5), np.arange(20, 40))
    with pytest.raises(ValueError, match=full("stable_selection 'best' unknown; allowed: paper, code")):
        select_stable(ties, mode="best")


def test_prioritised_indices_default_half_one_entry_a_pool_of_one_and_ties_by_index():
    rng = np.random.default_rng(0)
    idx = prioritised_indices(np.arange(10.0), 200, rng)  # hi_ratio 0.5: the five highest
    assert set(idx.tolist()) == {5, 6, 7, 8, 9}
    assert prioritised_indices([3.0], 4, rng).tolist() == [0, 0, 0, 0]
    assert set(prioritised_indices([0.0, 5.0, 1.0], 50, rng, hi_ratio=0.0).tolist()) == {1}  # at least one
    ties = np.r_[np.zeros(20), np.ones(20)]  # the top quarter of 20 equal ones: the first 10 of them
    assert set(prioritised_indices(ties, 400, rng, hi_ratio=0.25).tolist()) == set(range(20, 30))
    with pytest.raises(ValueError, match=full("no states to sample from")):
        prioritised_indices([], 1, rng)


def test_active_probability_written_out():
    assert active_probability(0.05) == 0.5  # x = 0.5: e^0.5 / (e^0.5 + e^0.5)
    assert active_probability(0.0) == pytest.approx(math.e / (math.e + 1.0), rel=1e-12)
    assert active_probability(0.12) == pytest.approx(math.exp(-0.2) / (math.exp(-0.2) + math.exp(1.2)), rel=1e-12)


# ------------------------------------------------------------------------- reward, reach
def test_dense_reward_is_minus_a_tenth_of_each_rows_distance_in_float32():
    goal = np.ones((3, 2))
    r = dense_reward(goal + [[3.0, 4.0], [0.0, 1.0], [6.0, 8.0]], goal)
    assert r.dtype == np.float32
    np.testing.assert_array_equal(r, np.float32([-0.5, -0.1, -1.0]))


def test_attempt_reach_pairs_of_one_episode_written_out():
    z = [[0.0, 0.0], [3.0, 4.0], [3.0, 4.0], [100.0, 100.0]]
    ep = [0, 0, 0, 1]
    # steps 1: pairs (0, 1), (1, 2); squares 9, 16, 0, 0 -> sqrt(25 / 4)
    assert attempt_reach(z, ep, 1) == 2.5
    assert attempt_reach(z, ep, 2) == math.sqrt(12.5)  # the pair (0, 2) only
    assert attempt_reach([[0.0], [5.0], [8.0], [8.0]], [0, 1, 1, 1], 1) == math.sqrt(4.5)  # pairs (1, 2), (2, 3)
    assert attempt_reach(z, [0, 1, 2, 3], 1) == 0.0  # no pair within an episode
    assert attempt_reach(z[:2], ep[:2], 2) == 0.0  # too short
    with pytest.raises(ValueError, match=full("steps must be >= 1; got 0")):
        attempt_reach(z, ep, 0)


def test_attempt_reach_of_float32_latents_is_computed_in_float64():
    z = np.float32([[0.0], [0.1], [0.3]])
    d1, d2 = float(z[1, 0]), float(z[2, 0]) - float(z[1, 0])
    assert attempt_reach(z, [0, 0, 0], 1) == pytest.approx(math.sqrt((d1 * d1 + d2 * d2) / 2), rel=1e-14)


# ------------------------------------------------------------------------- novelty, potential
def test_latent_counts_default_cell_integer_keys_and_float_counts():
    assert LatentCounts().keys([[2.9, 3.0], [-0.1, 6.0]]) == [(0, 1), (-1, 2)]  # cell 3
    assert LatentCounts(2.0).keys([[3.0, -1.0]]) == [(1, -1)]
    assert all(isinstance(i, np.integer) for i in LatentCounts().keys([[2.9, 3.0]])[0])
    c = LatentCounts(1.0)
    c.add([[0.5, 0.5]])
    n = c.count([[0.5, 0.5], [5.0, 5.0]])
    assert n.dtype == np.float64 and n.tolist() == [1.0, 0.0]
    with pytest.raises(ValueError, match=full("cell size must be > 0; got 0")):
        LatentCounts(0)


def test_future_counts_default_gamma():
    np.testing.assert_allclose(future_counts(np.array([1.0, 1.0])), [1.99, 1.0], rtol=1e-15)


def test_cell_future_counts_averages_future_counts_per_cell():
    counts = LatentCounts(1.0)
    counts.add([[0.5, 0.5], [0.5, 0.5], [1.5, 0.5]])  # cell (0, 0) twice, (1, 0) once
    trajs = [np.zeros((0, 2)), [[0.5, 0.5], [1.5, 0.5]], [[0.2, 0.2]]]
    # trajectory 1: N = (2 + 0.5 * 1, 1); trajectory 2: N = 2; cell (0, 0): mean(2.5, 2)
    assert cell_future_counts(trajs, counts, gamma=0.5) == {(0, 0): 2.25, (1, 0): 1.0}
    assert cell_future_counts(trajs[1:2], counts) == {(0, 0): 2.99, (1, 0): 1.0}  # gamma 0.99


def test_cell_future_counts_bins_float32_states_in_float64():
    counts = LatentCounts(0.1)
    z = np.float32([[-9.8]])  # -9.80000019... / 0.1 = -98.0000019: cell -99 (float32 arithmetic says -98)
    counts.add(z.astype(np.float64))
    assert cell_future_counts([z], counts) == {(-99,): 1.0}


def test_latent_potential_default_cell_and_zero_for_unvisited_cells():
    pot = LatentPotential()
    pot.add([2.9, 0.0], 1.5)
    v = pot.value([[3.1, 0.0], [0.0, 2.0], [10.0, 10.0]])
    assert v.dtype == np.float64 and v.tolist() == [0.0, 1.5, 0.0]


# ------------------------------------------------------------------------- the active choice
def test_choose_subgoal_defaults_radius_twenty_strict_weight_ten_push_five():
    z0 = np.zeros(2)
    # [20, 0] lies exactly on the radius: out; [3, 4] is pushed 5 along (0.6, 0.8)
    np.testing.assert_allclose(choose_subgoal(z0, [[20.0, 0.0], [3.0, 4.0]], [0, 1], [0, 0]), [6.0, 8.0])
    cand = [[1.0, 0.0], [0.0, 1.0]]
    # scores 10.5 + 10 * 0 and 0 + 10 * 1: the second
    np.testing.assert_allclose(choose_subgoal(z0, cand, [10.5, 0.0], [0.0, 1.0]), [0.0, 6.0])
    np.testing.assert_allclose(choose_subgoal(z0, cand, [0.0, 0.0], [1.0, 0.0]), [0.0, 6.0])  # potential adds


def test_choose_subgoal_measures_from_the_current_state():
    z_now = np.array([10.0, 0.0])
    cand = [[10.0, 3.0], [40.0, 0.0]]  # 3 and 30 away
    np.testing.assert_allclose(choose_subgoal(z_now, cand, [0, 0], [0, 0]), [10.0, 8.0])


def test_choose_subgoal_is_float64_returns_the_current_state_as_is_and_pushes_from_1e_9_on():
    g = choose_subgoal([1.0, 1.0], np.float32([[1.0, 1.0]]), [0], [0])
    assert g.dtype == np.float64 and g.tolist() == [1.0, 1.0]
    np.testing.assert_allclose(choose_subgoal([0.0, 0.0], [[1e-9, 0.0]], [0], [0]), [5.0 + 1e-9, 0.0], rtol=1e-15)
    np.testing.assert_allclose(choose_subgoal([0.0, 0.0], [[0.5, 0.0]], [0], [0], delta=1.0), [1.5, 0.0])
    assert choose_subgoal(np.zeros(2, np.longdouble), [[0.5, 0.0]], [0], [0]).dtype == np.float64  # pushed, too


def test_choose_subgoal_scores_float32_potentials_in_float64():
    # 10 * float32(0.1) is 1.0000000149 in float64 (1.0 in float32): above 1.0000000075, so the second wins
    g = choose_subgoal(np.zeros(2), [[1.0, 0.0], [0.0, 1.0]], [0.0, 1.0000000075], np.float32([0.1, 0.0]))
    np.testing.assert_allclose(g, [0.0, 6.0])


# ------------------------------------------------------------------------- the config
def test_config_messages_and_the_smallest_allowed_values():
    with pytest.raises(ValueError, match=full("stable_selection 'best' unknown; allowed: paper, code")):
        RegularisationConfig(stable_selection="best")
    with pytest.raises(ValueError, match=full("stable_reduce 'max' unknown; allowed: mean, sum")):
        RegularisationConfig(stable_reduce="max")
    msg = "stable_coeff, stable_early_factor, stable_switch must be >= 0; got {}, {}, {}"
    for kw, got in (({"stable_coeff": -1.0}, (-1.0, 0.01, 500)), ({"stable_early_factor": -1.0}, (0.1, -1.0, 500)),
                    ({"stable_switch": -1}, (0.1, 0.01, -1))):
        with pytest.raises(ValueError, match=full(msg.format(*got))):
            RegularisationConfig(**kw)
    RegularisationConfig(stable_coeff=0.0)
    RegularisationConfig(stable_early_factor=0.0)
    RegularisationConfig(stable_switch=0)
    RegularisationConfig(latent_dim=1, c=1, interval=1, first_update=1, steps_per_update=1, batch_size=1)
    for name in ("latent_dim", "c", "interval", "first_update", "steps_per_update", "batch_size"):
        with pytest.raises(ValueError, match=full(f"{name} must be >= 1; got 0")):
            RegularisationConfig(**{name: 0})


# ------------------------------------------------------------------------- the representation
def fixed(cfg: RegularisationConfig, w) -> Representation:
    """A Representation whose phi is s -> w * s (1-d states, no bias), optimised by a fresh Adam."""
    rep = Representation(1, cfg, seed=0)
    rep.phi = nn.Linear(1, len(w), bias=False)
    with torch.no_grad():
        rep.phi.weight.copy_(torch.tensor(w).reshape(-1, 1))
    rep.opt = torch.optim.Adam(rep.phi.parameters(), lr=cfg.lr)
    return rep


def frozen(m: nn.Module) -> bool:
    return not any(p.requires_grad for p in m.parameters())


def test_representation_seed_zero_by_default_its_rng_and_the_configs_lr():
    s = np.random.default_rng(1).normal(size=(4, 3))
    np.testing.assert_array_equal(Representation(3)(s), Representation(3, seed=0)(s))
    assert Representation(3, seed=7).rng.integers(0, 1000, 5).tolist() == \
        np.random.default_rng(7).integers(0, 1000, 5).tolist()
    assert Representation(3, RegularisationConfig(lr=0.05)).opt.param_groups[0]["lr"] == 0.05


def test_triplet_indices_are_anchor_successor_and_c_later_of_one_episode():
    ep = np.array([0] * 6 + [1] * 4)
    rep = Representation(2, RegularisationConfig(c=3, hi_ratio=1.0), seed=0)
    a, b, f = rep.triplet_indices(ep, 200, np.ones(10))
    assert a.shape == (200,) and set(a.tolist()) == {0, 1, 2, 6}
    np.testing.assert_array_equal(b, a + 1)
    np.testing.assert_array_equal(f, a + 3)
    half = Representation(2, RegularisationConfig(c=3), seed=0)  # hi_ratio 0.5: the first two of four equal
    assert set(half.triplet_indices(ep, 200, np.ones(10))[0].tolist()) == {0, 1}


def test_update_priorities_are_the_closed_form_triplet_losses_of_the_anchors():
    # phi(s) = s and lr 0: per anchor a, (s_a - s_a+1)^2 + max(0, 2 - (s_a - s_a+2)^2)
    cfg = RegularisationConfig(latent_dim=1, c=2, margin=2.0, steps_per_update=1, batch_size=50, hi_ratio=1.0, lr=0.0)
    rep = fixed(cfg, [1.0])
    states = np.array([[0.0], [0.5], [1.0], [1.25], [1.5], [3.0]])
    given = np.full(6, 7)  # ints: the result is float64 all the same
    res = rep.update(states, np.zeros(6), given)
    assert res["priorities"].dtype == np.float64
    assert res["priorities"].tolist() == [0.25 + 1.0, 0.25 + 1.4375, 0.0625 + 1.75, 0.0625, 7.0, 7.0]
    assert given.tolist() == [7] * 6
    assert res["drift"] == 0.0 and res["stable_weight"] == 0.1


def test_update_first_round_anchors_nothing_and_lambda_follows_the_schedule():
    cfg = RegularisationConfig(c=2, steps_per_update=1, batch_size=4, hidden=(4,), stable_coeff=0.5,
                               stable_early_factor=0.2, stable_switch=5)
    states = np.linspace(0, 1, 20).reshape(10, 2)
    rep = Representation(2, cfg, seed=0)
    assert rep.phi_old is None and rep.state_dict()["phi_old"] is None
    first = rep.update(states, np.zeros(10), episode=5)
    assert first["stable"].shape == (0,) and states[first["stable"]].shape == (0, 2)  # an empty index
    assert first["stability_loss"] == [] and first["stable_weight"] == 0.1
    assert frozen(rep.phi_old)
    assert rep.update(states, np.zeros(10), episode=6)["stable_weight"] == 0.5
    assert rep.update(states, np.zeros(10))["stable_weight"] == 0.5


def test_update_with_lambda_zero_or_no_anchor_has_no_stability_term():
    states = np.linspace(0, 1, 20).reshape(10, 2)
    for kw in ({"stable_coeff": 0.0}, {"stable_k": 0.0}):
        cfg = RegularisationConfig(c=2, steps_per_update=2, batch_size=4, hidden=(4,), **kw)
        rep = Representation(2, cfg, seed=0)
        rep.update(states, np.zeros(10))
        second = rep.update(states, np.zeros(10))
        assert second["stability_loss"] == [] and second["stable"].size == 0, kw


def test_update_anchors_the_lowest_rank_and_checks_its_shape():
    states = np.linspace(0, 1, 20).reshape(10, 2)
    rank = np.arange(10, 0, -1)  # 10, 9, ..., 1: the last states rank best
    for mode, expected in (("paper", [9, 8, 7]), ("code", [6, 5, 4, 3, 2, 1, 0])):
        rep = Representation(2, RegularisationConfig(c=2, steps_per_update=1, batch_size=4, hidden=(4,),
                                                     stable_selection=mode), seed=0)
        rep.update(states, np.zeros(10))
        assert rep.update(states, np.zeros(10), rank=rank)["stable"].tolist() == expected
    with pytest.raises(ValueError, match=full("rank must have one value per state, shape (10,); got (3,)")):
        rep.update(states, np.zeros(10), rank=np.zeros(3))


def test_update_stability_term_averages_a_batch_of_anchored_rows_and_drift_is_the_mean_norm():
    # phi(s) = (w1 s, w2 s), w = (1, 1); anchors: the two best-ranked states, s = 1 and 3. Step 1 has phi = phi_old
    # (term 0); Adam's first step moves each weight by lr = 0.1, so step 2's term is 0.01 * the mean of s^2 over a
    # batch of 16 anchored rows: strictly between 1 and 9 when both anchors are drawn
    states = np.array([[1.0], [3.0], [10.0], [11.0], [12.0], [13.0], [14.0], [15.0], [16.0], [17.0]])
    terms = {}
    for reduce in ("mean", "sum"):
        cfg = RegularisationConfig(latent_dim=2, c=2, steps_per_update=2, batch_size=16, stable_k=0.2,
                                   stable_coeff=1.0, stable_reduce=reduce, lr=0.1, hi_ratio=1.0)
        rep = fixed(cfg, [1.0, 1.0])
        rep.phi_old = copy.deepcopy(rep.phi)  # as after an earlier round
        res = rep.update(states, np.zeros(10), rank=np.arange(10.0))
        assert res["stable"].tolist() == [0, 1] and res["stable_weight"] == 1.0 and frozen(rep.phi_old)
        assert len(res["stability_loss"]) == 2 and res["stability_loss"][0] == 0.0
        terms[reduce] = res["stability_loss"][1]
        dw = (rep.phi.weight - rep.phi_old.weight).detach().numpy().ravel()
        assert res["drift"] == pytest.approx(np.linalg.norm(dw) * np.abs(states).mean(), rel=1e-5)
    assert 1.2 < terms["mean"] / 0.01 < 8.8, terms
    assert terms["sum"] == pytest.approx(2 * terms["mean"], rel=1e-6)  # two equal latent dimensions


def test_state_dict_of_a_fresh_representation_loads_as_fresh_and_phi_old_stays_frozen():
    states = np.linspace(0, 1, 20).reshape(10, 2)
    cfg = RegularisationConfig(c=2, steps_per_update=1, batch_size=4, hidden=(4,))
    trained = Representation(2, cfg, seed=0)
    trained.update(states, np.zeros(10))
    trained.load_state_dict(Representation(2, cfg, seed=1).state_dict())
    assert trained.phi_old is None
    fresh = Representation(2, cfg, seed=1)
    trained.update(states, np.zeros(10))
    fresh.load_state_dict(trained.state_dict())
    assert frozen(fresh.phi_old)


# ------------------------------------------------------------------------- the sorted pool


def test_top_share_of_two_members_is_the_larger_alone_and_its_messages_name_the_bad_values():
    pool = TopShare(np.array([0.2, 0.9]), np.array([0, 1]), hi_ratio=0.5)   # ceil(0.5 * 2) = 1: only the larger
    assert pool.draw(50, np.random.default_rng(0)).tolist() == [1] * 50
    with pytest.raises(ValueError, match=full("no states to sample from")):
        TopShare(np.ones(3), np.array([], int))
    bad = np.array([0.0, 0.5, -2.0, np.nan, 3.0, -4.0, np.inf, -5.0])   # 0 and 0.5 are allowed, the first 3 bad shown
    with pytest.raises(ValueError, match=full("TopShare needs finite priorities >= 0 (triplet losses); "
                                              "got [-2. nan -4.]; use prioritised_indices")):
        TopShare(bad, np.arange(8))
    with pytest.raises(ValueError, match=full("one value per index needed; got 2 indices and 1 values")):
        pool.update([0, 1], [0.5])


@pytest.mark.parametrize("hi_ratio", [0.25, 0.5])
def test_update_draws_from_the_pool_with_the_configs_share_and_re_sorts_priorities_it_cannot_file(hi_ratio,
                                                                                                 monkeypatch):
    monkeypatch.setattr(regularisation, "SORTED_POOL_MIN", 0)   # the pool even for a tiny store
    rng = np.random.default_rng(0)
    states = np.cumsum(rng.normal(0, 0.3, (120, 3)), 0)
    ep_ids = np.repeat(np.arange(3), 40)
    given = rng.uniform(0, 1, 120)
    given_negative = given.copy()
    given_negative[5] = -1.0                   # not a triplet loss: the pool cannot file it, so the update re-sorts
    for p in (given, given_negative):
        out = {}
        for sorted_pool in (True, False):
            cfg = RegularisationConfig(c=5, steps_per_update=20, batch_size=8, hidden=(6,), hi_ratio=hi_ratio,
                                       sorted_pool=sorted_pool)
            out[sorted_pool] = Representation(3, cfg, seed=2).update(states, ep_ids, p)["priorities"]
        np.testing.assert_array_equal(out[True], out[False])
