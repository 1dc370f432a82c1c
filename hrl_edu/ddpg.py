r"""DDPG for goal-conditioned tasks, as used at every level of HAC (Levy et al., 2019).

Deep Deterministic Policy Gradient (Lillicrap et al., 2016) learns a deterministic actor
``pi(s, g)`` and a critic ``Q(s, a, g)`` from replayed transitions ``(s, g, a, r, s', terminated)``.

Key equations
-------------
Critic, regression onto the one-step TD target (the next goal is the same goal ``g``)::

    y = r + gamma * (1 - terminated) * Q_targ(s', pi_targ(s', g), g)         (optionally clipped)
    L_Q = mean_B (Q(s, a, g) - y)^2

Actor, ascend the critic (with an optional L2 penalty on the normalised action ``tanh(u)``, or
on its pre-activation ``u``, where ``pi(s, g) = tanh(u) * half_range + mid``)::

    L_pi = -mean_B Q(s, pi(s, g), g) + action_l2 * mean_B |tanh(u)|^2        (or |u|^2)

Target networks, Polyak averaging after each update (when ``use_target_networks``)::

    theta_targ <- (1 - tau) * theta_targ + tau * theta

Exploration (HAC): with probability ``random_action_prob`` a uniform random action in the
box, otherwise ``pi(s, g) + N(0, (noise_std * half_range)^2)``, clipped to the box.

Pseudocode of one :meth:`DDPG.update`
-------------------------------------
1. ``y = td_target(r, terminated, Q_targ(s', pi_targ(s', g), g), gamma, clip)`` (no gradient)
2. one Adam step on ``L_Q``
3. one Adam step on ``L_pi`` (the critic's weights are frozen for this step)
4. Polyak-average the target networks

HAC's choices (see ``docs/reference.md`` section 2): 3x64 ReLU, Adam 1e-3, gamma 0.98, **no**
target networks, bounded critic ``Q in [-H, 0]`` with ``q_init = -0.067``, 0.3 random
actions and 0.2 noise. Levy also clips the target to [-H, 0] (``clip_target=True``); CHAC does not.

TRAP, terminated vs truncated: ``terminated`` must be 1 only when the MDP really ended
(goal reached, a subgoal-testing penalty). An episode cut by a time limit (*truncated*) must
still bootstrap from ``Q(s', ...)``, so the replay buffer stores ``terminated``, never
``terminated or truncated``.

Batch format: a dict of float32 arrays (numpy or torch) ``obs (B, obs_dim)``,
``goal (B, goal_dim)``, ``action (B, act_dim)``, ``reward (B,)``, ``next_obs (B, obs_dim)``,
``terminated (B,)``. ``goal`` may be left out when ``goal_dim == 0``.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import torch

from hrl_edu.fast_update import FastDDPG, fast_of, fast_path
from hrl_edu.nets import (
    Critic,
    DeterministicActor,
    InputNorm,
    adam,
    batch_tensors,
    check_bounds,
    obs_goal_arrays,
    polyak_update,
    td_target,
)

__all__ = ["DDPG", "DDPGConfig", "td_target"]  # td_target lives in hrl_edu.nets, shared with SAC


@dataclass
class DDPGConfig:
    """Hyperparameters of :class:`DDPG`. Defaults follow HAC's ant experiments, except target networks."""

    hidden: tuple[int, ...] = (64, 64, 64)
    """Hidden layer widths of both the actor and the critic (HAC: 3x64 ReLU)."""
    actor_lr: float = 1e-3
    """Adam learning rate of the actor."""
    critic_lr: float = 1e-3
    """Adam learning rate of the critic."""
    gamma: float = 0.98
    """Discount factor (HAC: 0.98 at every level)."""
    use_target_networks: bool = True
    """Bootstrap from slowly-moving copies of the nets. HAC turns them off (False): the
    bounded critic and short horizons keep the online nets stable enough."""
    tau: float = 0.05
    """Polyak step of the target networks (1 = copy every update). Unused without target networks."""
    noise_std: float = 0.2
    """Std of the Gaussian exploration noise, as a fraction of the action half-range."""
    random_action_prob: float = 0.3
    """When exploring, probability of a uniform random action instead of the noisy policy action."""
    q_bound: float | None = None
    """``H`` for HAC's bounded critic ``Q in [-H, 0]``; ``None`` for an unbounded critic."""
    q_init: float = -0.067
    """Initial output of the bounded critic (optimistic: just below 0). Ignored when ``q_bound`` is None."""
    clip_target: bool = False
    """Clip the TD target to ``[-q_bound, 0]`` (Levy's HAC does, CHAC does not). Needs ``q_bound``."""
    action_l2: float = 0.0
    """Weight of the L2 penalty in the actor loss (OpenAI baselines' HER: 1.0 on the normalised action).
    HAC's code has none (0), and nothing else keeps a deterministic actor off its bounds."""
    action_penalty: str = "action"
    """What ``action_l2`` penalises: "action" = the normalised action tanh(u) in [-1, 1] (baselines'
    HER); "preactivation" = u itself, before the tanh. TRAP: once |u| > 3 the tanh is flat, so a
    penalty on the action has no gradient left to pull a saturated actor back; one on u always has."""
    normalise_inputs: bool = False
    """Normalise obs and goal by running mean/std, clipped to +-``norm_clip`` (baselines' HER does;
    HAC's code does not). See :class:`hrl_edu.nets.InputNorm`."""
    norm_clip: float = 5.0
    """Clip of the normalised inputs (baselines' HER: 5)."""
    q_slack: float = 0.0
    """Widen the bounded critic to [-(1+s)H, sH] (:class:`hrl_edu.nets.Critic`), so the targets 0 and
    -H are reached at finite logits. 0 = HAC's [-H, 0]."""
    fast_update: bool = True
    """Run :class:`hrl_edu.fast_update.FastDDPG`: the readable :meth:`DDPG.update`'s operations, in its order,
    without the per-operation overhead around them (module calls, ``requires_grad_`` toggles, the optimiser's
    Python). The same losses and parameters (tested); False runs the readable code line by line."""
    fast_act: bool = True
    """:meth:`DDPG.act` computes ``pi(s, g)`` with :meth:`hrl_edu.fast_update.FastDDPG.greedy` (the actor's
    operations on its cached layers, no module dispatch; on CPU): the same actions bit for bit (tested).
    False runs the actor module."""

    def __post_init__(self):
        self.hidden = tuple(self.hidden)
        if not 0.0 <= self.gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1]; got {self.gamma}")
        if not 0.0 < self.tau <= 1.0:
            raise ValueError(f"tau must be in (0, 1]; got {self.tau}")
        if not 0.0 <= self.random_action_prob <= 1.0:
            raise ValueError(f"random_action_prob must be in [0, 1]; got {self.random_action_prob}")
        if self.clip_target and self.q_bound is None:
            raise ValueError("clip_target=True needs q_bound (the target is clipped to [-q_bound, 0])")
        if self.action_penalty not in ACTION_PENALTIES:
            raise ValueError(f"action_penalty must be one of {list(ACTION_PENALTIES)}; got {self.action_penalty!r}")
        for name in ("action_l2", "q_slack"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ValueError(f"{name} must be a finite number >= 0; got {getattr(self, name)!r}")
        if not (math.isfinite(self.norm_clip) and self.norm_clip > 0):
            raise ValueError(f"norm_clip must be a finite number > 0; got {self.norm_clip!r}")


#: what DDPGConfig.action_l2 may penalise
ACTION_PENALTIES = ("action", "preactivation")


class DDPG:
    """Goal-conditioned DDPG. See the module docstring for the equations.

    Parameters
    ----------
    obs_dim, goal_dim:
        Sizes of the observation and goal vectors (``goal_dim`` may be 0).
    action_low, action_high:
        The action box (finite, ``low < high``); the actor's tanh is scaled to it.
    config:
        A :class:`DDPGConfig`.
    seed:
        Seeds the network initialisation and the learner's own exploration generator.
    """

    def __init__(
        self,
        obs_dim: int,
        goal_dim: int,
        action_low,
        action_high,
        config: DDPGConfig | None = None,
        seed: int = 0,
        device: str | torch.device = "cpu",
    ):
        self.config = cfg = config if config is not None else DDPGConfig()
        self.obs_dim, self.goal_dim = obs_dim, goal_dim
        self.low, self.high = check_bounds(action_low, action_high)
        self.act_dim = self.low.size
        self.half_range = (self.high - self.low) / 2
        self.device = torch.device(device)
        self.rng = np.random.default_rng(seed)  # exploration noise: owned here, saved in state_dict

        # Seed the global torch RNG only inside this block, so building a learner does not
        # change the random stream of the caller (or of another learner).
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            # One normaliser shared by actor and critic (None: raw inputs, HAC's code).
            self.norm = InputNorm(obs_dim, goal_dim, cfg.norm_clip) if cfg.normalise_inputs else None
            self.actor = DeterministicActor(obs_dim, goal_dim, self.low, self.high, cfg.hidden, self.norm)
            self.critic = Critic(
                obs_dim, goal_dim, self.act_dim, cfg.hidden, cfg.q_bound, cfg.q_init, cfg.q_slack, self.norm
            )
        self.actor.to(self.device)
        self.critic.to(self.device)
        if cfg.use_target_networks:
            self.actor_target = copy.deepcopy(self.actor).requires_grad_(False)
            self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        else:  # HAC: bootstrap from the online networks themselves
            self.actor_target, self.critic_target = self.actor, self.critic
        self.actor_opt = adam(self.actor.parameters(), cfg.actor_lr, self.device)
        self.critic_opt = adam(self.critic.parameters(), cfg.critic_lr, self.device)
        self.target_clip = (-cfg.q_bound, 0.0) if cfg.clip_target else None

    def act(self, obs, goal, explore: bool) -> np.ndarray:
        """Action(s) for one observation ``(obs_dim,)`` or a batch ``(B, obs_dim)``.

        ``explore=False`` is the greedy, deterministic ``pi(s, g)``; ``explore=True`` adds
        HAC's noise / random actions, drawn from the learner's own generator. Returns float32
        ``(act_dim,)`` or ``(B, act_dim)``, always within ``[float32(low), float32(high)]``.
        """
        obs, goal, single = obs_goal_arrays(obs, goal, self.obs_dim, self.goal_dim)
        if self.config.fast_act and self.device.type == "cpu":
            action = fast_of(self, FastDDPG).greedy(obs, goal)
        else:
            with torch.no_grad():
                action = self.actor(torch.from_numpy(obs).to(self.device), torch.from_numpy(goal).to(self.device))
            action = action.cpu().numpy()
        if explore:
            cfg = self.config
            noisy = action + self.rng.normal(size=action.shape) * (cfg.noise_std * self.half_range)
            uniform = self.rng.uniform(self.low, self.high, size=action.shape)
            use_uniform = self.rng.random(action.shape[0]) < cfg.random_action_prob
            action = np.where(use_uniform[:, None], uniform, noisy)
        action = np.clip(action, self.low, self.high).astype(np.float32)
        return action[0] if single else action

    @fast_path(FastDDPG)  # with config.fast_update, the same steps with less overhead (tested equal to this code)
    def update(self, batch) -> dict[str, float]:
        """One gradient step of the critic, then one of the actor, then the Polyak step."""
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
        obs, goal, action = b["obs"], b["goal"], b["action"]
        if self.norm is not None:  # statistics of the replay distribution, before this step uses them
            self.norm.update(obs, goal)

        # 1. TD target, no gradient. The next goal is the same goal g.
        with torch.no_grad():
            next_action = self.actor_target(b["next_obs"], goal)
            q_next = self.critic_target(b["next_obs"], next_action, goal)
            y = td_target(b["reward"], b["terminated"], q_next, cfg.gamma, self.target_clip)

        # 2. Critic step.
        q = self.critic(obs, action, goal)
        critic_loss = ((q - y) ** 2).mean()
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        # 3. Actor step. Freeze the critic so backward() computes no critic weight gradients
        #    (they would be wasted work; the critic optimiser would ignore them anyway).
        self.critic.requires_grad_(False)
        u = self.actor.preactivation(obs, goal)
        pi = self.actor.squash(u)
        actor_loss = -self.critic(obs, pi, goal).mean()
        if cfg.action_l2 > 0:
            # "action": the normalised action tanh(u) (baselines' HER); "preactivation": u itself.
            penalised = torch.tanh(u) if cfg.action_penalty == "action" else u
            actor_loss = actor_loss + cfg.action_l2 * (penalised**2).mean()
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_opt.step()
        self.critic.requires_grad_(True)

        # 4. Target networks follow slowly.
        if cfg.use_target_networks:
            polyak_update(self.critic_target, self.critic, cfg.tau)
            polyak_update(self.actor_target, self.actor, cfg.tau)

        return {"critic_loss": critic_loss.item(), "actor_loss": actor_loss.item(), "q_mean": q.mean().item()}

    def _batch(self, batch) -> dict[str, torch.Tensor]:
        """The batch as checked float32 tensors (what :meth:`update` builds first)."""
        shapes = {"obs": (self.obs_dim,), "goal": (self.goal_dim,), "action": (self.act_dim,), "reward": (),
                  "next_obs": (self.obs_dim,), "terminated": ()}
        return batch_tensors(batch, shapes, self.device)

    def state_dict(self) -> dict:
        """A snapshot (deep copy) of nets, optimisers and the exploration generator.

        Loading it into a learner built with the same arguments resumes the run exactly.
        It contains only tensors, numbers, strings and containers, so
        ``torch.save``/``torch.load`` (``weights_only=True``) round-trip it.
        """
        state = {
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "actor_opt": self.actor_opt.state_dict(),
            "critic_opt": self.critic_opt.state_dict(),
            "rng": self.rng.bit_generator.state,
            "config": dataclasses.asdict(self.config),
        }
        if self.config.use_target_networks:
            state["actor_target"] = self.actor_target.state_dict()
            state["critic_target"] = self.critic_target.state_dict()
        return copy.deepcopy(state)

    def load_state_dict(self, state: dict) -> None:
        """Restore a :meth:`state_dict` snapshot (the learner must have the same shapes and config)."""
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        if self.config.use_target_networks:
            self.actor_target.load_state_dict(state["actor_target"])
            self.critic_target.load_state_dict(state["critic_target"])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.rng.bit_generator.state = copy.deepcopy(state["rng"])
