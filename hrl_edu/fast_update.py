r"""The fast update path: the learners' readable ``update`` maths with less per-operation overhead.

At the sizes this package trains (64-256 wide, batches of 256-1024, one CPU core) a gradient step
costs more in *overhead per operation* (Python, module dispatch, autograd bookkeeping, the
optimiser's own Python) than in arithmetic. The readable updates in :mod:`hrl_edu.ddpg` and
:mod:`hrl_edu.sac` are what the tutorials show; the classes here run **the same operations on the
same tensors in the same order**, and drop only the overhead around them:

================================================  =================================================
readable update                                   fast update
================================================  =================================================
``net(x)`` through ``nn.Sequential``              ``F.linear`` / in-place ``relu_`` on cached layers
``norm(obs, goal)`` inside every network call     once per normaliser and batch (same values)
critic frozen by ``requires_grad_(False/True)``   ``backward(inputs=actor_params)``: same gradients
actor and temperature: two ``backward``           one ``backward`` of the sum (the losses share
                                                  no parameter: alpha and log-prob are detached)
``Adam.step()`` (fused kernel + Python)           the same ``torch._fused_adam_`` kernel on cached lists
Polyak: one ``lerp_`` per tensor                  ``torch._foreach_lerp_`` (same arithmetic)
one ``.item()`` per logged number                 one ``.tolist()``
================================================  =================================================

Nothing is reassociated, so on CPU the fast path gives the readable path's losses and parameters
bit for bit (``tests/test_fast_update.py`` checks it, at float tolerance, for every option). A
learner's checkpoint is the same either way: the fast path owns no state, it reads the learner's
modules and optimisers at every step (so ``load_state_dict`` and a changed learning rate apply).

Every learner config has ``fast_update: bool = True``; ``False`` runs the readable update. The learners attach
the fast path from outside their readable ``update`` with the decorator :func:`fast_path`, so the readable code
reads straight through (and ``inspect.getsource`` shows it). The fast
path refuses (``ValueError``) a network that is not the learner's own ``Linear``/``ReLU`` mlp, and an
optimiser that is not single-group fused Adam (another device, one a user replaced) is stepped
through its own ``step()``. A replaced network or optimiser is picked up at the next update.

Pseudocode of :meth:`FastDDPG.update` (the readable one's steps 1-4, the same equations)::

    obs_n, goal_n  = norm(obs, goal)                      # once for the online nets
    y      = td_target(r, d, Q_targ(s', pi_targ(s', g), g))                        (no grad)
    L_Q    = mean (Q(s, a, g) - y)^2;     backward;  fused Adam (critic)
    L_pi   = -mean Q(s, pi(s, g), g) [+ penalty];  backward(inputs=actor); fused Adam (actor)
    theta_targ <- lerp(theta_targ, theta, tau)            # foreach
"""

from __future__ import annotations

import functools
import math
import operator

import torch
from torch import nn
from torch.nn import functional as F
from torch.optim import optimizer as _optim

from hrl_edu.nets import td_target

# -------------------------------------------------------------------------------------------------
# Attaching a fast learner to a readable update
# -------------------------------------------------------------------------------------------------


def fast_path(fast_cls):
    """Decorate a learner's readable ``update(self, batch)``: with ``self.config.fast_update`` the call runs
    ``fast_cls`` on the same batch instead (built once per learner, rebuilt when a network or optimiser was
    replaced); otherwise the readable code. The readable function stays the decorated one's ``__wrapped__``."""

    def attach(readable):
        @functools.wraps(readable)
        def update(self, batch):
            if not self.config.fast_update:
                return readable(self, batch)
            return fast_of(self, fast_cls)(batch)

        return update

    return attach


def fast_of(learner, fast_cls):
    """The learner's fast twin (built once, rebuilt when a network or optimiser was replaced): what
    :func:`fast_path` runs, and what a greedy ``act`` may use."""
    fast = learner.__dict__.get("_fast")
    if fast is None or not isinstance(fast, fast_cls) or not fast.current():
        fast = learner._fast = fast_cls(learner)
    return fast


# -------------------------------------------------------------------------------------------------
# Pieces shared by the fast learners
# -------------------------------------------------------------------------------------------------


def linear_layers(seq: nn.Module) -> list[tuple[torch.Tensor, torch.Tensor]] | None:
    """``[(weight, bias), ...]`` of an ``mlp`` (``Linear, ReLU, ..., Linear``), or None for any other shape."""
    if not isinstance(seq, nn.Sequential):
        return None
    mods = list(seq)
    if len(mods) % 2 != 1 or not all(isinstance(m, nn.Linear) and m.bias is not None for m in mods[::2]):
        return None
    if not all(type(m) is nn.ReLU and not m.inplace for m in mods[1::2]):
        return None
    return [(m.weight, m.bias) for m in mods[::2]]


def mlp_forward(layers: list[tuple[torch.Tensor, torch.Tensor]], x: torch.Tensor) -> torch.Tensor:
    """The ``mlp``'s forward without module dispatch: ``nn.Linear``'s ``F.linear``, then ReLU *in place* on its
    fresh output (no second tensor; the same values, and ReLU's backward reads its output either way)."""
    last = len(layers) - 1
    for i, (w, b) in enumerate(layers):
        x = F.linear(x, w, b)
        if i < last:
            x = torch.relu_(x)
    return x


def normalised(norm, obs: torch.Tensor, goal: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """:meth:`hrl_edu.nets.InputNorm.forward`, or the raw inputs without a normaliser."""
    if norm is None:
        return obs, goal
    c = norm.clip
    return (
        ((obs - norm.obs_shift) * norm.obs_scale).clamp(-c, c),
        ((goal - norm.goal_shift) * norm.goal_scale).clamp(-c, c),
    )


class FastCritic:
    """:class:`hrl_edu.nets.Critic`'s forward on pre-normalised inputs (its ``norm`` is applied by the caller)."""

    def __init__(self, critic):
        self.layers = linear_layers(critic.net)
        self.q_bound, self.q_slack, self.offset = critic.q_bound, critic.q_slack, critic.offset

    def __call__(self, obs_n: torch.Tensor, action: torch.Tensor, goal_n: torch.Tensor) -> torch.Tensor:
        x = mlp_forward(self.layers, torch.cat([obs_n, action, goal_n], dim=-1)).squeeze(-1)
        if self.q_bound is None:
            return x
        x = x + self.offset
        s, H = self.q_slack, self.q_bound
        if s == 0.0:
            return -H * torch.sigmoid(x)
        return s * H - (1 + 2 * s) * H * torch.sigmoid(x)


class FusedAdamStep:
    """``opt.step()`` for a single-group ``Adam(fused=True)``: the same ``torch._fused_adam_`` call, less Python.

    Reads the optimiser's state at every step (``load_state_dict`` replaces those tensors). Any other
    optimiser, a first step (no state yet) or a parameter without a gradient goes through ``opt.step()``.
    """

    def __init__(self, opt: torch.optim.Optimizer):
        self.opt = opt
        g = opt.param_groups[0] if len(opt.param_groups) == 1 else None
        self.ok = (
            type(opt) is torch.optim.Adam
            and g is not None
            and g["fused"]
            and not (g["amsgrad"] or g["capturable"] or g["differentiable"] or g.get("decoupled_weight_decay"))
        )
        self.params = list(g["params"]) if g is not None else []

    def __call__(self) -> None:
        opt = self.opt
        # step hooks (the optimiser's own or global ones) and added groups need Optimizer.step's machinery
        if (not self.ok or len(opt.param_groups) != 1 or opt._optimizer_step_pre_hooks
                or opt._optimizer_step_post_hooks or _optim._global_optimizer_pre_hooks
                or _optim._global_optimizer_post_hooks):
            opt.step()
            return
        states = [opt.state.get(p) for p in self.params]
        grads = [p.grad for p in self.params]
        if any(not s for s in states) or any(gr is None for gr in grads):
            opt.step()
            return
        g = opt.param_groups[0]
        beta1, beta2 = g["betas"]
        steps = [s["step"] for s in states]
        torch._foreach_add_(steps, 1)
        torch._fused_adam_(
            self.params,
            grads,
            [s["exp_avg"] for s in states],
            [s["exp_avg_sq"] for s in states],
            [],
            steps,
            amsgrad=False,
            lr=g["lr"],
            beta1=float(beta1),
            beta2=float(beta2),
            weight_decay=g["weight_decay"],
            eps=g["eps"],
            maximize=g["maximize"],
            grad_scale=None,
            found_inf=None,
        )


def zero_grads(params: list[torch.Tensor]) -> None:
    """``zero_grad(set_to_none=True)`` for a cached parameter list."""
    for p in params:
        p.grad = None


class Polyak:
    """:func:`hrl_edu.nets.polyak_update` with foreach kernels: lerp the parameters, copy the buffers."""

    def __init__(self, target: nn.Module, source: nn.Module):
        self.t_params, self.s_params = list(target.parameters()), list(source.parameters())
        pairs = [(bt, b) for bt, b in zip(target.buffers(), source.buffers(), strict=True) if bt is not b]
        self.t_bufs, self.s_bufs = [bt for bt, _ in pairs], [b for _, b in pairs]

    @torch.no_grad()
    def __call__(self, tau: float) -> None:
        torch._foreach_lerp_(self.t_params, self.s_params, tau)
        if self.t_bufs:
            torch._foreach_copy_(self.t_bufs, self.s_bufs)


def checked_layers(net: nn.Module, name: str) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """:func:`linear_layers`, or a ``ValueError`` naming the network that is not the learner's own ``mlp``."""
    layers = linear_layers(net)
    if layers is None:
        raise ValueError(
            f"fast_update needs {name} to be the learner's own mlp (Linear/ReLU layers); got {net!r}. "
            "Set fast_update=False to train a replaced network with the readable update."
        )
    return layers


class _Fast:
    """What a fast learner caches from its learner; :meth:`current` says whether the cache still applies."""

    #: the learner attributes the cache was built from (a replaced network or optimiser rebuilds it)
    ATTRS: tuple[str, ...] = ()

    def _remember(self, learner) -> None:
        self.l = learner
        self._get = operator.attrgetter(*self.ATTRS)
        self._refs = self._get(learner)

    def current(self) -> bool:
        return all(a is b for a, b in zip(self._get(self.l), self._refs, strict=True))

    def __call__(self, batch) -> dict[str, float]:
        """One update on a raw batch: the learner's own checks and tensors (``_batch``), then :meth:`update`."""
        return self.update(self.l._batch(batch))


# -------------------------------------------------------------------------------------------------
# DDPG
# -------------------------------------------------------------------------------------------------


class FastDDPG(_Fast):
    """:meth:`hrl_edu.ddpg.DDPG.update` (every option) with the overhead removed (module docstring)."""

    ATTRS = ("actor", "critic", "actor_target", "critic_target", "actor.net", "critic.net", "actor_target.net",
             "critic_target.net", "actor_opt", "critic_opt", "norm", "config")

    def __init__(self, learner):
        self._remember(learner)
        self.actor_layers = checked_layers(learner.actor.net, "actor.net")
        checked_layers(learner.critic.net, "critic.net")
        self.critic_fn = FastCritic(learner.critic)
        self.actor_t_layers = checked_layers(learner.actor_target.net, "actor_target.net")
        checked_layers(learner.critic_target.net, "critic_target.net")
        self.critic_t_fn = FastCritic(learner.critic_target)
        self.actor_params = list(learner.actor.parameters())
        self.critic_params = list(learner.critic.parameters())
        self.critic_step, self.actor_step = FusedAdamStep(learner.critic_opt), FusedAdamStep(learner.actor_opt)
        if learner.config.use_target_networks:
            self.polyak_c = Polyak(learner.critic_target, learner.critic)
            self.polyak_a = Polyak(learner.actor_target, learner.actor)

    def greedy(self, obs, goal):
        """``pi(s, g)`` of :class:`hrl_edu.nets.DeterministicActor` for float32 arrays ``(B, obs_dim)``,
        ``(B, goal_dim)``: its operations in its order on the cached layers (no module dispatch), as numpy."""
        actor = self.l.actor
        with torch.no_grad():
            obs_n, goal_n = normalised(actor.norm, torch.from_numpy(obs), torch.from_numpy(goal))
            u = mlp_forward(self.actor_layers, torch.cat([obs_n, goal_n], dim=-1))
            return (torch.tanh(u) * actor.half_range + actor.mid).numpy()

    def update(self, b: dict[str, torch.Tensor]) -> dict[str, float]:
        """One update on a batch of tensors (``batch_tensors``' output); the readable ``update``'s stats."""
        lrn, cfg = self.l, self.l.config
        obs, goal, action = b["obs"], b["goal"], b["action"]
        if lrn.norm is not None:
            lrn.norm.update(obs, goal)
        actor, actor_t = lrn.actor, lrn.actor_target

        # 1. TD target, no gradient (the target actor and critic normalise with their own statistics).
        with torch.no_grad():
            nobs_a, goal_a = normalised(actor_t.norm, b["next_obs"], goal)
            u_next = mlp_forward(self.actor_t_layers, torch.cat([nobs_a, goal_a], dim=-1))
            next_action = torch.tanh(u_next) * actor_t.half_range + actor_t.mid
            if lrn.critic_target.norm is actor_t.norm:
                nobs_c, goal_c = nobs_a, goal_a
            else:
                nobs_c, goal_c = normalised(lrn.critic_target.norm, b["next_obs"], goal)
            q_next = self.critic_t_fn(nobs_c, next_action, goal_c)
            y = td_target(b["reward"], b["terminated"], q_next, cfg.gamma, lrn.target_clip)

        # 2. Critic step. Actor and critic share one normaliser: normalise obs, goal once.
        obs_n, goal_n = normalised(lrn.critic.norm, obs, goal)
        q = self.critic_fn(obs_n, action, goal_n)
        critic_loss = ((q - y) ** 2).mean()
        zero_grads(self.critic_params)
        critic_loss.backward()
        self.critic_step()

        # 3. Actor step: gradients into the actor's parameters only (no critic weight gradients).
        if actor.norm is not lrn.critic.norm:
            obs_n, goal_n = normalised(actor.norm, obs, goal)
        u = mlp_forward(self.actor_layers, torch.cat([obs_n, goal_n], dim=-1))
        pi = torch.tanh(u) * actor.half_range + actor.mid
        if actor.norm is not lrn.critic.norm:
            obs_n, goal_n = normalised(lrn.critic.norm, obs, goal)
        actor_loss = -self.critic_fn(obs_n, pi, goal_n).mean()
        if cfg.action_l2 > 0:
            penalised = torch.tanh(u) if cfg.action_penalty == "action" else u
            actor_loss = actor_loss + cfg.action_l2 * (penalised**2).mean()
        zero_grads(self.actor_params)
        actor_loss.backward(inputs=self.actor_params)
        self.actor_step()

        # 4. Target networks.
        if cfg.use_target_networks:
            self.polyak_c(cfg.tau)
            self.polyak_a(cfg.tau)

        c, a, m = torch.stack([critic_loss.detach(), actor_loss.detach(), q.detach().mean()]).tolist()
        return {"critic_loss": c, "actor_loss": a, "q_mean": m}


# -------------------------------------------------------------------------------------------------
# SAC
# -------------------------------------------------------------------------------------------------


def gaussian_sample(actor, layers, obs_n, goal_n, generator):
    """:class:`hrl_edu.nets.SquashedGaussianActor`'s ``forward`` (sampled, with log-prob) on normalised inputs."""
    mean, log_std = mlp_forward(layers, torch.cat([obs_n, goal_n], dim=-1)).chunk(2, dim=-1)
    log_std = log_std.clamp(actor.log_std_min, actor.log_std_max)
    std = log_std.exp()
    eps = torch.randn(mean.shape, generator=generator, device=mean.device, dtype=mean.dtype)
    u = mean + std * eps
    action = torch.tanh(u) * actor.half_range + actor.mid
    log_prob = (-0.5 * ((u - mean) / std) ** 2 - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
    log_prob = log_prob - (2 * (math.log(2) - u - nn.functional.softplus(-2 * u))).sum(-1)
    return action, log_prob


class FastSAC(_Fast):
    """:meth:`hrl_edu.sac.SAC.update` (every option) with the overhead removed (module docstring)."""

    ATTRS = ("actor", "q1", "q2", "q1_target", "q2_target", "critics", "critics_target", "actor.net", "q1.net",
             "q2.net", "q1_target.net", "q2_target.net", "log_alpha", "actor_opt", "critic_opt", "alpha_opt", "norm",
             "config")

    def __init__(self, learner):
        self._remember(learner)
        for name in ("actor", "q1", "q2", "q1_target", "q2_target"):
            checked_layers(getattr(learner, name).net, f"{name}.net")
        self.actor_layers = linear_layers(learner.actor.net)
        self.q1, self.q2 = FastCritic(learner.q1), FastCritic(learner.q2)
        self.q1_t, self.q2_t = FastCritic(learner.q1_target), FastCritic(learner.q2_target)
        self.actor_params = list(learner.actor.parameters())
        self.critic_params = list(learner.critics.parameters())
        self.critic_step = FusedAdamStep(learner.critic_opt)
        self.actor_step, self.alpha_step = FusedAdamStep(learner.actor_opt), FusedAdamStep(learner.alpha_opt)
        self.polyak = Polyak(learner.critics_target, learner.critics)

    def update(self, b: dict[str, torch.Tensor]) -> dict[str, float]:
        lrn, cfg = self.l, self.l.config
        obs, goal, next_obs = b["obs"], b["goal"], b["next_obs"]
        if lrn.norm is not None:
            lrn.norm.update(obs, goal)
        alpha = lrn.log_alpha.exp().detach()
        actor = lrn.actor
        shared = lrn.q1.norm is actor.norm and lrn.q2.norm is actor.norm

        # 1. Soft TD target (the online actor at s', the target critics' own normaliser).
        with torch.no_grad():
            nobs_n, goal_a = normalised(actor.norm, next_obs, goal)
            next_action, next_log_prob = gaussian_sample(actor, self.actor_layers, nobs_n, goal_a, lrn.torch_rng)
            t1, t2 = lrn.q1_target, lrn.q2_target
            nobs_1, goal_1 = normalised(t1.norm, next_obs, goal)
            if t2.norm is t1.norm:
                nobs_2, goal_2 = nobs_1, goal_1
            else:
                nobs_2, goal_2 = normalised(t2.norm, next_obs, goal)
            q_next = torch.min(self.q1_t(nobs_1, next_action, goal_1), self.q2_t(nobs_2, next_action, goal_2))
            y = td_target(b["reward"], b["terminated"], q_next - alpha * next_log_prob, cfg.gamma, lrn.target_clip)

        # 2. Both critics regress onto the same target.
        obs_n, goal_n = normalised(actor.norm, obs, goal)
        obs_1, goal_1 = (obs_n, goal_n) if shared else normalised(lrn.q1.norm, obs, goal)
        obs_2, goal_2 = (obs_n, goal_n) if shared else normalised(lrn.q2.norm, obs, goal)
        q1, q2 = self.q1(obs_1, b["action"], goal_1), self.q2(obs_2, b["action"], goal_2)
        critic_loss = ((q1 - y) ** 2).mean() + ((q2 - y) ** 2).mean()
        zero_grads(self.critic_params)
        critic_loss.backward()
        self.critic_step()

        # 3 + 4. Actor and temperature in one backward: the actor loss uses a detached alpha and the
        #        temperature loss a detached log-prob, so each gradient is the one its own backward gives.
        action, log_prob = gaussian_sample(actor, self.actor_layers, obs_n, goal_n, lrn.torch_rng)
        q_pi = torch.min(self.q1(obs_1, action, goal_1), self.q2(obs_2, action, goal_2))
        actor_loss = (alpha * log_prob - q_pi).mean()
        alpha_loss = -(lrn.log_alpha * (log_prob.detach() + lrn.target_entropy)).mean()
        zero_grads(self.actor_params)
        if cfg.autotune:
            lrn.log_alpha.grad = None
            (actor_loss + alpha_loss).backward(inputs=[*self.actor_params, lrn.log_alpha])
        else:
            actor_loss.backward(inputs=self.actor_params)
        self.actor_step()
        if cfg.autotune:
            self.alpha_step()

        # 5. Target critics.
        self.polyak(cfg.tau)

        vals = torch.stack(
            [critic_loss.detach(), actor_loss.detach(), alpha_loss.detach(), alpha, -log_prob.detach().mean(),
             q1.detach().mean()]
        ).tolist()
        return dict(zip(("critic_loss", "actor_loss", "alpha_loss", "alpha", "entropy", "q_mean"), vals, strict=True))


class FastDiscreteSAC(_Fast):
    """:meth:`hrl_edu.sac.DiscreteSAC.update` with the overhead removed (module docstring)."""

    ATTRS = ("policy", "q1", "q2", "q1_target", "q2_target", "critics", "critics_target", "q1.net", "q2.net",
             "q1_target.net", "q2_target.net", "log_alpha", "policy_opt", "critic_opt", "alpha_opt", "config")

    def __init__(self, learner):
        self._remember(learner)
        self.pi_layers = checked_layers(learner.policy, "policy")
        for name in ("q1", "q2", "q1_target", "q2_target"):
            checked_layers(getattr(learner, name).net, f"{name}.net")
        self.q1, self.q2 = linear_layers(learner.q1.net), linear_layers(learner.q2.net)
        self.q1_t, self.q2_t = linear_layers(learner.q1_target.net), linear_layers(learner.q2_target.net)
        self.policy_params = list(learner.policy.parameters())
        self.critic_params = list(learner.critics.parameters())
        self.critic_step = FusedAdamStep(learner.critic_opt)
        self.policy_step, self.alpha_step = FusedAdamStep(learner.policy_opt), FusedAdamStep(learner.alpha_opt)
        self.polyak = Polyak(learner.critics_target, learner.critics)

    def __call__(self, batch) -> dict[str, float]:
        return self.update(*self.l._batch(batch))

    def update(self, b: dict[str, torch.Tensor], action: torch.Tensor, discount) -> dict[str, float]:
        lrn, cfg = self.l, self.l.config
        obs, next_obs = b["obs"], b["next_obs"]
        alpha = lrn.log_alpha.exp().detach()

        with torch.no_grad():
            next_log_pi = mlp_forward(self.pi_layers, next_obs).log_softmax(-1)
            q_next = torch.min(mlp_forward(self.q1_t, next_obs), mlp_forward(self.q2_t, next_obs))
            v_next = (next_log_pi.exp() * (q_next - alpha * next_log_pi)).sum(-1)
            y = td_target(b["reward"], b["terminated"], v_next, discount)

        q1 = mlp_forward(self.q1, obs).gather(1, action[:, None]).squeeze(1)
        q2 = mlp_forward(self.q2, obs).gather(1, action[:, None]).squeeze(1)
        critic_loss = ((q1 - y) ** 2).mean() + ((q2 - y) ** 2).mean()
        zero_grads(self.critic_params)
        critic_loss.backward()
        self.critic_step()

        with torch.no_grad():
            q_pi = torch.min(mlp_forward(self.q1, obs), mlp_forward(self.q2, obs))
        log_pi = mlp_forward(self.pi_layers, obs).log_softmax(-1)
        pi = log_pi.exp()
        policy_loss = (pi * (alpha * log_pi - q_pi)).sum(-1).mean()
        entropy = -(pi * log_pi).sum(-1).detach()
        alpha_loss = (lrn.log_alpha * (entropy - lrn.target_entropy)).mean()
        zero_grads(self.policy_params)
        if cfg.autotune:  # one backward for both (alpha detached in one loss, the entropy in the other)
            lrn.log_alpha.grad = None
            (policy_loss + alpha_loss).backward(inputs=[*self.policy_params, lrn.log_alpha])
        else:
            policy_loss.backward(inputs=self.policy_params)
        self.policy_step()
        if cfg.autotune:
            self.alpha_step()

        self.polyak(cfg.tau)

        vals = torch.stack(
            [critic_loss.detach(), policy_loss.detach(), alpha_loss.detach(), alpha, entropy.mean(), q1.detach().mean()]
        ).tolist()
        return dict(zip(("critic_loss", "actor_loss", "alpha_loss", "alpha", "entropy", "q_mean"), vals, strict=True))
