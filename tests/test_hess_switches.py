"""HESS as HESS in hac-reg: the dense low-level reward, offsets sized to one attempt, anchors by the triplet loss,
and hit rates split by who chose the subgoal. Each test fails when its switch is broken."""

import numpy as np
import pytest

from hrl_edu import rchac, train
from hrl_edu import regularisation as reg

SMALL = {"levels": "2", "time_scales": "10,10", "hac.batch_size": "64", "updates_per_episode": "5",
         "learning_starts_episodes": "1", "min_buffer_size": "10", "ddpg.hidden": "32,32",
         "regularisation.first_update": "1", "regularisation.interval": "1", "regularisation.steps_per_update": "20",
         "regularisation.c": "5"}


def _agent(**hr):
    env = train.make_env("PointFourRooms-v0")
    sections = train._algo("hac-reg").defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(), SMALL)
    for k, v in hr.items():
        setattr(sections["hac_reg"], k, v)
    sections["hac_reg"].__post_init__()
    return train._algo("hac-reg").build(env, sections, 0), env


def _batch(agent, n=6):
    nxt = np.random.default_rng(0).normal(size=(n, 4)).astype(np.float32)
    z = agent.phi_bar(nxt)
    goal = np.where(np.arange(n)[:, None] < n // 2, z, z + np.array([0.3, 0.4])).astype(np.float32)  # half reached
    return {"obs": nxt, "next_obs": nxt, "goal": goal, "action": np.zeros((n, 2), np.float32),
            "reward": np.full(n, -1.0, np.float32), "terminated": np.zeros(n, np.float32), "kind": np.zeros(n, np.int8)}


def test_dense_reward_is_hess_distance_in_raw_latent_units():
    np.testing.assert_allclose(reg.dense_reward([[3.0, 4.0], [0.0, 0.0]], [[0.0, 0.0], [0.0, 0.0]]), [-0.5, 0.0])
    np.testing.assert_allclose(reg.dense_reward([[3.0, 4.0]], [[0.0, 0.0]], scale=1.0), [-5.0])


def test_dense_switch_rewards_level0_by_the_latent_distance_and_terminates_on_hits():
    agent, _ = _agent(low_reward="dense")
    batch = _batch(agent)
    agent._recompute_hook(0, batch)
    # the far half is (0.3, 0.4) phi_bar = (3, 4) raw away: -0.1 * 5; the reached half is 0 away
    np.testing.assert_allclose(batch["reward"], [0, 0, 0, -0.5, -0.5, -0.5], atol=1e-5)
    np.testing.assert_array_equal(batch["terminated"], [1, 1, 1, 0, 0, 0])
    sparse, _ = _agent()
    assert sparse.hr.low_reward == "sparse"  # today's default: the hit test
    b2 = _batch(sparse)
    sparse._recompute_hook(0, b2)
    np.testing.assert_array_equal(b2["reward"], [0, 0, 0, -1, -1, -1])


def test_margin_offsets_scale_the_action_to_one_attempt_and_back():
    agent, _ = _agent(offsets="margin", reach_multiple=2.0)
    rho = 2.0 * np.sqrt(agent.rep.config.margin) / agent.hr.latent_scale / agent.hr.subgoal_bound
    assert agent.offset_scale == pytest.approx(rho) and rho != 1.0
    agent._training = box_training = False  # outside an episode
    start, a = np.array([0.2, -0.1], np.float32), np.array([0.5, -1.0], np.float32)
    goal = agent._lower_goal(1, a, start)
    np.testing.assert_allclose(goal, start + rho * a, rtol=1e-6)
    agent._sub = goal  # reached exactly: the hindsight action is the action itself
    np.testing.assert_allclose(agent._achieved_action(1, start), a, rtol=1e-5)
    box, _ = _agent()
    agent._sub = start + np.array([10.0, 0.0], np.float32)  # moved far beyond the box: clipped to its edge
    np.testing.assert_allclose(agent._achieved_action(1, start), [agent.hr.subgoal_bound, 0.0], rtol=1e-6)
    box._training = box_training
    assert box.offset_scale == 1.0  # today's default: the action is the offset
    np.testing.assert_allclose(box._lower_goal(1, a, start), start + a)


def test_attempt_reach_is_the_rms_latent_move_over_one_attempt():
    t = np.arange(10.0)
    z = np.stack([0.3 * t, 0.4 * t], 1)  # 0.5 per step along a line
    eps = np.repeat([0, 1], 5)  # two episodes of 5 steps: pairs 2 apart never cross them
    # each pair (t, t + 2) moves (0.6, 0.8): RMS over the two dims sqrt((0.36 + 0.64) / 2)
    assert reg.attempt_reach(z, eps, 2) == pytest.approx(np.sqrt(0.5))
    assert reg.attempt_reach(z, eps, 5) == 0.0  # no pair within an episode
    with pytest.raises(ValueError, match="steps must be >= 1; got 0"):
        reg.attempt_reach(z, eps, 0)


def test_measured_offsets_follow_the_reach_after_each_phi_update():
    agent, env = _agent(offsets="measured", reach_multiple=1.5)
    assert agent.offset_scale == 1.0  # before phi is learned
    stats = agent.run_episode(env, train=True, seed=0)  # first_update = 1: phi learned after this episode
    states, _, eps, _ = agent._stored()
    reach = reg.attempt_reach(agent.phi_bar(states), eps, agent.levels[0].H)
    assert reach > 0 and stats["phi_attempt_reach"] == pytest.approx(reach)
    assert agent.offset_scale == pytest.approx(1.5 * reach / agent.hr.subgoal_bound)
    assert stats["offset_scale"] == pytest.approx(agent.offset_scale)


def test_loss_ranking_anchors_the_lowest_triplet_loss_states():
    rng = np.random.default_rng(0)
    states = rng.normal(size=(60, 3)).astype(np.float32)
    eps = np.repeat(np.arange(3), 20)
    rep = reg.Representation(3, reg.RegularisationConfig(c=5, steps_per_update=2, batch_size=8), seed=0)
    rep.update(states, eps, episode=10)  # the first round anchors nothing (no phi_old yet)
    losses = rng.permutation(60) / 60.0
    out = rep.update(states, eps, priorities=losses, episode=20)  # rank=None: the triplet losses (HESS)
    np.testing.assert_array_equal(np.sort(out["stable"]), np.sort(np.argsort(losses)[:18]))
    critic = rep.update(states, eps, priorities=losses, rank=-losses, episode=30)  # by the critic instead
    np.testing.assert_array_equal(np.sort(critic["stable"]), np.sort(np.argsort(-losses)[:18]))


def test_hit_rates_are_split_by_active_and_policy_subgoals_and_measured_at_evaluation(monkeypatch):
    agent, env = _agent()
    agent.run_episode(env, train=True, seed=0)  # phi learned: active choices may happen from now on
    monkeypatch.setattr(agent, "p_active", lambda: 1.0)
    stats = agent.run_episode(env, train=True, seed=1)
    hit_a, n_a, _ = agent._split["active"]
    hit_p, n_p, _ = agent._split.get("policy", [0.0, 0.0, 0.0])
    assert n_a > 0 and stats["l1_hit_active"] == pytest.approx(hit_a / n_a)
    assert n_a + n_p == agent._proposed[1] and hit_a + hit_p == agent._hit[1]  # the split covers every subgoal
    assert stats["l1_miss_dist_active"] >= 0.0
    agent.diagnostics()  # clears what earlier evaluations left
    hits = proposed = 0
    for i in range(2):
        agent.run_episode(env, train=False, seed=100 + i)
        hits, proposed = hits + agent._hit[1], proposed + agent._proposed[1]  # HAC's own count of the episode
    out = agent.diagnostics()
    assert "eval_l1_hit_active" not in out  # greedy evaluation: no active choices
    assert proposed > 0 and out["eval_l1_hit_policy"] == pytest.approx(hits / proposed)
    assert out["eval_l1_miss_dist_policy"] >= 0.0
    assert "eval_l1_hit_policy" not in agent.diagnostics()  # each evaluation's tally is read once


def test_bad_values_are_refused():
    with pytest.raises(ValueError, match="low_reward 'shaped' unknown; allowed: sparse, dense"):
        rchac.HACRegConfig(low_reward="shaped")
    with pytest.raises(ValueError, match="needs recompute_rewards=True"):
        rchac.HACRegConfig(low_reward="dense", recompute_rewards=False)
    with pytest.raises(ValueError, match="offsets 'big' unknown; allowed: box, measured, margin"):
        rchac.HACRegConfig(offsets="big")
    with pytest.raises(ValueError, match="needs relative_subgoals=True"):
        rchac.HACRegConfig(offsets="margin", relative_subgoals=False)
    with pytest.raises(ValueError, match="dense_scale must be > 0"):
        rchac.HACRegConfig(dense_scale=0.0)


def test_the_hess_setup_overrides_apply():
    env = train.make_env("PointFourRooms-v0")
    sections = train._algo("hac-reg").defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(), dict(rchac.HESS_SETUP))
    hr, rg = sections["hac_reg"], sections["regularisation"]
    assert (hr.low_reward, hr.ranking, hr.active, hr.offsets) == ("dense", "loss", True, "measured")
    assert (rg.lr, rg.steps_per_update) == (1e-4, 50_000)
