"""Direct checks of hrl_edu.nets against closed forms and hand-computed values (no training)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from torch import nn

from hrl_edu import nets

CPU = torch.device("cpu")


def _set_linear(layer: nn.Linear, weight, bias) -> None:
    with torch.no_grad():
        layer.weight.copy_(torch.as_tensor(weight, dtype=torch.float32))
        layer.bias.copy_(torch.as_tensor(bias, dtype=torch.float32))


# ----------------------------------------------------------------------------- mlp, reinit_last


def test_mlp_layers_widths_activation_and_small_last_layer():
    torch.manual_seed(0)
    net = nets.mlp(5, (7, 3), 2, activation=nn.Tanh)
    kinds = [type(m) for m in net]
    assert kinds == [nn.Linear, nn.Tanh, nn.Linear, nn.Tanh, nn.Linear]
    assert (net[0].in_features, net[0].out_features) == (5, 7)
    assert (net[2].in_features, net[2].out_features) == (7, 3)
    assert (net[4].in_features, net[4].out_features) == (3, 2)
    last = net[4]
    for t in (last.weight, last.bias):
        assert t.abs().max().item() <= 3e-3
        assert t.abs().max().item() > 1e-4  # drawn, not zero
    assert nets.FINAL_INIT == 3e-3
    # the hidden layers keep PyTorch's default init, larger than the last layer's
    assert net[0].weight.abs().max().item() > 0.05
    assert [type(m) for m in nets.mlp(2, (4,), 1)] == [nn.Linear, nn.ReLU, nn.Linear]


def test_mlp_with_no_hidden_layer_is_one_linear():
    net = nets.mlp(3, (), 2)
    assert len(net) == 1 and (net[0].in_features, net[0].out_features) == (3, 2)


def test_reinit_last_scale_and_default():
    torch.manual_seed(1)
    layer = nn.Linear(50, 40)
    nets.reinit_last(layer, 0.5)
    for t in (layer.weight, layer.bias):
        assert 0.4 < t.abs().max().item() <= 0.5
        assert t.min().item() < 0 < t.max().item()
    nets.reinit_last(layer, None)  # PyTorch's default: U(+-1/sqrt(50))
    bound = 1 / math.sqrt(50)
    assert 0.8 * bound < layer.weight.abs().max().item() <= bound
    assert 0.5 * bound < layer.bias.abs().max().item() <= bound


# ----------------------------------------------------------------------------- check_bounds


def test_check_bounds_returns_float32_vectors():
    low, high = nets.check_bounds([-1, 0], [1, 2])
    assert low.dtype == np.float32 and high.dtype == np.float32
    np.testing.assert_array_equal(low, [-1, 0])
    np.testing.assert_array_equal(high, [1, 2])


@pytest.mark.parametrize(
    "low, high, message",
    [
        ([[0.0]], [[1.0]], "must be 1-D of equal length"),
        ([0.0, 0.0], [1.0], "must be 1-D of equal length"),
        ([], [], "must be 1-D of equal length"),
        ([0.0, -np.inf], [1.0, 1.0], "must be finite"),
        ([0.0, 0.0], [1.0, np.nan], "must be finite"),
        ([0.0, 1.0], [1.0, 1.0], "need low < high"),
        ([0.0, 2.0], [1.0, 1.0], "need low < high"),
    ],
)
def test_check_bounds_refuses_bad_boxes(low, high, message):
    with pytest.raises(ValueError, match=message):
        nets.check_bounds(low, high)


# ----------------------------------------------------------------------------- InputNorm


def test_input_norm_statistics_match_numpy_over_three_batches():
    rng = np.random.default_rng(0)
    batches = [rng.normal(3.0, 2.0, size=(n, 3)) for n in (5, 1, 9)]
    goals = [rng.normal(-1.0, 0.5, size=(b.shape[0], 2)) for b in batches]
    norm = nets.InputNorm(3, 2, clip=100.0, eps=0.25)
    norm.update(torch.zeros(0, 3), torch.zeros(0, 2))  # an empty batch changes nothing
    assert norm.count.item() == 0
    for b, g in zip(batches, goals, strict=True):
        norm.update(torch.as_tensor(b, dtype=torch.float32), torch.as_tensor(g, dtype=torch.float32))
    x, y = np.concatenate(batches).astype(np.float32), np.concatenate(goals).astype(np.float32)
    assert norm.count.item() == 15
    for name, data in (("obs", x), ("goal", y)):
        mean, var = data.astype(np.float64).mean(0), data.astype(np.float64).var(0)
        np.testing.assert_allclose(getattr(norm, f"{name}_mean").numpy(), mean, rtol=1e-6)
        np.testing.assert_allclose(getattr(norm, f"{name}_m2").numpy(), var * 15, rtol=1e-5)
        np.testing.assert_allclose(getattr(norm, f"{name}_shift").numpy(), mean, rtol=1e-5)
        np.testing.assert_allclose(getattr(norm, f"{name}_scale").numpy(), 1 / np.sqrt(var + 0.25), rtol=1e-5)
    o, g = norm(torch.as_tensor(x), torch.as_tensor(y))
    np.testing.assert_allclose(o.numpy(), (x - x.mean(0)) / np.sqrt(x.var(0) + 0.25), rtol=1e-4, atol=1e-5)
    np.testing.assert_allclose(g.numpy(), (y - y.mean(0)) / np.sqrt(y.var(0) + 0.25), rtol=1e-4, atol=1e-5)


def test_input_norm_defaults_and_clip():
    norm = nets.InputNorm(1, 1)
    assert (norm.clip, norm.eps) == (5.0, 1e-2)
    assert norm.count.dtype == torch.float64 and norm.obs_mean.dtype == torch.float64
    # before any update: identity, then clipped to +-5
    o, g = norm(torch.tensor([[2.0], [7.0], [-9.0]]), torch.tensor([[-3.0], [6.0], [5.0]]))
    assert o.flatten().tolist() == [2.0, 5.0, -5.0]
    assert g.flatten().tolist() == [-3.0, 5.0, 5.0]
    # one batch of two: mean 1, var 1 -> scale 1/sqrt(1 + 0.01)
    norm.update(torch.tensor([[0.0], [2.0]]), torch.tensor([[4.0], [4.0]]))
    assert norm.obs_scale.item() == pytest.approx(1 / math.sqrt(1.01), rel=1e-6)
    assert norm.goal_scale.item() == pytest.approx(10.0, rel=1e-6)  # var 0: 1/sqrt(eps)
    o, g = norm(torch.tensor([[3.0]]), torch.tensor([[4.2]]))
    assert o.item() == pytest.approx(2 / math.sqrt(1.01), rel=1e-5)
    assert g.item() == pytest.approx(2.0, rel=1e-4)
    small = nets.InputNorm(1, 1, clip=0.5)
    o, g = small(torch.tensor([[0.7], [-0.2]]), torch.tensor([[-0.9], [0.3]]))
    assert o.flatten().tolist() == pytest.approx([0.5, -0.2])
    assert g.flatten().tolist() == pytest.approx([-0.5, 0.3])


def test_input_norm_second_batch_merge_by_hand():
    norm = nets.InputNorm(1, 0, eps=0.0, clip=1e9)
    norm.update(torch.tensor([[1.0], [3.0]]), torch.zeros(2, 0))  # mean 2, m2 2
    norm.update(torch.tensor([[8.0]]), torch.zeros(1, 0))  # all three: mean 4
    assert norm.count.item() == 3
    assert norm.obs_mean.item() == pytest.approx(4.0)
    assert norm.obs_m2.item() == pytest.approx(26.0)  # (1-4)^2 + (3-4)^2 + (8-4)^2
    assert norm.obs_scale.item() == pytest.approx(1 / math.sqrt(26 / 3), rel=1e-6)


# ----------------------------------------------------------------------------- actors


def test_deterministic_actor_is_tanh_of_the_linear_map_scaled_into_the_box():
    actor = nets.DeterministicActor(2, 1, [-1.0, 2.0], [3.0, 4.0], hidden=())
    _set_linear(actor.net[0], [[0.5, -1.0, 2.0], [1.0, 0.0, -0.5]], [0.1, -0.2])
    np.testing.assert_allclose(actor.mid.numpy(), [1.0, 3.0])
    np.testing.assert_allclose(actor.half_range.numpy(), [2.0, 1.0])
    obs, goal = torch.tensor([[1.0, 2.0], [0.0, -1.0]]), torch.tensor([[0.5], [3.0]])
    u = np.array([[0.5 - 2.0 + 1.0 + 0.1, 1.0 - 0.25 - 0.2], [1.0 + 6.0 + 0.1, -1.5 - 0.2]])
    np.testing.assert_allclose(actor.preactivation(obs, goal).detach().numpy(), u, rtol=1e-6)
    expected = np.tanh(u) * [2.0, 1.0] + [1.0, 3.0]
    np.testing.assert_allclose(actor(obs, goal).detach().numpy(), expected, rtol=1e-6)
    assert actor.mid.dtype == torch.float32


def test_actors_read_their_inputs_through_the_normaliser():
    norm = nets.InputNorm(2, 1, clip=1.0)
    actor = nets.DeterministicActor(2, 1, [-1.0], [1.0], hidden=(), norm=norm)
    _set_linear(actor.net[0], [[1.0, 1.0, 1.0]], [0.0])
    obs, goal = torch.tensor([[3.0, -0.5]]), torch.tensor([[4.0]])
    assert actor.preactivation(obs, goal).item() == pytest.approx(1.0 - 0.5 + 1.0)
    sac = nets.SquashedGaussianActor(2, 1, [-1.0], [1.0], hidden=(), norm=norm)
    _set_linear(sac.net[0], [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0]], [0.0, 0.0])
    mean, _ = sac.preactivation(obs, goal)
    assert mean.item() == pytest.approx(1.5)


def _gaussian_actor():
    actor = nets.SquashedGaussianActor(1, 1, [-1.0, 0.0], [3.0, 1.0], hidden=(), log_std_min=-3.0, log_std_max=0.5)
    # rows: mean_0, mean_1, log_std_0, log_std_1 of [s, g]
    _set_linear(actor.net[0], [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0]], [0.0, 0.0, -0.7, 5.0])
    return actor


def test_squashed_gaussian_log_prob_matches_the_change_of_variables():
    actor = _gaussian_actor()
    assert actor.act_dim == 2 and actor.net[0].out_features == 4
    np.testing.assert_allclose(actor.mid.numpy(), [1.0, 0.5])
    np.testing.assert_allclose(actor.half_range.numpy(), [2.0, 0.5])
    obs, goal = torch.tensor([[0.3], [-1.2]]), torch.tensor([[0.8], [2.5]])
    gen = torch.Generator().manual_seed(7)
    action, log_prob = actor(obs, goal, generator=gen)
    eps = torch.randn((2, 2), generator=torch.Generator().manual_seed(7)).double().numpy()
    mean = np.array([[0.3, 0.8], [-1.2, 2.5]])
    log_std = np.array([-0.7, 0.5])  # the second clamped down from 5 to log_std_max
    std = np.exp(log_std)
    u = mean + std * eps
    np.testing.assert_allclose(action.detach().numpy(), np.tanh(u) * [2.0, 0.5] + [1.0, 0.5], rtol=1e-5)
    gauss = -0.5 * eps**2 - log_std - 0.5 * np.log(2 * np.pi)
    expected = (gauss - np.log(1 - np.tanh(u) ** 2)).sum(-1)
    np.testing.assert_allclose(log_prob.detach().numpy(), expected, rtol=1e-4)
    assert log_prob.shape == (2,)


def test_squashed_gaussian_clamps_log_std_from_below_and_deterministic_is_tanh_mean():
    actor = _gaussian_actor()
    with torch.no_grad():
        actor.net[0].bias.copy_(torch.tensor([0.0, 0.0, -10.0, -0.2]))
    obs, goal = torch.tensor([[0.4]]), torch.tensor([[-0.6]])
    action, log_prob = actor(obs, goal, deterministic=True)
    np.testing.assert_allclose(action.detach().numpy(), [[np.tanh(0.4) * 2 + 1, np.tanh(-0.6) * 0.5 + 0.5]],
                               rtol=1e-6)
    log_std = np.array([-3.0, -0.2])  # -10 clamped up to log_std_min
    expected = (-log_std - 0.5 * np.log(2 * np.pi) - np.log(1 - np.tanh([0.4, -0.6]) ** 2)).sum()
    assert log_prob.item() == pytest.approx(expected, rel=1e-5)
    action2, none = actor(obs, goal, deterministic=True, with_log_prob=False)
    assert none is None
    torch.testing.assert_close(action2, action)


def test_squashed_gaussian_defaults_and_sampling_uses_the_generator():
    actor = nets.SquashedGaussianActor(2, 0, [-1.0], [1.0])
    assert (actor.log_std_min, actor.log_std_max) == (-20.0, 2.0)
    assert [m.out_features for m in actor.net if isinstance(m, nn.Linear)] == [256, 256, 256, 2]
    obs, goal = torch.zeros(3, 2), torch.zeros(3, 0)
    a1, _ = actor(obs, goal, generator=torch.Generator().manual_seed(3))
    a2, _ = actor(obs, goal, generator=torch.Generator().manual_seed(3))
    a3, _ = actor(obs, goal, generator=torch.Generator().manual_seed(4))
    torch.testing.assert_close(a1, a2)
    assert not torch.equal(a1, a3)


def test_squashed_gaussian_log_prob_stays_finite_when_saturated():
    actor = nets.SquashedGaussianActor(1, 0, [-1.0], [1.0], hidden=())
    _set_linear(actor.net[0], [[1.0], [0.0]], [0.0, -3.0])
    _, log_prob = actor(torch.tensor([[40.0]]), torch.zeros(1, 0), deterministic=True)
    # log(1 - tanh(u)^2) ~ 2 (log 2 - u) for large u
    expected = 3.0 - 0.5 * math.log(2 * math.pi) - 2 * (math.log(2) - 40.0)
    assert log_prob.item() == pytest.approx(expected, rel=1e-5)


def test_default_actor_widths():
    actor = nets.DeterministicActor(2, 1, [-1.0], [1.0])
    assert [m.out_features for m in actor.net if isinstance(m, nn.Linear)] == [64, 64, 64, 1]
    assert actor.norm is None


# ----------------------------------------------------------------------------- critics


@pytest.mark.parametrize("q_bound, q_init", [(10.0, -0.067), (4.0, -1.0), (1.0, -0.5)])
def test_bounded_q_offset_closed_form(q_bound, q_init):
    offset = nets.bounded_q_offset(q_bound, q_init)
    assert -q_bound / (1 + math.exp(-offset)) == pytest.approx(q_init, rel=1e-9)
    assert offset == pytest.approx(math.log((-q_init / q_bound) / (1 + q_init / q_bound)))


@pytest.mark.parametrize("q_bound, q_init", [(0.0, -0.1), (-1.0, -0.1), (10.0, 0.0), (10.0, -10.0), (10.0, 0.5),
                                             (10.0, -11.0)])
def test_bounded_q_offset_refuses_an_initial_value_outside_the_range(q_bound, q_init):
    with pytest.raises(ValueError, match="need q_bound > 0 and -q_bound < q_init < 0"):
        nets.bounded_q_offset(q_bound, q_init)


def _critic(**kw):
    critic = nets.Critic(1, 1, 1, hidden=(), **kw)
    _set_linear(critic.net[0], [[1.0, -2.0, 0.5]], [0.25])
    return critic


def test_unbounded_critic_is_the_flat_linear_map():
    critic = _critic()
    assert critic.offset is None and critic.norm is None
    obs, act, goal = torch.tensor([[1.0], [2.0]]), torch.tensor([[0.5], [-1.0]]), torch.tensor([[2.0], [0.0]])
    expected = torch.tensor([1.0 - 1.0 + 1.0 + 0.25, 2.0 + 2.0 + 0.0 + 0.25])
    torch.testing.assert_close(critic(obs, act, goal), expected)
    torch.testing.assert_close(critic.logit(obs, act, goal), expected)
    assert [m.out_features for m in nets.Critic(1, 1, 1).net if isinstance(m, nn.Linear)] == [64, 64, 64, 1]


def test_bounded_critic_is_minus_H_sigmoid_of_logit_plus_offset():
    critic = _critic(q_bound=5.0, q_init=-0.5)
    offset = -math.log(5.0 / 0.5 - 1)
    assert critic.offset == pytest.approx(offset)
    obs, act, goal = torch.tensor([[1.0]]), torch.tensor([[0.5]]), torch.tensor([[2.0]])
    x = 1.0 - 1.0 + 1.0 + 0.25 + offset
    assert critic.logit(obs, act, goal).item() == pytest.approx(x, rel=1e-6)
    assert critic(obs, act, goal).item() == pytest.approx(-5.0 / (1 + math.exp(-x)), rel=1e-6)
    with torch.no_grad():  # zero last layer: the output is q_init
        critic.net[0].weight.zero_()
        critic.net[0].bias.zero_()
    assert critic(obs, act, goal).item() == pytest.approx(-0.5, rel=1e-6)
    assert nets.Critic(1, 1, 1, hidden=(), q_bound=10.0).offset == pytest.approx(-math.log(10 / 0.067 - 1))


def test_slack_critic_closed_form_and_initial_value():
    s, H = 0.1, 5.0
    critic = _critic(q_bound=H, q_init=-0.5, q_slack=s)
    assert critic.q_slack == s and isinstance(critic.q_slack, float)
    offset = -math.log((1 + 2 * s) * H / (s * H + 0.5) - 1)
    assert critic.offset == pytest.approx(offset)
    obs, act, goal = torch.tensor([[1.0]]), torch.tensor([[0.5]]), torch.tensor([[2.0]])
    x = 1.25 + offset
    expected = s * H - (1 + 2 * s) * H / (1 + math.exp(-x))
    assert critic(obs, act, goal).item() == pytest.approx(expected, rel=1e-6)
    with torch.no_grad():
        critic.net[0].weight.zero_()
        critic.net[0].bias.zero_()
    assert critic(obs, act, goal).item() == pytest.approx(-0.5, rel=1e-6)
    with pytest.raises(ValueError, match="q_slack must be >= 0"):
        nets.Critic(1, 1, 1, q_slack=-0.01)
    nets.Critic(1, 1, 1, q_slack=0.0)  # zero slack is allowed


def test_critic_reads_obs_and_goal_through_the_normaliser():
    norm = nets.InputNorm(1, 1, clip=1.0)
    critic = nets.Critic(1, 1, 1, hidden=(), norm=norm)
    _set_linear(critic.net[0], [[1.0, 1.0, 1.0]], [0.0])
    q = critic(torch.tensor([[3.0]]), torch.tensor([[3.0]]), torch.tensor([[-4.0]]))
    assert q.item() == pytest.approx(1.0 + 3.0 - 1.0)  # the action is not normalised


def test_discrete_critic_with_and_without_goal():
    critic = nets.DiscreteCritic(2, 1, 3, hidden=())
    _set_linear(critic.net[0], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0, 0.5, 0.0])
    q = critic(torch.tensor([[1.0, 2.0]]), torch.tensor([[3.0]]))
    torch.testing.assert_close(q, torch.tensor([[1.0, 2.5, 3.0]]))
    flat = nets.DiscreteCritic(3, 0, 3, hidden=())
    _set_linear(flat.net[0], np.eye(3), [0.0, 0.0, 0.0])
    torch.testing.assert_close(flat(torch.tensor([[1.0, 2.0, 3.0]])), torch.tensor([[1.0, 2.0, 3.0]]))
    assert [m.out_features for m in nets.DiscreteCritic(2, 1, 3).net if isinstance(m, nn.Linear)] == [256, 256, 3]


# ----------------------------------------------------------------------------- plumbing


def test_to_tensor_from_arrays_lists_tensors_and_read_only_memory():
    t = nets.to_tensor(np.arange(3, dtype=np.float64), CPU)
    assert t.dtype == torch.float32 and t.tolist() == [0.0, 1.0, 2.0]
    assert nets.to_tensor([1, 2], CPU).dtype == torch.float32
    assert nets.to_tensor(torch.tensor([1, 2]), CPU).dtype == torch.float32
    ro = np.ones(2, dtype=np.float32)
    ro.flags.writeable = False
    with __import__("warnings").catch_warnings():
        __import__("warnings").simplefilter("error")
        t = nets.to_tensor(ro, CPU)
    t += 1  # a copy: the read-only array is untouched
    assert ro.tolist() == [1.0, 1.0]


def test_obs_goal_arrays_single_batched_and_errors():
    obs, goal, single = nets.obs_goal_arrays([1, 2], [3], 2, 1)
    assert single and obs.shape == (1, 2) and goal.shape == (1, 1) and obs.dtype == np.float32
    obs, goal, single = nets.obs_goal_arrays(np.zeros((4, 2)), np.zeros((4, 1)), 2, 1)
    assert not single and obs.shape == (4, 2) and goal.shape == (4, 1)
    obs, goal, single = nets.obs_goal_arrays(np.zeros((4, 2)), None, 2, 0)
    assert goal.shape == (4, 0) and goal.dtype == np.float32
    obs, goal, single = nets.obs_goal_arrays(np.zeros(2), None, 2, 0)
    assert single and goal.shape == (1, 0)
    with pytest.raises(ValueError, match=r"obs must have shape \(2,\) or \(B, 2\); got \(3,\)"):
        nets.obs_goal_arrays(np.zeros(3), [0], 2, 1)
    with pytest.raises(ValueError, match="obs must have shape"):
        nets.obs_goal_arrays(np.zeros((1, 1, 2)), [0], 2, 1)
    with pytest.raises(ValueError, match=r"goal must have shape \(4, 1\) to match obs of shape \(4, 2\); got \(4,\)"):
        nets.obs_goal_arrays(np.zeros((4, 2)), np.zeros(4), 2, 1)
    with pytest.raises(ValueError, match=r"goal must have shape \(1,\)"):
        nets.obs_goal_arrays(np.zeros(2), np.zeros(2), 2, 1)
    src = np.zeros(2, dtype=np.float32)
    obs, _, _ = nets.obs_goal_arrays(src, [0], 2, 1)
    obs[0, 0] = 5
    assert src[0] == 0  # a copy


def test_batch_tensors_shapes_missing_keys_and_empty_goals():
    shapes = {"obs": (2,), "reward": (), "goal": (0,)}
    out = nets.batch_tensors({"obs": np.zeros((3, 2)), "reward": [1, 2, 3]}, shapes, CPU)
    assert out["obs"].shape == (3, 2) and out["reward"].tolist() == [1.0, 2.0, 3.0]
    assert out["goal"].shape == (3, 0) and out["goal"].dtype == torch.float32
    with pytest.raises(ValueError, match=r"batch is missing 'obs'; expected keys \['goal', 'obs', 'reward'\]"):
        nets.batch_tensors({"reward": [1]}, shapes, CPU)
    with pytest.raises(ValueError, match=r"batch is missing 'reward'; expected keys"):
        nets.batch_tensors({"obs": np.zeros((3, 2))}, shapes, CPU)
    with pytest.raises(ValueError, match=r"batch\['reward'\] must have shape \(3,\) \(B=3\); got \(2,\)"):
        nets.batch_tensors({"obs": np.zeros((3, 2)), "reward": [1, 2]}, shapes, CPU)
    out = nets.batch_tensors({"obs": np.zeros((3, 2)), "reward": [1, 2, 3], "goal": np.zeros((3, 0))}, shapes, CPU)
    assert out["goal"].shape == (3, 0)


def test_adam_uses_the_fused_kernel_on_cpu():
    p = nn.Parameter(torch.zeros(2))
    opt = nets.adam([p], 0.01, CPU)
    assert opt.defaults["lr"] == 0.01 and opt.defaults["fused"] is True
    assert nets.adam([p], 0.01, torch.device("meta")).defaults["fused"] is False


def test_td_target_numpy_and_torch_with_and_without_clip():
    r, d, q = np.array([-1.0, 0.0, -1.0]), np.array([0.0, 1.0, 0.0]), np.array([-2.0, -5.0, -30.0])
    np.testing.assert_allclose(nets.td_target(r, d, q, 0.5), [-2.0, 0.0, -16.0])
    np.testing.assert_allclose(nets.td_target(r, d, q, np.array([1.0, 1.0, 0.25])), [-3.0, 0.0, -8.5])
    np.testing.assert_allclose(nets.td_target(r, d, q, 0.5, clip=(-10.0, -1.5)), [-2.0, -1.5, -10.0])
    t = nets.td_target(torch.tensor(r), torch.tensor(d), torch.tensor(q), 0.5, clip=(-10.0, -1.5))
    assert isinstance(t, torch.Tensor) and t.tolist() == [-2.0, -1.5, -10.0]


def test_polyak_update_moves_parameters_by_tau_and_copies_buffers():
    src, tgt = nets.InputNorm(1, 1), nets.InputNorm(1, 1)
    src.update(torch.tensor([[1.0], [3.0]]), torch.tensor([[0.0], [2.0]]))
    a, b = nn.Linear(2, 1), nn.Linear(2, 1)
    _set_linear(a, [[1.0, 2.0]], [4.0])
    _set_linear(b, [[0.0, 0.0]], [0.0])
    ma, mb = nn.ModuleList([a, src]), nn.ModuleList([b, tgt])
    nets.polyak_update(mb, ma, 0.25)
    assert b.weight.tolist() == [[0.25, 0.5]] and b.bias.tolist() == [1.0]
    for (name, bt), (_, bs) in zip(tgt.named_buffers(), src.named_buffers(), strict=True):
        torch.testing.assert_close(bt, bs, msg=name)
    nets.polyak_update(mb, mb, 0.5)  # a module onto itself: unchanged
    assert b.bias.tolist() == [1.0]


def test_polyak_update_refuses_networks_of_different_shapes():
    with pytest.raises(ValueError):  # one parameter tensor more in the source
        nets.polyak_update(nn.Linear(2, 1, bias=False), nn.Linear(2, 1), 0.5)
    with pytest.raises(ValueError):  # the same parameters, one buffer more in the source
        nets.polyak_update(nn.ModuleList([nn.Linear(1, 1)]),
                           nn.ModuleList([nn.Linear(1, 1), nets.InputNorm(0, 0)]), 0.5)


# ----------------------------------------------------------------------------- devices, dtypes, wider boxes
# The meta device holds shapes, dtypes and devices but no data: it shows where a tensor is made on a CPU machine.
META = torch.device("meta")


def test_adam_fuses_on_cuda_devices_too():
    p = nn.Parameter(torch.zeros(2))  # fused Adam accepts CPU parameters whatever device it is told
    assert nets.adam([p], 0.01, torch.device("cuda")).defaults["fused"] is True


def test_plumbing_makes_its_tensors_on_the_given_device():
    out = nets.batch_tensors({"obs": np.zeros((3, 2))}, {"obs": (2,), "goal": (0,)}, META)
    assert out["obs"].device == META and out["goal"].device == META
    assert nets.to_tensor(np.zeros(2), META).device == META
    assert nets.to_tensor(torch.zeros(2), META).device == META


def test_batch_tensors_converts_the_keys_after_a_missing_empty_goal():
    out = nets.batch_tensors({"obs": np.zeros((3, 2)), "reward": [1, 2, 3]},
                             {"goal": (0,), "obs": (2,), "reward": ()}, CPU)
    assert sorted(out) == ["goal", "obs", "reward"] and out["reward"].tolist() == [1.0, 2.0, 3.0]


def test_obs_goal_arrays_checks_a_goal_given_with_goal_dim_zero_and_returns_float32_goals():
    with pytest.raises(ValueError, match=r"goal must have shape \(0,\)"):
        nets.obs_goal_arrays(np.zeros(2), np.zeros(3), 2, 0)
    _, goal, _ = nets.obs_goal_arrays([0.0, 1.0], [0.5], 2, 1)  # a list: float64 for numpy
    assert goal.dtype == np.float32


def test_slack_critic_with_slack_one():
    s, H = 1.0, 2.0  # the range [-(1+s)H, sH] = [-4, 2]
    critic = _critic(q_bound=H, q_init=-0.5, q_slack=s)
    with torch.no_grad():
        critic.net[0].weight.zero_()
        critic.net[0].bias.zero_()
    obs, act, goal = torch.tensor([[1.0]]), torch.tensor([[0.5]]), torch.tensor([[2.0]])
    x = critic.offset
    assert critic(obs, act, goal).item() == pytest.approx(s * H - (1 + 2 * s) * H / (1 + math.exp(-x)), rel=1e-6)
    assert critic(obs, act, goal).item() == pytest.approx(-0.5, rel=1e-6)


def test_squashed_gaussian_splits_mean_and_log_std_in_halves_for_three_actions():
    actor = nets.SquashedGaussianActor(1, 0, [-1.0] * 3, [1.0] * 3, hidden=())
    _set_linear(actor.net[0], [[1.0], [2.0], [3.0], [-1.0], [-2.0], [-3.0]], [0.0] * 6)
    mean, log_std = actor.preactivation(torch.tensor([[1.0]]), torch.zeros((1, 0)))
    assert mean.tolist() == [[1.0, 2.0, 3.0]] and log_std.tolist() == [[-1.0, -2.0, -3.0]]


def test_input_norm_keeps_its_sums_of_squares_in_float64():
    norm = nets.InputNorm(2, 1)
    assert norm.obs_m2.dtype == torch.float64 and norm.goal_m2.dtype == torch.float64
    assert norm.obs_mean.dtype == torch.float64 and norm.count.dtype == torch.float64


def test_squashed_gaussian_draws_its_noise_on_the_means_device_and_dtype():
    actor = nets.SquashedGaussianActor(1, 0, [-1.0, -1.0], [1.0, 1.0], hidden=()).double()
    with torch.no_grad():
        actor.net[0].weight.zero_()
        actor.net[0].bias.zero_()  # mean 0, std 1: u is the noise itself
    obs, goal = torch.zeros((3, 1), dtype=torch.float64), torch.zeros((3, 0), dtype=torch.float64)
    action, _ = actor(obs, goal, generator=torch.Generator().manual_seed(0))
    eps = torch.randn((3, 2), generator=torch.Generator().manual_seed(0), dtype=torch.float64)
    assert action.dtype == torch.float64
    torch.testing.assert_close(action, torch.tanh(eps), rtol=0, atol=0)
    meta = nets.SquashedGaussianActor(1, 0, [-1.0, -1.0], [1.0, 1.0], hidden=()).to(META)
    action, log_prob = meta(torch.zeros((3, 1), device=META), torch.zeros((3, 0), device=META))
    assert action.device == META and log_prob.device == META and log_prob.shape == (3,)
