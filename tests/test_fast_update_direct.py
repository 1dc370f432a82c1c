"""hrl_edu.fast_update on the cases tests/test_fast_update.py leaves open (mutation testing found them: see
data/benchmarks/mutation.md): a critic with a normaliser of its own, three action dimensions, a log-std clamp that
bites at both ends, the greedy action through a normaliser, the errors naming a replaced network, and the optimisers
the fused Adam step must leave to ``Optimizer.step`` (decoupled weight decay, capturable, two parameter groups).

The fast path must give the readable update's numbers; the greedy action is written out from the layers' weights.
"""

import copy

import numpy as np
import pytest
import torch
from messages import full
from torch import nn
from torch.optim.optimizer import register_optimizer_step_post_hook

from hrl_edu import fast_update
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.nets import InputNorm
from hrl_edu.sac import SAC, DiscreteSAC, DiscreteSACConfig, SACConfig

OBS, GOAL, B = 3, 2, 16


def _batches(n, act_dim, seed=0):
    rng = np.random.default_rng(seed)
    return [{"obs": rng.normal(size=(B, OBS)).astype(np.float32) * 3, "goal": rng.normal(size=(B, GOAL)).astype(np.float32),
             "action": rng.uniform(-1, 1, size=(B, act_dim)).astype(np.float32),
             "reward": -(rng.random(B) < 0.7).astype(np.float32),
             "next_obs": rng.normal(size=(B, OBS)).astype(np.float32) * 3,
             "terminated": (rng.random(B) < 0.1).astype(np.float32)} for _ in range(n)]


def _fitted_norm(shift):
    norm = InputNorm(OBS, GOAL)
    g = torch.Generator().manual_seed(1)
    norm.update(torch.randn((20, OBS), generator=g) * 2 + shift, torch.randn((20, GOAL), generator=g) - shift)
    return norm


def _agree(make, prepare=lambda lrn: None, n=3, act_dim=2):
    """The readable and the fast learner, built alike, after the same n updates: every stat and tensor equal."""
    runs = []
    for fast in (False, True):
        lrn = make(fast)
        prepare(lrn)
        stats = [lrn.update(copy.deepcopy(b)) for b in _batches(n, act_dim)]
        runs.append((stats, lrn))
    (s0, l0), (s1, l1) = runs
    assert l1.__dict__.get("_fast") is not None and l0.__dict__.get("_fast") is None
    for a, b in zip(s0, s1, strict=True):
        assert a.keys() == b.keys()
        for k in a:
            assert a[k] == pytest.approx(b[k], abs=1e-6), k
    for part in ("actor", "critic", "critics", "actor_target", "critic_target", "critics_target"):
        if not hasattr(l0, part):
            continue
        m0, m1 = getattr(l0, part), getattr(l1, part)
        for (name, t0), (_, t1) in zip(m0.state_dict().items(), m1.state_dict().items(), strict=True):
            torch.testing.assert_close(t0, t1, atol=1e-6, rtol=0, msg=f"{part}.{name}")
        # the gradients the last update left: the actor loss sends none into a critic
        for (name, p0), (_, p1) in zip(m0.named_parameters(), m1.named_parameters(), strict=True):
            assert (p0.grad is None) == (p1.grad is None), f"{part}.{name}"
            if p0.grad is not None:
                torch.testing.assert_close(p0.grad, p1.grad, atol=1e-6, rtol=0, msg=f"{part}.{name}.grad")


def _sac(fast, act_dim=2, **kw):
    cfg = SACConfig(hidden=(8,), fast_update=fast, **kw)
    return SAC(OBS, GOAL, [-1.0] * act_dim, [2.0] * act_dim, cfg, seed=3)


@pytest.mark.parametrize("own", ["q1", "q2"])
def test_sac_critic_with_a_normaliser_of_its_own(own):
    def prepare(lrn):
        norm = _fitted_norm(5.0)  # not the actor's: that critic (and its target copy) read other inputs
        getattr(lrn, own).norm = norm
        getattr(lrn, f"{own}_target").norm = copy.deepcopy(norm)

    _agree(lambda fast: _sac(fast, normalise_inputs=True), prepare)


def test_sac_with_three_action_dimensions():
    _agree(lambda fast: _sac(fast, act_dim=3), act_dim=3)


def test_sac_log_std_clamped_at_both_ends():
    def prepare(lrn):  # raw log-stds of both signs, beyond +-0.05
        with torch.no_grad():
            lrn.actor.net[-1].weight.normal_(0.0, 1.0, generator=torch.Generator().manual_seed(0))

    _agree(lambda fast: _sac(fast, log_std_min=-0.05, log_std_max=0.05), prepare)


def _ddpg(fast, **kw):
    cfg = DDPGConfig(hidden=(8,), fast_update=fast, **kw)
    return DDPG(OBS, GOAL, [-1.0, -1.0], [1.0, 3.0], cfg, seed=3)  # mid (0, 1): not zero


def _big_actor_outputs(lrn):
    with torch.no_grad():  # preactivations of order 1, where tanh(u) and u differ
        lrn.actor.net[-1].weight.normal_(0.0, 1.0, generator=torch.Generator().manual_seed(0))
        lrn.actor_target.net[-1].weight.copy_(lrn.actor.net[-1].weight)


@pytest.mark.parametrize("targets", [True, False])
def test_ddpg_with_an_off_centre_box_and_the_action_penalty(targets):
    _agree(lambda fast: _ddpg(fast, use_target_networks=targets, action_l2=0.5), _big_actor_outputs)


def test_ddpg_bounded_critic_with_slack_one():
    _agree(lambda fast: _ddpg(fast, q_bound=5.0, q_slack=1.0))


def test_ddpg_critic_with_a_normaliser_of_its_own():
    def prepare(lrn):
        _big_actor_outputs(lrn)
        lrn.critic.norm = norm = _fitted_norm(5.0)  # not the actor's: the critic and its target read other inputs
        lrn.critic_target.norm = copy.deepcopy(norm)

    # clip 0.5: the clamp of obs and goal bites at both ends
    _agree(lambda fast: _ddpg(fast, normalise_inputs=True, norm_clip=0.5), prepare)


def test_ddpg_fast_greedy_action_reads_the_normaliser():
    lrn = DDPG(OBS, GOAL, [-1.0, -1.0], [1.0, 3.0], DDPGConfig(hidden=(8,), normalise_inputs=True, fast_act=True),
               seed=1)
    with torch.no_grad():
        lrn.norm.obs_shift.fill_(1.0), lrn.norm.goal_shift.fill_(-1.0)
        lrn.norm.obs_scale.fill_(0.5), lrn.norm.goal_scale.fill_(2.0)
        lrn.actor.net[-1].weight.normal_(0.0, 1.0, generator=torch.Generator().manual_seed(0))
    obs, goal = np.float32([[0.0, 1.0, 3.0], [2.0, -1.0, 0.5]]), np.float32([[0.5, -1.0], [-1.5, -1.0]])
    x = np.concatenate([np.clip((obs - 1.0) * 0.5, -5, 5), np.clip((goal + 1.0) * 2.0, -5, 5)], -1).astype(np.float64)
    layers = [m for m in lrn.actor.net if isinstance(m, nn.Linear)]
    for i, layer in enumerate(layers):
        x = x @ layer.weight.detach().double().numpy().T + layer.bias.detach().double().numpy()
        if i < len(layers) - 1:
            x = np.maximum(x, 0.0)
    want = np.tanh(x) * np.array([1.0, 2.0]) + np.array([0.0, 1.0])
    np.testing.assert_allclose(lrn.act(obs, goal, explore=False), want, rtol=1e-5, atol=1e-6)


def _not_mlp(n_in, n_out):
    return nn.Sequential(nn.Linear(n_in, 4), nn.Tanh(), nn.Linear(4, n_out))


@pytest.mark.parametrize("which", ["actor", "critic", "actor_target", "critic_target"])
def test_a_replaced_ddpg_net_is_named_in_the_error(which):
    lrn = _ddpg(True)
    net = _not_mlp(OBS + GOAL, 2) if which.startswith("actor") else _not_mlp(OBS + 2 + GOAL, 1)
    getattr(lrn, which).net = net
    with pytest.raises(ValueError, match=full(
            f"fast_update needs {which}.net to be the learner's own mlp (Linear/ReLU layers); got {net!r}. "
            "Set fast_update=False to train a replaced network with the readable update.")):
        lrn.update(_batches(1, 2)[0])


def test_a_replaced_sac_critic_net_is_named_in_the_error():
    lrn = _sac(True)
    lrn.q1.net = net = _not_mlp(OBS + 2 + GOAL, 1)
    with pytest.raises(ValueError, match=full(
            f"fast_update needs q1.net to be the learner's own mlp (Linear/ReLU layers); got {net!r}. "
            "Set fast_update=False to train a replaced network with the readable update.")):
        lrn.update(_batches(1, 2)[0])


@pytest.mark.parametrize("which", ["policy", "q1"])
def test_a_replaced_discrete_sac_net_is_named_in_the_error(which):
    lrn = DiscreteSAC(OBS, 3, DiscreteSACConfig(hidden=(8,), fast_update=True), seed=3)
    net = _not_mlp(OBS, 3)
    if which == "policy":
        lrn.policy, name = net, "policy"
    else:
        lrn.q1.net, name = net, "q1.net"
    rng = np.random.default_rng(0)
    batch = {"obs": rng.normal(size=(B, OBS)).astype(np.float32), "action": rng.integers(0, 3, B).astype(np.float32),
             "reward": np.zeros(B, np.float32), "next_obs": rng.normal(size=(B, OBS)).astype(np.float32),
             "terminated": np.zeros(B, np.float32), "discount": np.full(B, 0.99, np.float32)}
    with pytest.raises(ValueError, match=full(
            f"fast_update needs {name} to be the learner's own mlp (Linear/ReLU layers); got {net!r}. "
            "Set fast_update=False to train a replaced network with the readable update.")):
        lrn.update(batch)


def test_a_global_post_hook_alone_sends_the_step_through_the_optimiser():
    calls = []
    lrn = _ddpg(True)
    handle = register_optimizer_step_post_hook(lambda *a: calls.append(1))
    try:
        for b in _batches(3, 2):
            lrn.update(b)
    finally:
        handle.remove()
    assert len(calls) == 3 * 2  # the critic's and the actor's step, every update


def test_the_fast_twin_is_kept_while_nothing_was_replaced():
    lrn = _ddpg(True)
    b1, b2 = _batches(2, 2)
    lrn.update(b1)
    fast = lrn._fast
    assert fast.current()
    lrn.update(b2)
    assert lrn._fast is fast


def test_polyak_refuses_networks_with_different_buffers():
    with pytest.raises(ValueError):  # one normaliser more in the source
        fast_update.Polyak(nn.ModuleList([InputNorm(1, 1)]), nn.ModuleList([InputNorm(1, 1), InputNorm(1, 1)]))


def test_after_the_first_step_adam_is_stepped_without_optimizer_step():
    lrn = _ddpg(True)
    b1, b2, b3 = _batches(3, 2)
    lrn.update(b1)  # the first step makes Adam's state, through opt.step()
    calls = []
    for opt in (lrn.critic_opt, lrn.actor_opt):
        opt.step = lambda *a, _step=opt.step, **k: (calls.append(1), _step(*a, **k))[1]
    lrn.update(b2)
    lrn.update(b3)
    assert calls == []


def test_a_step_pre_hook_on_the_optimiser_sees_every_step():
    lrn = _ddpg(True)
    calls = []
    lrn.critic_opt.register_step_pre_hook(lambda *a: calls.append(1))
    for b in _batches(3, 2):
        lrn.update(b)
    assert len(calls) == 3


def test_a_replaced_optimiser_that_is_not_fused_adam_takes_its_own_step():
    def prepare(lrn):
        lrn.critic_opt = torch.optim.SGD(lrn.critic.parameters(), lr=0.01, momentum=0.9)

    _agree(lambda fast: _ddpg(fast), prepare)


def test_an_amsgrad_adam_takes_its_own_step():
    def prepare(lrn):
        # beta2 0.1: the second moment can fall within three updates, so its running maximum changes the step
        lrn.critic_opt = torch.optim.Adam(lrn.critic.parameters(), lr=1e-3, betas=(0.9, 0.1), amsgrad=True,
                                          fused=True)

    _agree(lambda fast: _ddpg(fast), prepare)


def test_an_adam_that_is_not_fused_is_stepped_by_optimizer_step():
    lrn = _ddpg(True)
    lrn.critic_opt = opt = torch.optim.Adam(lrn.critic.parameters(), lr=1e-3, fused=False)
    calls = []
    opt.step = lambda *a, _step=opt.step, **k: (calls.append(1), _step(*a, **k))[1]
    for b in _batches(3, 2):
        lrn.update(b)
    assert len(calls) == 3


def test_linear_layers_takes_only_linear_relu_stacks_with_biases():
    lin = nn.Linear(2, 3)
    (w, b), _ = fast_update.linear_layers(nn.Sequential(lin, nn.ReLU(), nn.Linear(3, 1)))
    assert w is lin.weight and b is lin.bias
    for seq in (nn.Sequential(nn.Linear(2, 3), nn.ReLU()),  # ends on an activation
                nn.Sequential(nn.Linear(2, 3, bias=False), nn.ReLU(), nn.Linear(3, 1)),
                nn.Sequential(nn.Linear(2, 3), nn.ReLU(inplace=True), nn.Linear(3, 1)),
                nn.Sequential(nn.Linear(2, 3), nn.Tanh(), nn.Linear(3, 1)),
                nn.Linear(2, 3)):
        assert fast_update.linear_layers(seq) is None, seq


def test_sac_with_a_fixed_temperature():
    _agree(lambda fast: _sac(fast, autotune=False, alpha_init=0.2))


def test_an_adam_with_decoupled_weight_decay_takes_its_own_step():
    # the fused call is given no decoupled weight decay (it would decay through the gradient, L2-style): such an
    # Adam must keep its own step, and the numbers then match the readable update's
    def prepare(lrn):
        lrn.critic_opt = torch.optim.Adam(lrn.critic.parameters(), lr=1e-2, weight_decay=0.5,
                                          decoupled_weight_decay=True, fused=True)

    _agree(lambda fast: _ddpg(fast), prepare)


def test_a_capturable_adam_is_stepped_by_optimizer_step():
    # capturable keeps Adam's step count on the device, which the fused call here does not handle: opt.step()
    lrn = _ddpg(True)
    lrn.critic_opt = opt = torch.optim.Adam(lrn.critic.parameters(), lr=1e-3, fused=True, capturable=True)
    calls = []
    opt.step = lambda *a, _step=opt.step, **k: (calls.append(1), _step(*a, **k))[1]
    for b in _batches(3, 2):
        lrn.update(b)
    assert len(calls) == 3  # every update's, not only the first (which makes Adam's state)


def test_an_adam_with_two_parameter_groups_takes_its_own_step():
    # two groups with their own learning rates: only Optimizer.step knows them
    def prepare(lrn):
        params = list(lrn.critic.parameters())
        lrn.critic_opt = torch.optim.Adam([{"params": params[:2]}, {"params": params[2:], "lr": 1e-2}],
                                          lr=1e-3, fused=True)

    _agree(lambda fast: _ddpg(fast), prepare)
