"""Invariant tests of the networks and learners (nets, ddpg, sac): tiny nets, fixed batches, seconds."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from hrl_edu.ddpg import DDPG, DDPGConfig, td_target
from hrl_edu.nets import Critic, SquashedGaussianActor, bounded_q_offset, check_bounds
from hrl_edu.sac import SAC, DiscreteSAC, DiscreteSACConfig, SACConfig

OBS, GOAL, ACT = 4, 2, 3
LOW, HIGH = np.array([-1.0, 0.0, -5.0], np.float32), np.array([1.0, 2.0, 5.0], np.float32)
SMALL = (32, 32)


def make_batch(n=64, obs_dim=OBS, goal_dim=GOAL, low=LOW, high=HIGH, seed=0):
    rng = np.random.default_rng(seed)
    obs = rng.normal(size=(n, obs_dim)).astype(np.float32)
    return {
        "obs": obs,
        "goal": rng.normal(size=(n, goal_dim)).astype(np.float32),
        "action": rng.uniform(low, high, size=(n, len(low))).astype(np.float32),
        "reward": -(obs[:, 0] > 0).astype(np.float32),  # sparse, and a learnable function of s
        "next_obs": rng.normal(size=(n, obs_dim)).astype(np.float32),
        "terminated": rng.integers(0, 2, n).astype(np.float32),
    }


def make_ddpg(seed=0, **kw):
    return DDPG(OBS, GOAL, LOW, HIGH, DDPGConfig(hidden=SMALL, **kw), seed=seed)


def make_sac(seed=0, **kw):
    return SAC(OBS, GOAL, LOW, HIGH, SACConfig(hidden=SMALL, **kw), seed=seed)


LEARNERS = {"ddpg": make_ddpg, "sac": make_sac}


# ----------------------------------------------------------------------------- nets


@pytest.mark.parametrize("H", [1.0, 10.0, 27.0])
def test_bounded_critic_stays_in_range_and_starts_at_q_init(H):
    torch.manual_seed(0)
    critic = Critic(OBS, GOAL, ACT, SMALL, q_bound=H, q_init=-0.067)
    assert -H * (1 / (1 + math.exp(-bounded_q_offset(H, -0.067)))) == pytest.approx(-0.067, abs=1e-12)
    with torch.no_grad():
        q0 = critic(torch.randn(256, OBS), torch.randn(256, ACT), torch.randn(256, GOAL))
        assert q0.shape == (256,)
        assert torch.allclose(q0, torch.full_like(q0, -0.067), atol=0.01)  # last layer starts ~0
        for scale in (1e2, 1e4, 1e6):
            q = critic(
                scale * torch.randn(256, OBS), scale * torch.randn(256, ACT), scale * torch.randn(256, GOAL)
            )
            assert torch.all(q >= -H) and torch.all(q <= 0)
        for w in critic.parameters():  # even with weights blown up, the sigmoid keeps Q in range
            w.mul_(1e3)
        q = critic(1e3 * torch.randn(256, OBS), torch.randn(256, ACT), torch.randn(256, GOAL))
        assert torch.all(q >= -H) and torch.all(q <= 0) and q.min() < -0.9 * H


def test_bounded_q_offset_rejects_q_init_outside_range():
    for H, q_init in [(10.0, 0.0), (10.0, -10.0), (10.0, 0.5), (0.0, -0.067)]:
        with pytest.raises(ValueError):
            bounded_q_offset(H, q_init)


def test_squashed_gaussian_log_prob_matches_torch_distributions():
    actor = SquashedGaussianActor(OBS, 0, -np.ones(2), np.ones(2), SMALL)
    g = torch.Generator().manual_seed(0)
    obs, goal = torch.randn(100, OBS), torch.zeros(100, 0)
    a, log_prob = actor(obs, goal, generator=g)
    mean, log_std = actor.net(obs).chunk(2, -1)
    dist = torch.distributions.TransformedDistribution(
        torch.distributions.Independent(torch.distributions.Normal(mean, log_std.exp()), 1),
        torch.distributions.TanhTransform(),
    )
    a = a.clamp(-1 + 1e-6, 1 - 1e-6)  # TanhTransform inverts with atanh
    assert torch.allclose(log_prob, dist.log_prob(a), atol=1e-3)
    greedy, _ = actor(obs, goal, deterministic=True)
    assert torch.allclose(greedy, torch.tanh(mean))
    assert torch.equal(actor(obs, goal, deterministic=True, with_log_prob=False)[0], greedy)


@pytest.mark.parametrize(
    "low, high",
    [([0.0], [0.0]), ([1.0, 0.0], [0.0, 1.0]), ([0.0], [np.inf]), ([0.0, 0.0], [1.0]), ([[0.0]], [[1.0]])],
)
def test_bad_action_bounds_raise(low, high):
    with pytest.raises(ValueError, match="action"):
        check_bounds(low, high)
    with pytest.raises(ValueError):
        DDPG(OBS, GOAL, low, high)
    with pytest.raises(ValueError):
        SAC(OBS, GOAL, low, high)


# ----------------------------------------------------------------------------- td_target


def test_td_target_by_hand():
    r = np.array([-1.0, 0.0, -1.0, -1.0])
    term = np.array([0.0, 1.0, 0.0, 1.0])
    q_next = np.array([-2.0, -5.0, -30.0, -30.0])
    expected = np.array([-1 + 0.5 * -2, 0.0, -1 + 0.5 * -30, -1.0])  # terminated: no bootstrap
    np.testing.assert_allclose(td_target(r, term, q_next, 0.5), expected)
    np.testing.assert_allclose(td_target(r, term, q_next, 0.5, clip=(-10.0, 0.0)), [-2.0, 0.0, -10.0, -1.0])
    as_torch = td_target(*(torch.tensor(x) for x in (r, term, q_next)), 0.5, clip=(-10.0, 0.0))
    np.testing.assert_allclose(as_torch.numpy(), [-2.0, 0.0, -10.0, -1.0])
    per_sample = td_target(r, term, q_next, np.array([0.5, 0.5, 0.1, 0.5]))
    np.testing.assert_allclose(per_sample, [-2.0, 0.0, -4.0, -1.0])


# ----------------------------------------------------------------------------- learning signals


@pytest.mark.parametrize("name", ["ddpg", "sac"])
def test_critic_updates_lower_td_error_on_a_fixed_batch(name):
    # SAC with a small fixed alpha: the entropy bonus would otherwise move the target around.
    learner = make_ddpg(gamma=0.5) if name == "ddpg" else make_sac(gamma=0.5, autotune=False, alpha_init=0.01)
    batch = make_batch(128)
    losses = [learner.update(batch)["critic_loss"] for _ in range(60)]
    assert np.mean(losses[-5:]) < 0.6 * np.mean(losses[:5]), losses


def test_ddpg_without_target_networks_bootstraps_from_online_nets_and_learns():
    learner = make_ddpg(use_target_networks=False, q_bound=5.0, clip_target=True)
    assert learner.actor_target is learner.actor and learner.critic_target is learner.critic
    batch = make_batch(128)
    losses = [learner.update(batch)["critic_loss"] for _ in range(60)]
    assert np.mean(losses[-5:]) < 0.8 * np.mean(losses[:5]), losses
    # y = clip(r + gamma (1 - d) Q(s', pi(s')), -5, 0) from the online nets, written out here (no target copy)
    b = {k: torch.as_tensor(v) for k, v in batch.items()}
    with torch.no_grad():
        q_next = learner.critic(b["next_obs"], learner.actor(b["next_obs"], b["goal"]), b["goal"])
        y = (b["reward"] + 0.98 * (1 - b["terminated"]) * q_next).clamp(-5.0, 0.0)
        want = ((learner.critic(b["obs"], b["action"], b["goal"]) - y) ** 2).mean().item()
    assert learner.update(batch)["critic_loss"] == pytest.approx(want, rel=1e-5)


def test_ddpg_actor_step_does_not_touch_the_critic():
    learner = make_ddpg(critic_lr=0.0)
    before = [p.clone() for p in learner.critic.parameters()]
    actor_before = [p.clone() for p in learner.actor.parameters()]
    learner.update(make_batch())
    assert all(torch.equal(a, b) for a, b in zip(before, learner.critic.parameters(), strict=True))
    assert not all(torch.equal(a, b) for a, b in zip(actor_before, learner.actor.parameters(), strict=True))
    assert all(p.requires_grad for p in learner.critic.parameters())  # unfrozen again


@pytest.mark.parametrize("target, direction", [(-50.0, -1), (50.0, +1)])
def test_sac_alpha_moves_toward_its_entropy_target(target, direction):
    learner = make_sac(target_entropy=target)
    infos = [learner.update(make_batch()) for _ in range(20)]
    entropy = infos[-1]["entropy"]
    assert (entropy > target) == (direction < 0)
    assert np.sign(learner.alpha - 1.0) == direction


def test_sac_fixed_alpha_without_autotune():
    learner = make_sac(autotune=False, alpha_init=0.2)
    for _ in range(5):
        info = learner.update(make_batch())
    assert info["alpha"] == pytest.approx(0.2) and learner.alpha == pytest.approx(0.2)


def test_discrete_sac_alpha_falls_above_target_and_rises_below():
    learner = DiscreteSAC(OBS, 3, DiscreteSACConfig(hidden=SMALL))
    batch = discrete_batch(3)
    for _ in range(20):
        learner.update(batch)
    assert learner.alpha < 1.0  # a near-uniform policy has entropy log 3 > 0.6 log 3
    learner.target_entropy = 2 * math.log(3)  # unreachable: above the maximum entropy
    alpha = learner.alpha
    for _ in range(20):
        learner.update(batch)
    assert learner.alpha > alpha


# ----------------------------------------------------------------------------- acting


@settings(max_examples=25, deadline=None)
@given(
    low=st.lists(st.floats(-100, 100, width=32), min_size=1, max_size=4),
    width=st.floats(0.01, 100),
    obs_scale=st.floats(0, 1e4),
    explore=st.booleans(),
    name=st.sampled_from(["ddpg", "sac"]),
)
def test_actions_always_within_bounds(low, width, obs_scale, explore, name):
    low = np.array(low, np.float32)
    high = (low + np.float32(width)).astype(np.float32)
    if name == "ddpg":
        learner = DDPG(OBS, GOAL, low, high, DDPGConfig(hidden=(8,), random_action_prob=0.5), seed=1)
    else:
        learner = SAC(OBS, GOAL, low, high, SACConfig(hidden=(8,)), seed=1)
    obs = obs_scale * np.random.default_rng(0).normal(size=(16, OBS))
    goal = np.ones((16, GOAL))
    for a in (learner.act(obs, goal, explore=explore), learner.act(obs[0], goal[0], explore=explore)[None]):
        assert a.dtype == np.float32 and a.shape[-1] == low.size
        assert np.all(a >= low) and np.all(a <= high)


@pytest.mark.parametrize("name", ["ddpg", "sac"])
def test_greedy_actions_are_deterministic_and_batch_consistent(name):
    learner, twin = LEARNERS[name](seed=3), LEARNERS[name](seed=3)
    obs, goal = make_batch(8)["obs"], make_batch(8)["goal"]
    greedy = learner.act(obs, goal, explore=False)
    assert greedy.shape == (8, ACT)
    np.testing.assert_array_equal(greedy, learner.act(obs, goal, explore=False))
    np.testing.assert_array_equal(greedy, twin.act(obs, goal, explore=False))  # same seed, same nets
    np.testing.assert_allclose(
        np.stack([learner.act(o, g, explore=False) for o, g in zip(obs, goal, strict=True)]),
        greedy,
        atol=1e-6,
    )
    assert learner.act(obs[0], goal[0], explore=False).shape == (ACT,)
    assert not np.array_equal(learner.act(obs, goal, explore=True), greedy)


def test_different_seeds_give_different_networks():
    obs, goal = make_batch(8)["obs"], make_batch(8)["goal"]
    learners = [make_ddpg(seed=0), make_ddpg(seed=1)]
    for a in learners:  # the small final init keeps greedy actions near the middle: train a little
        for _ in range(3):
            a.update(make_batch())
    assert not np.allclose(*(a.act(obs, goal, explore=False) for a in learners))


def test_sac_final_init_scales_only_the_last_layers():
    small, default = make_sac(), make_sac(final_init=None)
    for name in ("actor", "q1", "q2"):
        a, b = getattr(small, name).net, getattr(default, name).net
        assert torch.equal(a[0].weight, b[0].weight)  # the hidden layers are drawn first, unchanged
        assert a[-1].weight.abs().max() <= 3e-3 < b[-1].weight.abs().max() <= 1 / math.sqrt(SMALL[-1])
    assert make_sac(final_init=0.1).q1.net[-1].weight.abs().max() > 3e-3
    with pytest.raises(ValueError, match="final_init"):
        SACConfig(final_init=0.0)


def test_building_a_learner_leaves_the_global_torch_rng_alone():
    torch.manual_seed(123)
    expected = torch.rand(3)
    torch.manual_seed(123)
    make_ddpg(seed=7)
    make_sac(seed=7)
    DiscreteSAC(OBS, 2, DiscreteSACConfig(hidden=SMALL), seed=7)
    assert torch.equal(torch.rand(3), expected)


def test_goal_dim_zero_and_torch_batches_work():
    learner = DDPG(OBS, 0, LOW, HIGH, DDPGConfig(hidden=SMALL))
    assert learner.act(np.zeros(OBS), None, explore=False).shape == (ACT,)
    batch = {k: torch.as_tensor(v) for k, v in make_batch(goal_dim=0).items() if k != "goal"}
    info = learner.update(batch)
    assert set(info) >= {"critic_loss", "actor_loss", "q_mean"}
    assert all(math.isfinite(v) for v in info.values())


# ----------------------------------------------------------------------------- save / load


def round_trip(state):
    buffer = io.BytesIO()
    torch.save(state, buffer)
    buffer.seek(0)
    return torch.load(buffer)  # weights_only=True by default: the state holds plain data only


@pytest.mark.parametrize("name", ["ddpg", "sac"])
def test_save_load_resumes_identically(name):
    learner = LEARNERS[name](seed=0)
    for i in range(3):
        learner.update(make_batch(seed=i))
    learner.act(np.zeros(OBS), np.zeros(GOAL), explore=True)  # advance the exploration stream
    state = round_trip(learner.state_dict())
    resumed = LEARNERS[name](seed=99)
    resumed.load_state_dict(state)
    obs, goal = make_batch(16)["obs"], make_batch(16)["goal"]
    for explore in (False, True, True):
        np.testing.assert_array_equal(
            learner.act(obs, goal, explore=explore), resumed.act(obs, goal, explore=explore)
        )
    assert learner.update(make_batch(seed=5)) == resumed.update(make_batch(seed=5))
    np.testing.assert_array_equal(learner.act(obs, goal, explore=True), resumed.act(obs, goal, explore=True))


def test_state_dict_is_a_snapshot():
    learner = make_ddpg()
    state = learner.state_dict()
    before = state["actor"]["net.0.weight"].clone()
    learner.update(make_batch())
    assert torch.equal(state["actor"]["net.0.weight"], before)


def test_discrete_sac_save_load_resumes_identically():
    learner = DiscreteSAC(OBS, 3, DiscreteSACConfig(hidden=SMALL), seed=0)
    learner.update(discrete_batch(3))
    resumed = DiscreteSAC(OBS, 3, DiscreteSACConfig(hidden=SMALL), seed=5)
    resumed.load_state_dict(round_trip(learner.state_dict()))
    obs = make_batch(32)["obs"]
    for explore in (False, True):
        np.testing.assert_array_equal(learner.act(obs, explore=explore), resumed.act(obs, explore=explore))
    assert learner.update(discrete_batch(3, seed=1)) == resumed.update(discrete_batch(3, seed=1))


# ----------------------------------------------------------------------------- discrete SAC


def discrete_batch(n_actions, n=64, seed=0, rewarded=None, discount=None, terminated=1.0):
    """Random obs and rewards; or, with ``rewarded=k``, a bandit: one fixed obs, reward 1 for arm k."""
    rng = np.random.default_rng(seed)
    action = rng.integers(0, n_actions, n)
    if rewarded is None:
        obs, reward = make_batch(n, seed=seed)["obs"], rng.normal(size=n).astype(np.float32)
    else:
        obs, reward = np.zeros((n, OBS), np.float32), (action == rewarded).astype(np.float32)
    batch = {
        "obs": obs,
        "action": action.astype(np.float32),
        "reward": reward,
        "next_obs": obs,
        "terminated": np.full(n, terminated, np.float32),
    }
    if discount is not None:
        batch["discount"] = np.full(n, discount, np.float32)
    return batch


@pytest.mark.parametrize("good_arm", [0, 1])
def test_discrete_sac_learns_a_two_armed_bandit(good_arm):
    learner = DiscreteSAC(OBS, 2, DiscreteSACConfig(hidden=SMALL), seed=0)
    batch = discrete_batch(2, rewarded=good_arm)
    for _ in range(100):
        info = learner.update(batch)
    assert learner.act(np.zeros(OBS), explore=False) == good_arm
    assert isinstance(learner.act(np.zeros(OBS), explore=True), int)
    samples = learner.act(np.zeros((200, OBS)), explore=True)
    assert samples.shape == (200,) and 0.6 < np.mean(samples == good_arm) < 1.0  # committed, still exploring
    assert info["entropy"] < math.log(2)


def test_discrete_sac_respects_the_discount_key():
    cfg = DiscreteSACConfig(hidden=SMALL, gamma=0.9)
    # discount == gamma everywhere is the same as leaving the key out
    a, b = DiscreteSAC(OBS, 2, cfg, seed=0), DiscreteSAC(OBS, 2, cfg, seed=0)
    for _ in range(3):
        without_key, with_key = (
            discrete_batch(2, terminated=0.0),
            discrete_batch(2, terminated=0.0, discount=0.9),
        )
        assert a.update(without_key) == b.update(with_key)
    # a self-loop with reward 1 and no termination: Q -> r with discount 0, Q grows beyond r with gamma
    q = {}
    for discount in (0.0, None):
        fast = DiscreteSACConfig(hidden=SMALL, gamma=0.9, tau=0.5, autotune=False, alpha_init=1e-3)
        learner = DiscreteSAC(OBS, 2, fast)
        batch = discrete_batch(2, rewarded=None, discount=discount, terminated=0.0)
        batch["reward"] = np.ones_like(batch["reward"])
        for _ in range(100):
            q[discount] = learner.update(batch)["q_mean"]
    assert q[0.0] == pytest.approx(1.0, abs=0.05)
    assert q[None] > 1.5


# ----------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("name", ["ddpg", "sac"])
def test_wrong_shapes_raise_naming_the_expected_shapes(name):
    learner = LEARNERS[name]()
    with pytest.raises(ValueError, match=r"obs must have shape \(4,\) or \(B, 4\); got \(5,\)"):
        learner.act(np.zeros(OBS + 1), np.zeros(GOAL), explore=False)
    with pytest.raises(ValueError, match=r"goal must have shape \(2,\)"):
        learner.act(np.zeros(OBS), np.zeros(GOAL + 1), explore=False)
    with pytest.raises(ValueError, match=r"goal must have shape \(3, 2\)"):
        learner.act(np.zeros((3, OBS)), np.zeros((2, GOAL)), explore=False)
    with pytest.raises(ValueError, match="goal"):
        learner.act(np.zeros(OBS), None, explore=False)
    bad = make_batch()
    bad["reward"] = bad["reward"][:, None]  # (B, 1) would broadcast against (B,) into (B, B)
    with pytest.raises(ValueError, match=r"batch\['reward'\] must have shape \(64,\)"):
        learner.update(bad)
    bad = make_batch()
    bad["action"] = bad["action"][:, :2]
    with pytest.raises(ValueError, match=r"batch\['action'\] must have shape \(64, 3\)"):
        learner.update(bad)
    bad = make_batch()
    del bad["terminated"]
    with pytest.raises(ValueError, match="terminated"):
        learner.update(bad)


def test_discrete_sac_bad_input_raises():
    with pytest.raises(ValueError, match="n_actions"):
        DiscreteSAC(OBS, 1)
    learner = DiscreteSAC(OBS, 2, DiscreteSACConfig(hidden=SMALL))
    with pytest.raises(ValueError, match=r"obs must have shape \(4,\)"):
        learner.act(np.zeros(3), explore=False)
    bad = discrete_batch(2)
    bad["action"][0] = 2
    with pytest.raises(ValueError, match=r"\[0, 2\)"):
        learner.update(bad)
    bad = discrete_batch(2, discount=0.5)
    bad["discount"] = bad["discount"][:3]
    with pytest.raises(ValueError, match="discount"):
        learner.update(bad)


def test_inconsistent_configs_raise():
    with pytest.raises(ValueError, match="q_bound"):
        DDPGConfig(clip_target=True)
    with pytest.raises(ValueError, match="q_bound"):
        SACConfig(clip_target=True)
    with pytest.raises(ValueError, match="gamma"):
        DDPGConfig(gamma=1.5)
    with pytest.raises(ValueError, match="tau"):
        SACConfig(tau=0.0)
    with pytest.raises(ValueError, match="q_init"):
        DDPG(OBS, GOAL, LOW, HIGH, DDPGConfig(q_bound=1.0, q_init=-2.0))
