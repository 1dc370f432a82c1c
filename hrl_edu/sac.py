r"""Soft Actor-Critic: continuous (Haarnoja et al., 2018) and discrete (Christodoulou, 2019).

SAC maximises reward plus entropy, ``sum_t gamma^t (r_t + alpha * H(pi(.|s_t)))``. The
temperature ``alpha`` trades the two off and is tuned automatically to hold the policy's
entropy near a target.

Continuous SAC (:class:`SAC`), key equations
--------------------------------------------
Twin critics ``Q_1, Q_2`` regress onto a soft TD target built from their target copies::

    a' ~ pi(.|s', g)
    y  = r + gamma * (1 - terminated) * ( min_j Q_targ_j(s', a', g) - alpha * log pi(a'|s', g) )
    L_Q = mean_B [ (Q_1(s, a, g) - y)^2 + (Q_2(s, a, g) - y)^2 ]

The actor (reparameterised: ``a~ = tanh(mean + std * eps)``, see
:class:`hrl_edu.nets.SquashedGaussianActor`) minimises::

    L_pi = mean_B [ alpha * log pi(a~|s, g) - min_j Q_j(s, a~, g) ]

The temperature, learned **in log space** (alpha = exp(log_alpha) stays positive without
constraints), minimises::

    L_alpha = -mean_B [ log_alpha * (log pi(a~|s, g) + target_entropy) ]      (log pi detached)

so alpha falls when the entropy ``-log pi`` is above ``target_entropy`` and rises when below.
Default target: ``-|A|`` (one nat below zero per action dimension, in the normalised (-1, 1) units).

Pseudocode of one :meth:`SAC.update`: (1) target ``y`` without gradient; (2) Adam step on
``L_Q`` for both critics; (3) Adam step on ``L_pi`` with the critics frozen; (4) Adam step on
``L_alpha``; (5) Polyak-average the target critics (``tau``).

Discrete SAC (:class:`DiscreteSAC`), for choosing among N options
-----------------------------------------------------------------
With N actions the expectations over the policy are exact sums, no sampling needed::

    pi(.|s)   = softmax(logits(s))
    V(s)      = sum_a pi(a|s) * ( min_j Q_targ_j(s, a) - alpha * log pi(a|s) )
    y         = r + discount * (1 - terminated) * V(s')
    L_Q       = mean_B [ (Q_1(s, a) - y)^2 + (Q_2(s, a) - y)^2 ]
    L_pi      = mean_B sum_a pi(a|s) * ( alpha * log pi(a|s) - min_j Q_j(s, a) )
    L_alpha   = mean_B [ log_alpha * (H(pi(.|s)) - target_entropy) ],   H = -sum_a pi log pi

``discount`` is ``gamma`` unless the batch carries a per-sample ``discount``: an option
that ran for k primitive steps discounts its bootstrap by ``gamma^k`` (semi-MDP Q-learning).

Target entropy. Christodoulou uses ``0.98 * log N``, 98% of the maximum entropy (uniform
policy): alpha then keeps growing and the policy stays near uniform, a known failure. We use
``target_entropy_scale * log N`` with scale 0.6: with N = 2 that allows ``pi ~ (0.85, 0.15)``.

TRAP, terminated vs truncated (both learners): only a real end of the task stops the
bootstrap. A time-limit cut must be stored with ``terminated = 0``.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from hrl_edu.fast_update import FastDiscreteSAC, FastSAC, fast_path
from hrl_edu.nets import (
    FINAL_INIT,
    Critic,
    DiscreteCritic,
    InputNorm,
    SquashedGaussianActor,
    adam,
    batch_tensors,
    check_bounds,
    mlp,
    obs_goal_arrays,
    polyak_update,
    reinit_last,
    td_target,
)


@dataclass
class SACConfig:
    """Hyperparameters of :class:`SAC` (widths and rates as in Scilab-RL's SAC+HER, gamma as in HER)."""

    hidden: tuple[int, ...] = (256, 256, 256)
    """Hidden layer widths of the actor and of each critic. The field's default is Scilab-RL's; flat ``sac-her`` /
    ``sac`` and HSAC's sub-controllers use 64,64 (:data:`hrl_edu.flat.FLAT_SAC`: faster in wall time; the A/B is experiment
    ``sac_her_defaults``)."""
    lr: float = 1e-3
    """Adam learning rate of the actor, the critics and log_alpha."""
    gamma: float = 0.95
    """Discount factor."""
    tau: float = 0.005
    """Polyak step of the target critics."""
    alpha_init: float = 1.0
    """Initial temperature (SB3's and CleanRL's autotune start from 1.0). With ``autotune=False``
    it is the fixed temperature; Spinning Up uses 0.2."""
    autotune: bool = True
    """Learn alpha so that the policy's entropy tracks ``target_entropy``."""
    target_entropy: float | None = None
    """Entropy target in nats, in normalised action units; ``None`` means ``-act_dim``."""
    q_bound: float | None = None
    """``H`` for HAC's bounded critics ``Q in [-H, 0]``; ``None`` for unbounded critics. Note the
    soft target ``Q - alpha log pi`` can exceed 0 while the entropy is large."""
    q_init: float = -0.067
    """Initial output of the bounded critics. Ignored when ``q_bound`` is None."""
    clip_target: bool = False
    """Clip the soft TD target to ``[-q_bound, 0]``. Needs ``q_bound``."""
    normalise_inputs: bool = False
    """Normalise obs and goal by running mean/std, clipped to +-``norm_clip`` (:class:`hrl_edu.nets.InputNorm`)."""
    norm_clip: float = 5.0
    """Clip of the normalised inputs (baselines' HER: 5)."""
    q_slack: float = 0.0
    """Widen bounded critics to [-(1+s)H, sH] (:class:`hrl_edu.nets.Critic`); 0 = [-H, 0]."""
    log_std_min: float = -20.0
    """Lower clamp of the policy's log std (Spinning Up)."""
    log_std_max: float = 2.0
    """Upper clamp of the policy's log std (Spinning Up)."""
    final_init: float | None = FINAL_INIT
    """Last layers of the actor and critics start at U(-final_init, final_init); ``None`` keeps PyTorch's
    default for a Linear layer, U(+-1/sqrt(fan_in)) (SB3's init). The field's default is the DDPG paper's small
    init, which the bounded critics of HAC's levels start from; flat ``sac-her`` / ``sac`` and HSAC's
    sub-controllers use ``None`` (:data:`hrl_edu.flat.FLAT_SAC`; the A/B is experiment ``sac_her_defaults``)."""
    fast_update: bool = True
    """Run :class:`hrl_edu.fast_update.FastSAC`: the readable :meth:`SAC.update`'s operations, in its order,
    without the per-operation overhead around them (module calls, ``requires_grad_`` toggles, the optimiser's
    Python; actor and temperature share one backward). The same losses and parameters (tested); False runs the
    readable code line by line."""

    def __post_init__(self):
        self.hidden = tuple(self.hidden)
        if not 0.0 <= self.gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1]; got {self.gamma}")
        if not 0.0 < self.tau <= 1.0:
            raise ValueError(f"tau must be in (0, 1]; got {self.tau}")
        if self.alpha_init <= 0:
            raise ValueError(f"alpha_init must be > 0; got {self.alpha_init}")
        if self.clip_target and self.q_bound is None:
            raise ValueError("clip_target=True needs q_bound (the target is clipped to [-q_bound, 0])")
        if self.final_init is not None and not self.final_init > 0:
            raise ValueError(f"final_init must be > 0 or None (PyTorch's default init); got {self.final_init}")


class SAC:
    """Goal-conditioned continuous SAC with twin critics, target critics and alpha tuning.

    Same interface as :class:`hrl_edu.ddpg.DDPG`: ``act(obs, goal, explore)``,
    ``update(batch)``, ``state_dict()``/``load_state_dict()``.
    """

    def __init__(
        self,
        obs_dim: int,
        goal_dim: int,
        action_low,
        action_high,
        config: SACConfig | None = None,
        seed: int = 0,
        device: str | torch.device = "cpu",
    ):
        self.config = cfg = config if config is not None else SACConfig()
        self.obs_dim, self.goal_dim = obs_dim, goal_dim
        self.low, self.high = check_bounds(action_low, action_high)
        self.act_dim = self.low.size
        self.device = torch.device(device)
        self.target_entropy = float(-self.act_dim if cfg.target_entropy is None else cfg.target_entropy)
        # The learner's own random stream: action sampling in act() and in update().
        self.torch_rng = torch.Generator(device=self.device)
        self.torch_rng.manual_seed(seed)

        with torch.random.fork_rng(devices=[]):  # deterministic init, caller's RNG untouched
            torch.manual_seed(seed)
            self.norm = InputNorm(obs_dim, goal_dim, cfg.norm_clip) if cfg.normalise_inputs else None
            self.actor = SquashedGaussianActor(
                obs_dim, goal_dim, self.low, self.high, cfg.hidden, cfg.log_std_min, cfg.log_std_max, self.norm
            )
            critic_args = (obs_dim, goal_dim, self.act_dim, cfg.hidden, cfg.q_bound, cfg.q_init, cfg.q_slack, self.norm)
            self.q1 = Critic(*critic_args)
            self.q2 = Critic(*critic_args)
            if cfg.final_init != FINAL_INIT:  # drawn after the default init, so the default's weights do not move
                for net in (self.actor, self.q1, self.q2):
                    reinit_last(net.net[-1], cfg.final_init)
        self.actor.to(self.device)
        self.critics = nn.ModuleList([self.q1, self.q2]).to(self.device)
        self.critics_target = copy.deepcopy(self.critics).requires_grad_(False)
        self.q1_target, self.q2_target = self.critics_target
        self.log_alpha = torch.tensor(math.log(cfg.alpha_init), device=self.device, requires_grad=True)

        self.actor_opt = adam(self.actor.parameters(), cfg.lr, self.device)
        self.critic_opt = adam(self.critics.parameters(), cfg.lr, self.device)
        self.alpha_opt = adam([self.log_alpha], cfg.lr, self.device)
        self.target_clip = (-cfg.q_bound, 0.0) if cfg.clip_target else None

    @property
    def alpha(self) -> float:
        return self.log_alpha.exp().item()

    def act(self, obs, goal, explore: bool) -> np.ndarray:
        """Action(s) for ``(obs_dim,)`` or ``(B, obs_dim)``: a sample from pi when ``explore``, else ``tanh(mean)``."""
        obs, goal, single = obs_goal_arrays(obs, goal, self.obs_dim, self.goal_dim)
        with torch.no_grad():
            action, _ = self.actor(
                torch.from_numpy(obs).to(self.device),
                torch.from_numpy(goal).to(self.device),
                deterministic=not explore,
                generator=self.torch_rng,
                with_log_prob=False,
            )
        action = np.clip(action.cpu().numpy(), self.low, self.high)
        return action[0] if single else action

    @fast_path(FastSAC)  # with config.fast_update, the same steps with less overhead (tested equal to this code)
    def update(self, batch) -> dict[str, float]:
        """One step each on the critics, the actor and alpha, then the Polyak step."""
        cfg = self.config
        b = batch_tensors(
            batch,
            {
                "obs": (self.obs_dim,),
                "goal": (self.goal_dim,),
                "action": (self.act_dim,),
                "reward": (),
                "next_obs": (self.obs_dim,),
                "terminated": (),
            },
            self.device,
        )
        obs, goal, next_obs = b["obs"], b["goal"], b["next_obs"]
        if self.norm is not None:
            self.norm.update(obs, goal)
        alpha = self.log_alpha.exp().detach()

        # 1. Soft TD target: a fresh action from the *current* policy at s', the min of the
        #    target critics (fights over-estimation), and the entropy bonus -alpha log pi.
        with torch.no_grad():
            next_action, next_log_prob = self.actor(next_obs, goal, generator=self.torch_rng)
            q_next = torch.min(
                self.q1_target(next_obs, next_action, goal), self.q2_target(next_obs, next_action, goal)
            )
            y = td_target(
                b["reward"], b["terminated"], q_next - alpha * next_log_prob, cfg.gamma, self.target_clip
            )

        # 2. Both critics regress onto the same target.
        q1, q2 = self.q1(obs, b["action"], goal), self.q2(obs, b["action"], goal)
        critic_loss = ((q1 - y) ** 2).mean() + ((q2 - y) ** 2).mean()
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        # 3. Actor, through the reparameterised sample; critics frozen for this backward pass.
        self.critics.requires_grad_(False)
        action, log_prob = self.actor(obs, goal, generator=self.torch_rng)
        q_pi = torch.min(self.q1(obs, action, goal), self.q2(obs, action, goal))
        actor_loss = (alpha * log_prob - q_pi).mean()
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_opt.step()
        self.critics.requires_grad_(True)

        # 4. Temperature, in log space. log_prob is detached: this loss must move only alpha.
        alpha_loss = -(self.log_alpha * (log_prob.detach() + self.target_entropy)).mean()
        if cfg.autotune:
            self.alpha_opt.zero_grad(set_to_none=True)
            alpha_loss.backward()
            self.alpha_opt.step()

        # 5. Target critics follow slowly (the actor has no target copy in SAC).
        polyak_update(self.critics_target, self.critics, cfg.tau)

        return {
            "critic_loss": critic_loss.item(),
            "actor_loss": actor_loss.item(),
            "alpha_loss": alpha_loss.item(),
            "alpha": alpha.item(),
            "entropy": -log_prob.mean().item(),
            "q_mean": q1.mean().item(),
        }

    def _batch(self, batch) -> dict[str, torch.Tensor]:
        """The batch as checked float32 tensors (what :meth:`update` builds first)."""
        shapes = {"obs": (self.obs_dim,), "goal": (self.goal_dim,), "action": (self.act_dim,), "reward": (),
                  "next_obs": (self.obs_dim,), "terminated": ()}
        return batch_tensors(batch, shapes, self.device)

    def state_dict(self) -> dict:
        """A snapshot (deep copy) of nets, log_alpha, optimisers and the random generator."""
        return copy.deepcopy(
            {
                "actor": self.actor.state_dict(),
                "critics": self.critics.state_dict(),
                "critics_target": self.critics_target.state_dict(),
                "log_alpha": self.log_alpha.detach(),
                "actor_opt": self.actor_opt.state_dict(),
                "critic_opt": self.critic_opt.state_dict(),
                "alpha_opt": self.alpha_opt.state_dict(),
                "torch_rng": self.torch_rng.get_state(),
                "config": dataclasses.asdict(self.config),
            }
        )

    def load_state_dict(self, state: dict) -> None:
        """Restore a :meth:`state_dict` snapshot (same shapes and config)."""
        self.actor.load_state_dict(state["actor"])
        self.critics.load_state_dict(state["critics"])
        self.critics_target.load_state_dict(state["critics_target"])
        with torch.no_grad():
            self.log_alpha.copy_(state["log_alpha"])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.alpha_opt.load_state_dict(state["alpha_opt"])
        self.torch_rng.set_state(state["torch_rng"])


@dataclass
class DiscreteSACConfig:
    """Hyperparameters of :class:`DiscreteSAC` (Christodoulou 2019, except the entropy target)."""

    hidden: tuple[int, ...] = (256, 256)
    """Hidden layer widths of the policy and of each critic."""
    lr: float = 1e-3
    """Adam learning rate of the policy, the critics and log_alpha (Christodoulou: 3e-4)."""
    gamma: float = 0.99
    """Discount per primitive step; used when the batch has no ``discount`` key."""
    tau: float = 0.005
    """Polyak step of the target critics."""
    alpha_init: float = 1.0
    """Initial temperature (fixed temperature when ``autotune=False``)."""
    autotune: bool = True
    """Learn alpha so that the policy's entropy tracks the target."""
    target_entropy_scale: float = 0.6
    """Target entropy = ``target_entropy_scale * log(n_actions)``, a fraction of the uniform
    policy's entropy. Christodoulou's 0.98 keeps the policy near uniform; 0.6 lets it commit."""
    fast_update: bool = True
    """Run :class:`hrl_edu.fast_update.FastDiscreteSAC`: the readable :meth:`DiscreteSAC.update`'s operations
    without their per-operation overhead. The same losses and parameters (tested); False runs the readable code."""

    def __post_init__(self):
        self.hidden = tuple(self.hidden)
        if not 0.0 <= self.gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1]; got {self.gamma}")
        if not 0.0 < self.tau <= 1.0:
            raise ValueError(f"tau must be in (0, 1]; got {self.tau}")
        if self.alpha_init <= 0:
            raise ValueError(f"alpha_init must be > 0; got {self.alpha_init}")
        if not 0.0 <= self.target_entropy_scale < 1.0:
            raise ValueError(f"target_entropy_scale must be in [0, 1); got {self.target_entropy_scale}")


class DiscreteSAC:
    """SAC over ``n_actions`` discrete actions (e.g. options): a softmax policy and twin Q heads.

    ``act(obs, explore)`` returns an ``int`` for one observation, an int64 array for a batch.
    ``update(batch)`` needs ``obs, action (B,) ints, reward, next_obs, terminated`` and an
    optional per-sample ``discount`` (``gamma^k`` for an option that lasted k steps).
    """

    def __init__(
        self,
        obs_dim: int,
        n_actions: int,
        config: DiscreteSACConfig | None = None,
        seed: int = 0,
        device: str | torch.device = "cpu",
    ):
        if n_actions < 2:
            raise ValueError(f"n_actions must be >= 2; got {n_actions}")
        self.config = cfg = config if config is not None else DiscreteSACConfig()
        self.obs_dim, self.n_actions = obs_dim, n_actions
        self.device = torch.device(device)
        self.target_entropy = cfg.target_entropy_scale * math.log(n_actions)
        self.torch_rng = torch.Generator(device=self.device)
        self.torch_rng.manual_seed(seed)

        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            self.policy = mlp(obs_dim, cfg.hidden, n_actions)  # logits
            self.critics = nn.ModuleList(
                [DiscreteCritic(obs_dim, 0, n_actions, cfg.hidden) for _ in range(2)]
            )
        self.policy.to(self.device)
        self.critics.to(self.device)
        self.critics_target = copy.deepcopy(self.critics).requires_grad_(False)
        self.q1, self.q2 = self.critics
        self.q1_target, self.q2_target = self.critics_target
        self.log_alpha = torch.tensor(math.log(cfg.alpha_init), device=self.device, requires_grad=True)

        self.policy_opt = adam(self.policy.parameters(), cfg.lr, self.device)
        self.critic_opt = adam(self.critics.parameters(), cfg.lr, self.device)
        self.alpha_opt = adam([self.log_alpha], cfg.lr, self.device)

    @property
    def alpha(self) -> float:
        return self.log_alpha.exp().item()

    def act(self, obs, explore: bool):
        """Sample from ``pi(.|s)`` when ``explore``, else ``argmax_a pi(a|s)``."""
        obs, _, single = obs_goal_arrays(obs, None, self.obs_dim, 0)
        with torch.no_grad():
            logits = self.policy(torch.from_numpy(obs).to(self.device))
            if explore:
                action = torch.multinomial(logits.softmax(-1), 1, generator=self.torch_rng).squeeze(-1)
            else:
                action = logits.argmax(-1)
        action = action.cpu().numpy()
        return int(action[0]) if single else action

    def _batch(self, batch) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor | float]:
        """The batch as checked float32 tensors, the options as int64 and the discount (what :meth:`update` reads)."""
        spec = {
            "obs": (self.obs_dim,),
            "action": (),
            "reward": (),
            "next_obs": (self.obs_dim,),
            "terminated": (),
        }
        if "discount" in batch:
            spec["discount"] = ()
        b = batch_tensors(batch, spec, self.device)
        action = b["action"].long()
        if action.min() < 0 or action.max() >= self.n_actions:
            raise ValueError(
                f"batch['action'] must hold ints in [0, {self.n_actions}); got {action.min().item()}..{action.max().item()}"
            )
        discount = b.get("discount", self.config.gamma)  # gamma^k for an option of k steps
        return b, action, discount

    @fast_path(FastDiscreteSAC)  # with config.fast_update, the same steps with less overhead (tested equal to this code)
    def update(self, batch) -> dict[str, float]:
        """One step each on the critics, the policy and alpha, then the Polyak step."""
        cfg = self.config
        b, action, discount = self._batch(batch)
        obs = b["obs"]
        alpha = self.log_alpha.exp().detach()

        # 1. Soft value of s' as an exact expectation over the N actions.
        with torch.no_grad():
            next_log_pi = self.policy(b["next_obs"]).log_softmax(-1)
            q_next = torch.min(self.q1_target(b["next_obs"]), self.q2_target(b["next_obs"]))  # (B, N)
            v_next = (next_log_pi.exp() * (q_next - alpha * next_log_pi)).sum(-1)
            y = td_target(b["reward"], b["terminated"], v_next, discount)

        # 2. Critics: only the Q of the action actually taken is regressed.
        q1 = self.q1(obs).gather(1, action[:, None]).squeeze(1)
        q2 = self.q2(obs).gather(1, action[:, None]).squeeze(1)
        critic_loss = ((q1 - y) ** 2).mean() + ((q2 - y) ** 2).mean()
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        # 3. Policy: the expectation is a sum, so no reparameterisation trick is needed.
        with torch.no_grad():
            q_pi = torch.min(self.q1(obs), self.q2(obs))
        log_pi = self.policy(obs).log_softmax(-1)
        pi = log_pi.exp()
        policy_loss = (pi * (alpha * log_pi - q_pi)).sum(-1).mean()
        self.policy_opt.zero_grad(set_to_none=True)
        policy_loss.backward()
        self.policy_opt.step()

        # 4. Temperature, in log space: falls when the entropy is above target, rises when below.
        entropy = -(pi * log_pi).sum(-1).detach()
        alpha_loss = (self.log_alpha * (entropy - self.target_entropy)).mean()
        if cfg.autotune:
            self.alpha_opt.zero_grad(set_to_none=True)
            alpha_loss.backward()
            self.alpha_opt.step()

        # 5. Target critics follow slowly.
        polyak_update(self.critics_target, self.critics, cfg.tau)

        return {
            "critic_loss": critic_loss.item(),
            "actor_loss": policy_loss.item(),
            "alpha_loss": alpha_loss.item(),
            "alpha": alpha.item(),
            "entropy": entropy.mean().item(),
            "q_mean": q1.mean().item(),
        }

    def state_dict(self) -> dict:
        """A snapshot (deep copy) of nets, log_alpha, optimisers and the random generator."""
        return copy.deepcopy(
            {
                "policy": self.policy.state_dict(),
                "critics": self.critics.state_dict(),
                "critics_target": self.critics_target.state_dict(),
                "log_alpha": self.log_alpha.detach(),
                "policy_opt": self.policy_opt.state_dict(),
                "critic_opt": self.critic_opt.state_dict(),
                "alpha_opt": self.alpha_opt.state_dict(),
                "torch_rng": self.torch_rng.get_state(),
                "config": dataclasses.asdict(self.config),
            }
        )

    def load_state_dict(self, state: dict) -> None:
        """Restore a :meth:`state_dict` snapshot (same shapes and config)."""
        self.policy.load_state_dict(state["policy"])
        self.critics.load_state_dict(state["critics"])
        self.critics_target.load_state_dict(state["critics_target"])
        with torch.no_grad():
            self.log_alpha.copy_(state["log_alpha"])
        self.policy_opt.load_state_dict(state["policy_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.alpha_opt.load_state_dict(state["alpha_opt"])
        self.torch_rng.set_state(state["torch_rng"])
