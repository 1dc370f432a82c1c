"""hrl_edu.ddpg on tiny hand-made inputs: the greedy action and the exploration noise written out from the actor's
layers and the learner's own generator, which path acting takes, and the checkpoint's contents.

Each test pins one behaviour that tests/test_learners.py, tests/test_maths_direct.py and tests/test_fast_update.py
leave open (mutation testing found them: see data/benchmarks/mutation.md). Expected values are computed here from
the layers' weights, never through the library's other path.
"""

import copy
import dataclasses

import numpy as np
import pytest
import torch
from messages import full
from tiny_learner import GOAL, HALF, HIGH, LOW, MID, OBS
from tiny_learner import inputs as _inputs
from torch import nn

from hrl_edu.ddpg import DDPG, DDPGConfig


def _greedy_by_hand(lrn, obs, goal):
    """tanh(W_k relu(... relu(W_1 [s, g] + b_1) ...) + b_k) * half_range + mid, in float64 from the weights."""
    x = np.concatenate([obs, goal], axis=-1).astype(np.float64)
    layers = [m for m in lrn.actor.net if isinstance(m, nn.Linear)]
    for i, layer in enumerate(layers):
        x = x @ layer.weight.detach().double().numpy().T + layer.bias.detach().double().numpy()
        if i < len(layers) - 1:
            x = np.maximum(x, 0.0)
    return np.tanh(x) * HALF + MID


def _learner(**kw):
    return DDPG(OBS, GOAL, LOW, HIGH, DDPGConfig(hidden=(8, 8), **kw), seed=1)


@pytest.mark.parametrize("fast_act", [True, False])
def test_greedy_action_is_the_scaled_tanh_of_the_actor_mlp(fast_act):
    lrn = _learner(fast_act=fast_act)
    with torch.no_grad():  # a last layer far from its small init, so the actions spread over the box
        lrn.actor.net[-1].weight.normal_(0.0, 1.0, generator=torch.Generator().manual_seed(0))
    obs, goal = _inputs()
    a = lrn.act(obs, goal, explore=False)
    assert a.dtype == np.float32 and a.shape == (5, 2)
    np.testing.assert_allclose(a, _greedy_by_hand(lrn, obs, goal), rtol=1e-5, atol=1e-6)
    assert np.ptp(a, axis=0).min() > 0.1  # not all at the middle of the box
    one = lrn.act(obs[2], goal[2], explore=False)
    assert one.shape == (2,)
    np.testing.assert_allclose(one, a[2], rtol=1e-6)


def _count_actor_calls(lrn):
    calls = []
    lrn.actor.register_forward_hook(lambda module, args, out: calls.append(1))
    return calls


def test_fast_act_on_cpu_bypasses_the_actor_module_and_fast_act_off_calls_it():
    obs, goal = _inputs()
    fast = _learner(fast_act=True)
    calls = _count_actor_calls(fast)
    fast.act(obs, goal, explore=False)
    assert calls == []  # FastDDPG.greedy: the cached layers, no module call
    readable = _learner(fast_act=False)
    calls = _count_actor_calls(readable)
    readable.act(obs, goal, explore=False)
    assert calls == [1]


def test_without_fast_act_an_actor_net_of_another_shape_is_run_as_it_is():
    lrn = _learner(fast_act=False)
    torch.manual_seed(0)
    lrn.actor.net = nn.Sequential(nn.Linear(OBS + GOAL, 4), nn.Tanh(), nn.Linear(4, 2))  # not a Linear/ReLU mlp
    obs, goal = _inputs()
    x = np.concatenate([obs, goal], axis=-1).astype(np.float64)
    w1, b1, w2, b2 = (p.detach().double().numpy() for p in lrn.actor.net.parameters())
    want = np.tanh(np.tanh(x @ w1.T + b1) @ w2.T + b2) * HALF + MID
    np.testing.assert_allclose(lrn.act(obs, goal, explore=False), want, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("fast_act", [True, False])
def test_exploration_adds_gaussian_noise_of_noise_std_times_half_range(fast_act):
    lrn = _learner(fast_act=fast_act, noise_std=0.1, random_action_prob=0.0)
    obs, goal = _inputs(n=6)
    greedy = _greedy_by_hand(lrn, obs, goal)
    rng = copy.deepcopy(lrn.rng)  # the learner's stream: normal noise, then the uniform actions, then the coin
    z = rng.normal(size=(6, 2))
    want = np.clip(greedy + z * 0.1 * HALF, LOW, HIGH)  # noise 0.1 and 0.2 wide in the two dimensions
    a = lrn.act(obs, goal, explore=True)
    assert a.dtype == np.float32
    np.testing.assert_allclose(a, want, rtol=1e-5, atol=1e-6)


def test_random_actions_are_uniform_in_the_box_drawn_after_the_noise():
    lrn = _learner(random_action_prob=1.0)
    obs, goal = _inputs(n=6)
    rng = copy.deepcopy(lrn.rng)
    rng.normal(size=(6, 2))
    want = rng.uniform(LOW, HIGH, size=(6, 2))
    a = lrn.act(obs, goal, explore=True)
    np.testing.assert_allclose(a, want.astype(np.float32), rtol=1e-6)
    assert len(np.unique(a[:, 0])) == 6


def test_state_dict_holds_the_config_as_a_dict():
    cfg = DDPGConfig(hidden=(8,), noise_std=0.3, q_bound=5.0)
    lrn = DDPG(OBS, GOAL, LOW, HIGH, cfg, seed=0)
    assert lrn.state_dict()["config"] == dataclasses.asdict(cfg)


def test_default_seed_is_zero():
    a, b = DDPG(OBS, GOAL, LOW, HIGH, DDPGConfig(hidden=(8,))), DDPG(OBS, GOAL, LOW, HIGH, DDPGConfig(hidden=(8,)), seed=0)
    for p, q in zip(a.actor.parameters(), b.actor.parameters(), strict=True):
        assert torch.equal(p, q)
    assert a.rng.random() == b.rng.random()


def test_config_accepts_the_closed_ends_of_its_ranges():
    for kw in ({"gamma": 0.0}, {"gamma": 1.0}, {"tau": 1.0}, {"random_action_prob": 0.0},
               {"random_action_prob": 1.0}, {"norm_clip": 0.5}, {"action_l2": 0.0, "q_slack": 0.0}):
        cfg = DDPGConfig(**kw)
        assert all(getattr(cfg, k) == v for k, v in kw.items())


@pytest.mark.parametrize("kw, message", [
    ({"tau": 0.0}, "tau must be in (0, 1]; got 0.0"),
    ({"tau": 1.5}, "tau must be in (0, 1]; got 1.5"),
    ({"random_action_prob": 1.5}, "random_action_prob must be in [0, 1]; got 1.5"),
    ({"clip_target": True}, "clip_target=True needs q_bound (the target is clipped to [-q_bound, 0])"),
    ({"action_penalty": "u"}, "action_penalty must be one of ['action', 'preactivation']; got 'u'"),
    ({"action_l2": -1.0}, "action_l2 must be a finite number >= 0; got -1.0"),
    ({"action_l2": float("inf")}, "action_l2 must be a finite number >= 0; got inf"),
    ({"q_slack": float("inf")}, "q_slack must be a finite number >= 0; got inf"),
    ({"norm_clip": float("inf")}, "norm_clip must be a finite number > 0; got inf"),
    ({"norm_clip": 0.0}, "norm_clip must be a finite number > 0; got 0.0"),
])
def test_config_refuses_values_outside_its_ranges_with_its_messages(kw, message):
    with pytest.raises(ValueError, match=full(message)):
        DDPGConfig(**kw)


def test_without_a_config_the_learner_takes_the_default_config():
    lrn = DDPG(OBS, GOAL, LOW, HIGH)
    assert lrn.config == DDPGConfig()
    assert [m.out_features for m in lrn.actor.net if isinstance(m, nn.Linear)] == [64, 64, 64, 2]


def test_target_networks_are_copies_that_take_no_gradient():
    lrn = _learner()
    for target, online in ((lrn.actor_target, lrn.actor), (lrn.critic_target, lrn.critic)):
        assert target is not online
        for t, p in zip(target.parameters(), online.parameters(), strict=True):
            assert torch.equal(t, p) and not t.requires_grad and p.requires_grad


def test_normalise_inputs_gives_actor_and_critic_one_normaliser_with_the_configured_clip():
    lrn = _learner(normalise_inputs=True, norm_clip=0.5, fast_act=False)
    assert lrn.norm is not None and lrn.norm.clip == 0.5
    assert lrn.actor.norm is lrn.norm and lrn.critic.norm is lrn.norm
    with torch.no_grad():  # statistics by hand: mean 1 and scale 1/2 for every input
        lrn.norm.obs_shift.fill_(1.0), lrn.norm.goal_shift.fill_(1.0)
        lrn.norm.obs_scale.fill_(0.5), lrn.norm.goal_scale.fill_(0.5)
        lrn.actor.net[-1].weight.normal_(0.0, 1.0, generator=torch.Generator().manual_seed(0))
    obs, goal = _inputs()
    want = _greedy_by_hand(lrn, np.clip((obs - 1.0) * 0.5, -0.5, 0.5), np.clip((goal - 1.0) * 0.5, -0.5, 0.5))
    np.testing.assert_allclose(lrn.act(obs, goal, explore=False), want, rtol=1e-5, atol=1e-6)
