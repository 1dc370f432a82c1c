"""hrl_edu.sac on tiny hand-made inputs: the actions written out from the actor's layers and the learner's own
generator, discrete SAC's losses in closed form, the configs' ranges and messages, and how the learners are built.

Each test pins one behaviour that tests/test_learners.py, tests/test_maths_direct.py and tests/test_fast_update.py
leave open (mutation testing found them: see data/benchmarks/mutation.md). Expected values are computed here from
the layers' weights, never through the library's other path.
"""

import copy
import dataclasses
import math

import numpy as np
import pytest
import torch
from messages import full
from tiny_learner import GOAL, HALF, HIGH, LOW, MID, OBS
from tiny_learner import inputs as _inputs
from torch import nn

from hrl_edu.sac import SAC, DiscreteSAC, DiscreteSACConfig, SACConfig


def _mlp_by_hand(seq, x):
    """The Linear/ReLU stack of an ``mlp`` in float64 from its weights."""
    layers = [m for m in seq if isinstance(m, nn.Linear)]
    x = np.asarray(x, np.float64)
    for i, layer in enumerate(layers):
        x = x @ layer.weight.detach().double().numpy().T + layer.bias.detach().double().numpy()
        if i < len(layers) - 1:
            x = np.maximum(x, 0.0)
    return x


def _sac(**kw):
    lrn = SAC(OBS, GOAL, LOW, HIGH, SACConfig(hidden=(8, 8), **kw), seed=1)
    with torch.no_grad():  # a last layer far from its small init, so means and stds spread
        lrn.actor.net[-1].weight.normal_(0.0, 1.0, generator=torch.Generator().manual_seed(0))
    return lrn


# ------------------------------------------------------------------------------------ continuous SAC: acting
def test_greedy_action_is_the_scaled_tanh_of_the_mean():
    lrn = _sac()
    obs, goal = _inputs()
    mean = _mlp_by_hand(lrn.actor.net, np.concatenate([obs, goal], -1))[:, :2]
    a = lrn.act(obs, goal, explore=False)
    np.testing.assert_allclose(a, np.tanh(mean) * HALF + MID, rtol=1e-5, atol=1e-6)
    assert np.ptp(a, axis=0).min() > 0.1
    np.testing.assert_allclose(lrn.act(obs[1], goal[1], explore=False), a[1], rtol=1e-6)


def test_exploring_action_is_tanh_of_mean_plus_std_times_the_generators_normal_draw():
    lrn = _sac(log_std_min=-1.0, log_std_max=0.5)
    obs, goal = _inputs(n=6)
    out = _mlp_by_hand(lrn.actor.net, np.concatenate([obs, goal], -1))
    mean, log_std = out[:, :2], np.clip(out[:, 2:], -1.0, 0.5)
    gen = torch.Generator().set_state(lrn.torch_rng.get_state())
    eps = torch.randn((6, 2), generator=gen).double().numpy()
    want = np.tanh(mean + np.exp(log_std) * eps) * HALF + MID
    np.testing.assert_allclose(lrn.act(obs, goal, explore=True), want, rtol=1e-5, atol=1e-6)


def test_without_a_config_or_seed_the_learner_takes_the_defaults_and_seed_zero():
    lrn = SAC(OBS, GOAL, LOW, HIGH)
    assert lrn.config == SACConfig() and lrn.target_entropy == -2.0 and lrn.alpha == pytest.approx(1.0)
    again = SAC(OBS, GOAL, LOW, HIGH, SACConfig(), seed=0)
    for p, q in zip(lrn.actor.parameters(), again.actor.parameters(), strict=True):
        assert torch.equal(p, q)
    obs, goal = _inputs()
    np.testing.assert_array_equal(lrn.act(obs, goal, True), again.act(obs, goal, True))


def test_target_entropy_alpha_and_the_target_critics_as_configured():
    lrn = _sac(target_entropy=-0.5, alpha_init=0.2)
    assert lrn.target_entropy == -0.5 and lrn.alpha == pytest.approx(0.2)
    for target, online in ((lrn.q1_target, lrn.q1), (lrn.q2_target, lrn.q2)):
        assert target is not online
        for t, p in zip(target.parameters(), online.parameters(), strict=True):
            assert torch.equal(t, p) and not t.requires_grad and p.requires_grad
    assert not torch.equal(lrn.q1.net[0].weight, lrn.q2.net[0].weight)  # two critics, drawn apart


def test_normalise_inputs_gives_actor_and_critics_one_normaliser_with_the_configured_clip():
    lrn = _sac(normalise_inputs=True, norm_clip=0.5)
    assert lrn.norm is not None and lrn.norm.clip == 0.5
    assert lrn.actor.norm is lrn.norm and lrn.q1.norm is lrn.norm and lrn.q2.norm is lrn.norm
    with torch.no_grad():
        lrn.norm.obs_shift.fill_(1.0), lrn.norm.goal_shift.fill_(1.0)
        lrn.norm.obs_scale.fill_(0.5), lrn.norm.goal_scale.fill_(0.5)
    obs, goal = _inputs()
    x = np.clip((np.concatenate([obs, goal], -1) - 1.0) * 0.5, -0.5, 0.5)
    want = np.tanh(_mlp_by_hand(lrn.actor.net, x)[:, :2]) * HALF + MID
    np.testing.assert_allclose(lrn.act(obs, goal, explore=False), want, rtol=1e-5, atol=1e-6)


def test_state_dict_holds_the_config_as_a_dict():
    cfg = SACConfig(hidden=(8,), alpha_init=0.3)
    assert SAC(OBS, GOAL, LOW, HIGH, cfg).state_dict()["config"] == dataclasses.asdict(cfg)
    dcfg = DiscreteSACConfig(hidden=(8,), gamma=0.5)
    assert DiscreteSAC(OBS, 3, dcfg).state_dict()["config"] == dataclasses.asdict(dcfg)


# ------------------------------------------------------------------------------------ configs
def test_configs_accept_the_closed_ends_of_their_ranges():
    for kw in ({"gamma": 0.0}, {"gamma": 1.0}, {"tau": 1.0}, {"final_init": None}, {"final_init": 1e-9}):
        cfg = SACConfig(**kw)
        assert all(getattr(cfg, k) == v for k, v in kw.items())
    for kw in ({"gamma": 0.0}, {"gamma": 1.0}, {"tau": 1.0}, {"target_entropy_scale": 0.0}):
        cfg = DiscreteSACConfig(**kw)
        assert all(getattr(cfg, k) == v for k, v in kw.items())


# the range checks both SAC configs share
SHARED_RANGES = [
    ({"gamma": -0.1}, "gamma must be in [0, 1]; got -0.1"),
    ({"gamma": 1.5}, "gamma must be in [0, 1]; got 1.5"),
    ({"tau": 0.0}, "tau must be in (0, 1]; got 0.0"),
    ({"tau": 1.5}, "tau must be in (0, 1]; got 1.5"),
    ({"alpha_init": 0.0}, "alpha_init must be > 0; got 0.0"),
]


@pytest.mark.parametrize("kw, message", SHARED_RANGES + [
    ({"clip_target": True}, "clip_target=True needs q_bound (the target is clipped to [-q_bound, 0])"),
    ({"final_init": 0.0}, "final_init must be > 0 or None (PyTorch's default init); got 0.0"),
])
def test_sac_config_refuses_values_outside_its_ranges_with_its_messages(kw, message):
    with pytest.raises(ValueError, match=full(message)):
        SACConfig(**kw)


@pytest.mark.parametrize("kw, message", SHARED_RANGES + [
    ({"target_entropy_scale": 1.0}, "target_entropy_scale must be in [0, 1); got 1.0"),
    ({"target_entropy_scale": -0.5}, "target_entropy_scale must be in [0, 1); got -0.5"),
])
def test_discrete_sac_config_refuses_values_outside_its_ranges_with_its_messages(kw, message):
    with pytest.raises(ValueError, match=full(message)):
        DiscreteSACConfig(**kw)


# ------------------------------------------------------------------------------------ discrete SAC
def _dsac(**kw):
    lrn = DiscreteSAC(OBS, 3, DiscreteSACConfig(hidden=(8,), **kw), seed=2)
    with torch.no_grad():  # logits and Q values far from their small init
        g = torch.Generator().manual_seed(1)
        for net in (lrn.policy, lrn.q1.net, lrn.q2.net, lrn.q1_target.net, lrn.q2_target.net):
            net[-1].weight.normal_(0.0, 1.0, generator=g)
    return lrn


def test_discrete_sac_defaults_target_entropy_and_n_actions_message():
    lrn = DiscreteSAC(OBS, 4)
    assert lrn.config == DiscreteSACConfig() and lrn.target_entropy == pytest.approx(0.6 * math.log(4))
    again = DiscreteSAC(OBS, 4, DiscreteSACConfig(), seed=0)
    assert torch.equal(lrn.policy[0].weight, again.policy[0].weight)
    with pytest.raises(ValueError, match=full("n_actions must be >= 2; got 1")):
        DiscreteSAC(OBS, 1)
    assert DiscreteSAC(OBS, 2, DiscreteSACConfig(hidden=(4,))).n_actions == 2


def test_discrete_sac_acts_greedily_by_argmax_and_explores_by_sampling_the_softmax():
    lrn = _dsac()
    obs = np.random.default_rng(0).normal(size=(40, OBS)).astype(np.float32)
    logits = _mlp_by_hand(lrn.policy, obs)
    greedy = lrn.act(obs, explore=False)
    np.testing.assert_array_equal(greedy, logits.argmax(-1))
    assert len(set(greedy.tolist())) > 1
    assert lrn.act(obs[3], explore=False) == int(logits[3].argmax())
    gen = torch.Generator().set_state(lrn.torch_rng.get_state())
    probs = torch.as_tensor(logits).float().softmax(-1)
    want = torch.multinomial(probs, 1, generator=gen).squeeze(-1).numpy()
    np.testing.assert_array_equal(lrn.act(obs, explore=True), want)


def test_discrete_sac_refuses_actions_outside_its_range_naming_them():
    lrn = _dsac()
    b = {"obs": np.zeros((2, OBS), np.float32), "action": np.array([0.0, 3.0], np.float32),
         "reward": np.zeros(2, np.float32), "next_obs": np.zeros((2, OBS), np.float32),
         "terminated": np.zeros(2, np.float32)}
    with pytest.raises(ValueError, match=full("batch['action'] must hold ints in [0, 3); got 0..3")):
        lrn.update(b)
    b["action"] = np.array([-1.0, 2.0], np.float32)
    with pytest.raises(ValueError, match=full("batch['action'] must hold ints in [0, 3); got -1..2")):
        lrn.update(b)


@pytest.mark.parametrize("with_discount", [False, True])
@pytest.mark.parametrize("fast", [True, False])
def test_discrete_sac_losses_against_closed_forms(fast, with_discount):
    lrn = _dsac(gamma=0.9, alpha_init=0.5, fast_update=fast, lr=1e-3)
    ref = copy.deepcopy(lrn)
    rng = np.random.default_rng(3)
    n = 8
    b = {"obs": rng.normal(size=(n, OBS)), "action": rng.integers(0, 3, n).astype(float),
         "reward": rng.normal(size=n), "next_obs": rng.normal(size=(n, OBS)),
         "terminated": np.array([0, 1] * (n // 2), float)}
    if with_discount:
        b["discount"] = rng.uniform(0.1, 0.9, n)
    b = {k: v.astype(np.float32) for k, v in b.items()}
    out = lrn.update(b)

    def log_softmax(x):
        x = x - x.max(-1, keepdims=True)
        return x - np.log(np.exp(x).sum(-1, keepdims=True))

    alpha, d = 0.5, b.get("discount", 0.9)
    # y = r + discount (1 - done) sum_a pi(a|s') (min_j Q_targ_j(s', a) - alpha log pi(a|s'))
    lp2 = log_softmax(_mlp_by_hand(ref.policy, b["next_obs"]))
    qn = np.minimum(_mlp_by_hand(ref.q1_target.net, b["next_obs"]), _mlp_by_hand(ref.q2_target.net, b["next_obs"]))
    y = b["reward"] + d * (1 - b["terminated"]) * (np.exp(lp2) * (qn - alpha * lp2)).sum(-1)
    a = b["action"].astype(int)
    q1, q2 = (_mlp_by_hand(q.net, b["obs"])[np.arange(n), a] for q in (ref.q1, ref.q2))
    assert out["critic_loss"] == pytest.approx(((q1 - y) ** 2).mean() + ((q2 - y) ** 2).mean(), rel=1e-5)
    assert out["q_mean"] == pytest.approx(q1.mean(), rel=1e-5, abs=1e-6)
    # policy: mean_B sum_a pi (alpha log pi - min_j Q_j), the critics after their step; H = -sum_a pi log pi
    lp = log_softmax(_mlp_by_hand(ref.policy, b["obs"]))
    qpi = np.minimum(_mlp_by_hand(lrn.q1.net, b["obs"]), _mlp_by_hand(lrn.q2.net, b["obs"]))
    assert out["actor_loss"] == pytest.approx((np.exp(lp) * (alpha * lp - qpi)).sum(-1).mean(), rel=1e-4)
    entropy = -(np.exp(lp) * lp).sum(-1)
    assert out["entropy"] == pytest.approx(entropy.mean(), rel=1e-5)
    target = 0.6 * math.log(3)
    assert out["alpha_loss"] == pytest.approx(math.log(0.5) * (entropy - target).mean(), rel=1e-4)
    assert out["alpha"] == pytest.approx(0.5)
    # Adam's first step moves log alpha by lr against the sign of its gradient mean(H - target)
    want = math.log(0.5) - 1e-3 * math.copysign(1.0, (entropy - target).mean())
    assert lrn.log_alpha.item() == pytest.approx(want, rel=1e-5)
    # the target critics moved by tau = 0.005 towards the online critics after their step
    for t_new, t_old, p in zip(lrn.critics_target.parameters(), ref.critics_target.parameters(),
                               lrn.critics.parameters(), strict=True):
        torch.testing.assert_close(t_new, 0.995 * t_old + 0.005 * p, rtol=1e-5, atol=1e-7)


# ------------------------------------------------------------------------------------ edges of acting, snapshots
def test_a_saturated_action_is_clipped_onto_the_float32_box():
    # in float32, -1 * half_range + mid falls one step below low in the first dimension, and
    # 1 * half_range + mid one step above high in the second: act's clip puts them back on the bounds
    low, high = np.array([6.2654047, -9.208142], np.float32), np.array([15.393833, -3.9175353], np.float32)
    mid, half = torch.as_tensor((high + low) / 2), torch.as_tensor((high - low) / 2)
    assert (torch.tensor([-1.0, 1.0]) * half + mid).numpy().tolist() != [low[0], high[1]]
    lrn = SAC(OBS, GOAL, low, high, SACConfig(hidden=(8,)), seed=0)
    with torch.no_grad():  # means -100 and +100: tanh is exactly -1 and +1 in float32, whatever the noise
        lrn.actor.net[-1].weight.zero_()
        lrn.actor.net[-1].bias.copy_(torch.tensor([-100.0, 100.0, 0.0, 0.0]))
    obs, goal = _inputs(n=4)
    for explore in (False, True):
        a = lrn.act(obs, goal, explore=explore)
        assert a.dtype == np.float32
        np.testing.assert_array_equal(a, np.tile([low[0], high[1]], (4, 1)))


def _batch(n=8, seed=0):
    rng = np.random.default_rng(seed)
    return {"obs": rng.normal(size=(n, OBS)).astype(np.float32), "goal": rng.normal(size=(n, GOAL)).astype(np.float32),
            "action": rng.uniform(LOW, HIGH, (n, 2)).astype(np.float32), "reward": -np.ones(n, np.float32),
            "next_obs": rng.normal(size=(n, OBS)).astype(np.float32), "terminated": np.zeros(n, np.float32)}


def _flat(state):
    if isinstance(state, torch.Tensor):
        return [state.clone()]
    if isinstance(state, dict):
        return [x for v in state.values() for x in _flat(v)]
    if isinstance(state, list | tuple):
        return [x for v in state for x in _flat(v)]
    return []


def _same(a, b):
    return len(a) == len(b) and all(x.shape == y.shape and torch.equal(x, y) for x, y in zip(a, b, strict=True))


def test_state_dicts_are_snapshots_that_later_updates_leave_alone():
    sac = _sac()
    dsac = _dsac()
    b = _batch()
    db = {"obs": b["obs"], "action": np.array([0, 1, 2, 0, 1, 2, 0, 1], np.float32), "reward": b["reward"],
          "next_obs": b["next_obs"], "terminated": b["terminated"]}
    for lrn, batch in ((sac, b), (dsac, db)):
        lrn.update(batch)  # the optimisers hold state from here on
        state = lrn.state_dict()
        before = _flat(state)
        lrn.update(batch)
        assert _same(_flat(state), before)
        assert not _same(_flat(lrn.state_dict()), before)


def test_discrete_sac_builds_its_nets_with_the_configured_widths_and_frozen_target_critics():
    lrn = DiscreteSAC(OBS, 3, DiscreteSACConfig(hidden=(8, 5)), seed=0)
    for net in (lrn.policy, lrn.q1.net, lrn.q2.net, lrn.q1_target.net, lrn.q2_target.net):
        assert [m.out_features for m in net if isinstance(m, nn.Linear)] == [8, 5, 3]
    for target, online in ((lrn.q1_target, lrn.q1), (lrn.q2_target, lrn.q2)):
        assert target is not online
        for t, p in zip(target.parameters(), online.parameters(), strict=True):
            assert torch.equal(t, p) and not t.requires_grad and p.requires_grad


def test_final_init_bounds_the_last_layers_of_actor_and_both_critics():
    lrn = SAC(OBS, GOAL, LOW, HIGH, SACConfig(hidden=(16,), final_init=1e-6), seed=0)
    for net in (lrn.actor.net, lrn.q1.net, lrn.q2.net, lrn.q1_target.net, lrn.q2_target.net):
        last = net[-1]
        for p in (last.weight, last.bias):
            assert p.abs().max() <= 1e-6 and p.abs().max() > 1e-7
        assert net[0].weight.abs().max() > 0.1  # the hidden layer keeps PyTorch's init


def test_exploration_clamps_the_log_std_to_its_configured_range():
    lrn = SAC(OBS, GOAL, LOW, HIGH, SACConfig(hidden=(8,), log_std_min=-1.0, log_std_max=0.5), seed=0)
    with torch.no_grad():  # mean 0; raw log std -5 and +5, clamped to -1 and 0.5
        lrn.actor.net[-1].weight.zero_()
        lrn.actor.net[-1].bias.copy_(torch.tensor([0.0, 0.0, -5.0, 5.0]))
    obs, goal = _inputs(n=6)
    gen = torch.Generator().set_state(lrn.torch_rng.get_state())
    eps = torch.randn((6, 2), generator=gen).double().numpy()
    want = np.tanh(np.array([np.exp(-1.0), np.exp(0.5)]) * eps) * HALF + MID
    np.testing.assert_allclose(lrn.act(obs, goal, explore=True), want, rtol=1e-5, atol=1e-6)
