r"""Neural networks shared by the learners (:mod:`hrl_edu.ddpg`, :mod:`hrl_edu.sac`).

Every network is goal-conditioned in the simplest possible way: its input is the
concatenation ``[obs, goal]`` (the critic: ``[obs, action, goal]``). A learner that is
not goal-conditioned uses ``goal_dim = 0``; a ``(B, 0)`` tensor concatenates to nothing.

==============================  =========================  ==========================================
network                         ``forward(...)``           returns
==============================  =========================  ==========================================
:class:`DeterministicActor`     ``(obs, goal)``            action ``(B, act_dim)`` inside the bounds
:class:`SquashedGaussianActor`  ``(obs, goal)``            action ``(B, act_dim)``, log-prob ``(B,)``
:class:`Critic`                 ``(obs, action, goal)``    Q ``(B,)`` (flat, *not* ``(B, 1)``)
:class:`DiscreteCritic`         ``(obs, goal)``            Q ``(B, n_actions)``, one per option
==============================  =========================  ==========================================

**Bounded actions.** A box ``[low, high]`` is reached with a tanh squash::

    a = tanh(x) * half_range + mid,      mid = (high + low) / 2,  half_range = (high - low) / 2

**HAC's bounded critic.** With sparse rewards in {-1, 0} and an attempt that lasts at most
``H`` steps (after which subgoal testing gives the penalty ``-H``), every true Q value lies
in ``[-H, 0]``. HAC builds that range into the network::

    Q(s, a, g) = -H * sigmoid(x + offset),          x = last linear layer

The last layer starts near zero (weights ~ U(+-3e-3)), so initially ``Q ~ -H * sigmoid(offset)``.
Asking for ``-H * sigmoid(offset) = q_init`` (an optimistic ``q_init`` slightly below 0,
HAC uses -0.067) gives::

    sigmoid(offset) = p = -q_init / H
    offset = log(p / (1 - p)) = -log(1/p - 1) = -log(H / (-q_init) - 1)

which is Levy's ``q_offset = -log(q_limit / q_init - 1)`` with ``q_limit = -H``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import torch
from torch import nn

FINAL_INIT = 3e-3
"""Last layers start with weights and biases ~ U(-3e-3, 3e-3) (DDPG paper, HAC): the actor
starts near the middle of its box and a bounded critic starts at ``q_init``."""


def mlp(
    in_dim: int, hidden: tuple[int, ...], out_dim: int, activation: type[nn.Module] = nn.ReLU
) -> nn.Sequential:
    """``Linear -> activation`` for each hidden width, then a plain ``Linear`` to ``out_dim``.

    The last layer is initialised small (:data:`FINAL_INIT`), so the output starts near 0.
    """
    layers: list[nn.Module] = []
    sizes = [in_dim, *hidden]
    for a, b in zip(sizes[:-1], sizes[1:], strict=True):
        layers += [nn.Linear(a, b), activation()]
    last = nn.Linear(sizes[-1], out_dim)
    nn.init.uniform_(last.weight, -FINAL_INIT, FINAL_INIT)
    nn.init.uniform_(last.bias, -FINAL_INIT, FINAL_INIT)
    layers.append(last)
    return nn.Sequential(*layers)


def reinit_last(layer: nn.Linear, scale: float | None) -> None:
    """Re-draw a last layer: U(-scale, scale), or PyTorch's default Linear init when ``scale`` is None."""
    if scale is None:
        layer.reset_parameters()
    else:
        nn.init.uniform_(layer.weight, -scale, scale)
        nn.init.uniform_(layer.bias, -scale, scale)


def check_bounds(low, high) -> tuple[np.ndarray, np.ndarray]:
    """Validate an action box; return ``(low, high)`` as float32 vectors.

    Raises ``ValueError`` unless both are finite 1-D vectors of equal length with
    ``low < high`` everywhere (a tanh squash cannot reach an infinite or empty interval).
    """
    low = np.asarray(low, dtype=np.float32)
    high = np.asarray(high, dtype=np.float32)
    if low.ndim != 1 or low.shape != high.shape or low.size == 0:
        raise ValueError(
            f"action_low and action_high must be 1-D of equal length; got shapes {low.shape} and {high.shape}"
        )
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
        raise ValueError(f"action bounds must be finite; got low={low}, high={high}")
    if np.any(low >= high):
        raise ValueError(f"action bounds need low < high in every dimension; got low={low}, high={high}")
    return low, high


class InputNorm(nn.Module):
    r"""Running mean/std normalisation of the ``(obs, goal)`` inputs, clipped (OpenAI baselines' HER).

    ::

        obs_n  = clip((obs  - mean_obs)  / sqrt(var_obs  + eps), -clip, clip)
        goal_n = clip((goal - mean_goal) / sqrt(var_goal + eps), -clip, clip)

    Why: a raw ant state mixes absolute positions (|x| up to 12), angles and joint speeds; the
    first layer then sees inputs whose scales differ by 10-100x, and a tanh actor fed large
    inputs saturates early. ``eps`` is a floor added to the *variance* (default 0.01): an input whose
    standard deviation is below 0.1 is scaled up at most 10x (OpenAI's HER instead floors the standard
    deviation at 0.01). The statistics are *buffers* (saved in ``state_dict``, moved by
    ``.to``), updated by the learner from each training batch (:meth:`update`: Chan et al.'s
    parallel merge of count, mean, M2), so they estimate the replay buffer's distribution.
    One instance is shared by a learner's actor and critics, so they always see the same
    normalised inputs; target copies are synced by :func:`polyak_update`, which copies buffers.
    """

    def __init__(self, obs_dim: int, goal_dim: int, clip: float = 5.0, eps: float = 1e-2):
        super().__init__()
        self.clip, self.eps = float(clip), float(eps)
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))
        for name, dim in (("obs", obs_dim), ("goal", goal_dim)):
            self.register_buffer(f"{name}_mean", torch.zeros(dim, dtype=torch.float64))
            self.register_buffer(f"{name}_m2", torch.zeros(dim, dtype=torch.float64))
            self.register_buffer(f"{name}_scale", torch.ones(dim))  # 1 / sqrt(var + eps), float32
            self.register_buffer(f"{name}_shift", torch.zeros(dim))  # the mean, float32

    @torch.no_grad()
    def update(self, obs: torch.Tensor, goal: torch.Tensor) -> None:
        """Merge a batch ``(B, obs_dim)``, ``(B, goal_dim)`` into the running statistics."""
        n_b = obs.shape[0]
        if n_b == 0:
            return
        n_a = self.count.item()
        n = n_a + n_b
        for name, x in (("obs", obs), ("goal", goal)):
            x = x.double()
            mean_b = x.mean(0)
            m2_b = ((x - mean_b) ** 2).sum(0)
            mean, m2 = getattr(self, f"{name}_mean"), getattr(self, f"{name}_m2")
            delta = mean_b - mean
            mean += delta * (n_b / n)
            m2 += m2_b + delta**2 * (n_a * n_b / n)
            var = m2 / n
            getattr(self, f"{name}_shift").copy_(mean.float())
            getattr(self, f"{name}_scale").copy_((1.0 / torch.sqrt(var + self.eps)).float())
        self.count.fill_(n)

    def forward(self, obs: torch.Tensor, goal: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        c = self.clip
        return (
            ((obs - self.obs_shift) * self.obs_scale).clamp(-c, c),
            ((goal - self.goal_shift) * self.goal_scale).clamp(-c, c),
        )


class DeterministicActor(nn.Module):
    """``pi(s, g) = tanh(mlp([s, g])) * half_range + mid``: a deterministic action in the box."""

    def __init__(
        self,
        obs_dim: int,
        goal_dim: int,
        action_low,
        action_high,
        hidden: tuple[int, ...] = (64, 64, 64),
        norm: InputNorm | None = None,
    ):
        super().__init__()
        low, high = check_bounds(action_low, action_high)
        self.net = mlp(obs_dim + goal_dim, tuple(hidden), low.size)
        self.norm = norm  # optional shared input normaliser (see InputNorm)
        # Buffers (not parameters): they move with .to(device) and are saved in state_dict.
        self.register_buffer("mid", torch.as_tensor((high + low) / 2))
        self.register_buffer("half_range", torch.as_tensor((high - low) / 2))

    def preactivation(self, obs: torch.Tensor, goal: torch.Tensor) -> torch.Tensor:
        """``u = mlp([s, g])``, before the tanh. ``|u| > 3`` means the action sits at its bound
        (tanh(3) = 0.995) where the actor's gradient vanishes: the saturation instrument."""
        if self.norm is not None:
            obs, goal = self.norm(obs, goal)
        return self.net(torch.cat([obs, goal], dim=-1))

    def squash(self, u: torch.Tensor) -> torch.Tensor:
        return torch.tanh(u) * self.half_range + self.mid

    def forward(self, obs: torch.Tensor, goal: torch.Tensor) -> torch.Tensor:
        return self.squash(self.preactivation(obs, goal))


class SquashedGaussianActor(nn.Module):
    r"""SAC's policy: a Gaussian in an unbounded space, squashed by tanh into the box.

    ::

        mean, log_std = mlp([s, g]),   log_std clamped to [log_std_min, log_std_max]
        u = mean + std * eps,  eps ~ N(0, I)         (reparameterised: gradients flow into mean, std)
        y = tanh(u) in (-1, 1)^d,      a = y * half_range + mid
        log pi(y | s) = sum_i [ log N(u_i; mean_i, std_i) - log(1 - tanh(u_i)^2) ]

    TRAP, the tanh correction: ``u`` and ``y`` have different densities; forgetting the
    ``- log(1 - tanh(u)^2)`` term makes the entropy estimate wrong and alpha tuning drifts.
    We use the stable identity ``log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u))``
    (the naive form gives ``log 0 = -inf`` once tanh saturates).

    The returned log-prob is the density of ``y``, the action in *normalised* units
    (-1, 1)^d. The density of the scaled action ``a`` differs only by the constant
    ``-sum_i log(half_range_i)``, which has no gradient but would shift the entropy; keeping
    normalised units means a target entropy of ``-|A|`` means the same for every box.

    ``deterministic=True`` returns ``tanh(mean)`` (scaled), the greedy action;
    ``with_log_prob=False`` returns ``(action, None)`` and saves the log-prob's work.
    """

    def __init__(
        self,
        obs_dim: int,
        goal_dim: int,
        action_low,
        action_high,
        hidden: tuple[int, ...] = (256, 256, 256),
        log_std_min: float = -20.0,
        log_std_max: float = 2.0,
        norm: InputNorm | None = None,
    ):
        super().__init__()
        low, high = check_bounds(action_low, action_high)
        self.act_dim = low.size
        self.net = mlp(obs_dim + goal_dim, tuple(hidden), 2 * self.act_dim)  # [mean, log_std]
        self.norm = norm
        self.log_std_min, self.log_std_max = log_std_min, log_std_max
        self.register_buffer("mid", torch.as_tensor((high + low) / 2))
        self.register_buffer("half_range", torch.as_tensor((high - low) / 2))

    def preactivation(self, obs: torch.Tensor, goal: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``(mean, raw log_std)`` of the Gaussian before the tanh squash."""
        if self.norm is not None:
            obs, goal = self.norm(obs, goal)
        mean, log_std = self.net(torch.cat([obs, goal], dim=-1)).chunk(2, dim=-1)
        return mean, log_std

    def forward(
        self,
        obs: torch.Tensor,
        goal: torch.Tensor,
        deterministic: bool = False,
        generator: torch.Generator | None = None,
        with_log_prob: bool = True,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        mean, log_std = self.preactivation(obs, goal)
        log_std = log_std.clamp(self.log_std_min, self.log_std_max)
        std = log_std.exp()
        if deterministic:
            u = mean
        else:
            eps = torch.randn(mean.shape, generator=generator, device=mean.device, dtype=mean.dtype)
            u = mean + std * eps
        action = torch.tanh(u) * self.half_range + self.mid
        if not with_log_prob:  # acting needs no log-prob: skip its ~10 ops
            return action, None
        # log N(u; mean, std), written out: -((u - mean)/std)^2 / 2 - log std - log(2 pi)/2
        log_prob = (-0.5 * ((u - mean) / std) ** 2 - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        log_prob = log_prob - (2 * (math.log(2) - u - nn.functional.softplus(-2 * u))).sum(-1)
        return action, log_prob


def bounded_q_offset(q_bound: float, q_init: float) -> float:
    """The offset with ``-q_bound * sigmoid(offset) == q_init``: ``-log(q_bound / (-q_init) - 1)``.

    Needs ``-q_bound < q_init < 0`` (the initial value must lie strictly inside the range).
    """
    if not (q_bound > 0 and -q_bound < q_init < 0):
        raise ValueError(
            f"need q_bound > 0 and -q_bound < q_init < 0; got q_bound={q_bound}, q_init={q_init}"
        )
    return -math.log(q_bound / (-q_init) - 1)


class Critic(nn.Module):
    r"""``Q(s, a, g) = mlp([s, a, g])``, or HAC's bounded ``-H * sigmoid(mlp(...) + offset)`` in [-H, 0].

    Pass ``q_bound=H`` for the bounded version; ``q_init`` is its initial output (see the
    module docstring for the offset). Returns a flat ``(B,)`` tensor.

    ``q_slack = s > 0`` widens the range to :math:`[-(1+s)H,\; sH]`::

        Q = s H - (1 + 2 s) H * sigmoid(x + offset)

    TRAP (why the slack exists): HAC's true values include exactly 0 (goal reached) and, with
    Levy's target clipping, exactly -H. Those are the sigmoid's *asymptotes*: regressing onto
    them pushes the logit x towards +-infinity, where dQ/da = 0 and the actor learns nothing.
    With slack both ends are reached at finite logits.
    """

    def __init__(
        self,
        obs_dim: int,
        goal_dim: int,
        act_dim: int,
        hidden: tuple[int, ...] = (64, 64, 64),
        q_bound: float | None = None,
        q_init: float = -0.067,
        q_slack: float = 0.0,
        norm: InputNorm | None = None,
    ):
        super().__init__()
        if q_slack < 0:
            raise ValueError(f"q_slack must be >= 0; got {q_slack}")
        self.net = mlp(obs_dim + act_dim + goal_dim, tuple(hidden), 1)
        self.q_bound, self.q_slack = q_bound, float(q_slack)
        self.norm = norm
        if q_bound is None:
            self.offset = None
        else:  # q_init = sH - (1+2s)H sigmoid(offset)  <=>  sigmoid(offset) = (sH - q_init) / ((1+2s)H)
            s = self.q_slack
            self.offset = bounded_q_offset((1 + 2 * s) * q_bound, q_init - s * q_bound)

    def logit(self, obs: torch.Tensor, action: torch.Tensor, goal: torch.Tensor) -> torch.Tensor:
        """The pre-sigmoid ``x + offset`` (bounded critic) or Q itself (unbounded), ``(B,)``."""
        if self.norm is not None:
            obs, goal = self.norm(obs, goal)
        # TRAP: squeeze to (B,). A (B, 1) Q minus a (B,) target broadcasts to (B, B) silently.
        x = self.net(torch.cat([obs, action, goal], dim=-1)).squeeze(-1)
        return x if self.q_bound is None else x + self.offset

    def forward(self, obs: torch.Tensor, action: torch.Tensor, goal: torch.Tensor) -> torch.Tensor:
        x = self.logit(obs, action, goal)
        if self.q_bound is None:
            return x
        s, H = self.q_slack, self.q_bound
        if s == 0.0:
            return -H * torch.sigmoid(x)
        return s * H - (1 + 2 * s) * H * torch.sigmoid(x)


class DiscreteCritic(nn.Module):
    """``Q(s, g, .) = mlp([s, g])``: one Q value per discrete action (option), shape ``(B, n_actions)``."""

    def __init__(self, obs_dim: int, goal_dim: int, n_actions: int, hidden: tuple[int, ...] = (256, 256)):
        super().__init__()
        self.net = mlp(obs_dim + goal_dim, tuple(hidden), n_actions)

    def forward(self, obs: torch.Tensor, goal: torch.Tensor | None = None) -> torch.Tensor:
        return self.net(obs if goal is None else torch.cat([obs, goal], dim=-1))


# --------------------------------------------------------------------------------------
# Plumbing shared by the learners: input checks, numpy -> torch, Polyak averaging.
# --------------------------------------------------------------------------------------


def to_tensor(x, device: torch.device) -> torch.Tensor:
    """A float32 tensor on ``device`` from a numpy array, a list or a tensor (no copy when possible)."""
    if isinstance(x, torch.Tensor):
        return x.to(device=device, dtype=torch.float32)
    x = np.asarray(x, dtype=np.float32)
    if not x.flags.writeable:  # torch warns on read-only memory; copy instead
        x = x.copy()
    return torch.as_tensor(x, device=device)


def obs_goal_arrays(obs, goal, obs_dim: int, goal_dim: int) -> tuple[np.ndarray, np.ndarray, bool]:
    """Check one ``(obs_dim,)`` or a batch ``(B, obs_dim)`` of observations and the matching goals.

    Returns float32 arrays ``(B, obs_dim)``, ``(B, goal_dim)`` and ``single`` (whether the
    input was one unbatched observation). ``goal`` may be ``None`` when ``goal_dim == 0``.
    Raises ``ValueError`` naming the expected shapes.
    """
    obs = np.array(obs, dtype=np.float32)  # a fresh (writeable) copy: cheap, and torch-safe
    single = obs.ndim == 1
    if obs.ndim not in (1, 2) or obs.shape[-1] != obs_dim:
        raise ValueError(f"obs must have shape ({obs_dim},) or (B, {obs_dim}); got {obs.shape}")
    if goal is None and goal_dim == 0:
        goal = np.zeros((*obs.shape[:-1], 0), dtype=np.float32)
    goal = np.array(goal, dtype=np.float32)
    expected = (goal_dim,) if single else (obs.shape[0], goal_dim)
    if goal.shape != expected:
        raise ValueError(
            f"goal must have shape {expected} to match obs of shape {obs.shape}; got {goal.shape}"
        )
    if single:
        obs, goal = obs[None], goal[None]
    return obs, goal, single


def batch_tensors(
    batch: Mapping, shapes: Mapping[str, tuple[int, ...]], device: torch.device
) -> dict[str, torch.Tensor]:
    """Convert the named entries of a replay batch to float32 tensors, checking their shapes.

    ``shapes`` maps a key to the trailing shape expected after the batch dimension, e.g.
    ``{"obs": (obs_dim,), "reward": ()}``. A key whose trailing shape is ``(0,)`` (an empty
    goal) may be missing. Raises ``ValueError`` naming the expected shapes.
    """
    if "obs" not in batch:
        raise ValueError(f"batch is missing 'obs'; expected keys {sorted(shapes)}")
    size = len(batch["obs"])  # B, the batch size every entry must share
    out = {}
    for key, trailing in shapes.items():
        if key not in batch and trailing == (0,):
            out[key] = torch.zeros((size, 0), device=device)
            continue
        if key not in batch:
            raise ValueError(f"batch is missing {key!r}; expected keys {sorted(shapes)}")
        value = to_tensor(batch[key], device)
        if tuple(value.shape) != (size, *trailing):
            raise ValueError(
                f"batch[{key!r}] must have shape {(size, *trailing)} (B={size}); got {tuple(value.shape)}"
            )
        out[key] = value
    return out


def adam(params, lr: float, device: torch.device) -> torch.optim.Adam:
    """Adam; the fused kernel (one call for all parameters) where available: less per-step overhead."""
    return torch.optim.Adam(params, lr=lr, fused=device.type in ("cpu", "cuda"))


def td_target(reward, terminated, q_next, gamma, clip: tuple[float, float] | None = None):
    """The one-step TD target ``r + gamma * (1 - terminated) * q_next``, optionally clipped.

    Works elementwise on numpy arrays or torch tensors of equal shape (``(B,)``). ``gamma``
    may be a scalar or a per-sample array (e.g. ``gamma**k`` for an option that lasted k
    steps). ``clip=(low, high)`` clamps the result, e.g. ``(-H, 0)`` for HAC.

    >>> td_target(np.array([-1.0, 0.0]), np.array([0.0, 1.0]), np.array([-2.0, -5.0]), 0.5)
    array([-2.,  0.])
    """
    # (1 - terminated): no bootstrapping past a true end. A truncation has terminated = 0.
    target = reward + gamma * (1.0 - terminated) * q_next
    if clip is not None:
        low, high = clip
        target = target.clamp(low, high) if isinstance(target, torch.Tensor) else np.clip(target, low, high)
    return target


@torch.no_grad()
def polyak_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """``theta_target <- (1 - tau) * theta_target + tau * theta`` for every parameter; buffers are copied.

    Buffers (e.g. :class:`InputNorm`'s statistics) are not learned: the target must normalise
    its inputs exactly as the online network does, so they are copied, not averaged."""
    for p_target, p in zip(target.parameters(), source.parameters(), strict=True):
        p_target.lerp_(p, tau)
    for b_target, b in zip(target.buffers(), source.buffers(), strict=True):
        if b_target is not b:
            b_target.copy_(b)
