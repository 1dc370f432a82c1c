"""Flat agents (``sac``, ``sac-her``, ``ddpg``, ``ddpg-her``): one off-policy learner, optionally with HER.

Per env step (SB3's schedule): act (uniform random before ``learning_starts``), store the transition, and every
``train_freq`` steps do ``gradient_steps`` updates on HER batches (:mod:`hrl_edu.her`).

CRITICAL: ``truncated`` (time limit) never becomes ``terminated`` in the replay buffer: a learner must bootstrap
through a time limit (the state was not terminal, the clock just ran out).
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from hrl_edu import her, shaping
from hrl_edu.agent import AlgoSpec, dims
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.envs.contract import contract
from hrl_edu.replay import EpisodeReplay, goal_fields
from hrl_edu.sac import SAC, SACConfig


@dataclass
class OffPolicyConfig:
    """The flat off-policy loop: replay, HER and the update schedule (SB3's names and defaults)."""

    buffer_size: int = 1_000_000
    """Replay capacity in transitions (preallocated)."""
    batch_size: int = 256
    """Transitions per gradient step."""
    learning_starts: int = 1_000
    """Env steps of uniform random actions before the first update. Kept at 1000 (HSAC's ``learning_starts``)
    rather than SB3's 100, which decided nothing on FetchReach-v4 (experiment ``sac_her_defaults``)."""
    train_freq: int = 1
    """Do ``gradient_steps`` updates every this many env steps."""
    gradient_steps: int = 1
    """Updates per ``train_freq`` env steps."""
    her_strategy: str = "future"
    """HER goal choice: future | final | episode."""
    n_sampled_goal: int = 4
    """Relabelled goals per real one (HER ratio k/(k+1)); 0 turns HER off."""
    shaping: str = "none"
    """``ng``: add Ng et al.'s potential-based term gamma * Phi(s', g) - Phi(s, g) to every sampled reward, with
    Phi = -distance(achieved, g) / potential_scale (:mod:`hrl_edu.shaping`), computed against each row's goal after
    relabelling; the flat control for HSAC-DCL's shaped sub-controllers. ``none``: the sparse reward. (The paper's
    form needs the episode's start, which the flat buffer does not keep.)"""
    potential_scale: float = 0.05
    """Phi's distance unit (HSAC's default: the success threshold)."""

    def __post_init__(self):
        for name in ("buffer_size", "batch_size", "train_freq", "gradient_steps"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1; got {getattr(self, name)}")
        if self.n_sampled_goal < 0:
            raise ValueError(f"n_sampled_goal must be >= 0; got {self.n_sampled_goal}")
        her.get_strategy(self.her_strategy)  # raises for an unknown name
        if self.shaping not in ("none", "ng"):
            raise ValueError(f"shaping {self.shaping!r} unknown for the flat loop; allowed: none, ng")
        if not (isinstance(self.potential_scale, (int, float)) and math.isfinite(self.potential_scale)
                and self.potential_scale > 0):
            raise ValueError(f"potential_scale must be a finite number > 0; got {self.potential_scale!r}")


class FlatAgent:
    """A goal-conditioned off-policy learner (DDPG or SAC) with a replay buffer and HER sampling.

    Per env step (SB3's schedule): act (uniform random before ``learning_starts``), store the
    transition, and every ``train_freq`` steps do ``gradient_steps`` updates on HER batches.
    """

    def __init__(self, env: gym.Env, learner_cls, learner_cfg, loop: OffPolicyConfig, seed: int):
        self.loop = loop
        obs_dim, goal_dim, act_dim = dims(env)
        self.low, self.high = env.action_space.low, env.action_space.high
        self.learner = learner_cls(obs_dim, goal_dim, self.low, self.high, learner_cfg, seed=seed)
        self.buffer = EpisodeReplay(loop.buffer_size, goal_fields(obs_dim, goal_dim, act_dim))
        self.rng = np.random.default_rng(seed + 1)  # random warm-up actions and batch sampling
        self.reward_fn = contract(env).compute_reward  # through the wrappers: an adapter may convert it
        # relabelled terminals follow the task's rule (goal envs here do not end on success by default)
        self.terminate_on_success = bool(getattr(contract(env), "terminate_on_success", False))
        self.action_dtype = env.action_space.dtype
        self.env_steps = 0

    def run_episode(self, env: gym.Env, train: bool, seed: int | None = None, on_step: Callable | None = None) -> dict:
        """Play one episode; when ``train``, explore, store and update. Returns its statistics."""
        obs, info = env.reset(seed=seed)
        losses: dict[str, list[float]] = defaultdict(list)
        total, steps, done = 0.0, 0, False
        while not done:
            if on_step is not None:
                on_step([])
            if train and self.env_steps < self.loop.learning_starts:
                action = self.rng.uniform(self.low, self.high)
            else:
                action = self.learner.act(obs["observation"], obs["desired_goal"], explore=train)
            next_obs, reward, terminated, truncated, info = env.step(action.astype(self.action_dtype))
            if train:
                self.buffer.add(
                    {
                        "obs": obs["observation"],
                        "achieved_goal": obs["achieved_goal"],
                        "desired_goal": obs["desired_goal"],
                        "action": action,
                        "reward": reward,
                        "next_obs": next_obs["observation"],
                        "next_achieved_goal": next_obs["achieved_goal"],
                        "terminated": float(terminated),  # CRITICAL: never `truncated`
                    }
                )
                self.env_steps += 1
                if self._should_update():
                    for _ in range(self.loop.gradient_steps):
                        for k, v in self.update().items():
                            losses[k].append(v)
            obs, total, steps = next_obs, total + float(reward), steps + 1
            done = terminated or truncated
        if on_step is not None:
            on_step([])
        if train:
            self.buffer.end_episode()
        stats = {"steps": steps, "return": total, "is_success": float(info.get("is_success", 0.0))}
        stats.update({k: float(np.mean(v)) for k, v in losses.items()})
        return stats

    def _should_update(self) -> bool:
        # Only finished episodes are samplable (HER needs their future), so wait for the first one.
        return (
            self.env_steps >= self.loop.learning_starts
            and self.env_steps % self.loop.train_freq == 0
            and len(self.buffer) > 0
        )

    def update(self) -> dict[str, float]:
        shaped = self.loop.shaping == "ng"
        batch = her.sample_her_batch(
            self.buffer,
            self.loop.batch_size,
            self.reward_fn,
            self.rng,
            strategy=self.loop.her_strategy,
            n_sampled_goal=self.loop.n_sampled_goal,
            terminate_on_success=self.terminate_on_success,
            keep=("achieved_goal", "next_achieved_goal") if shaped else (),
        )
        if shaped:
            # CRITICAL: against the row's goal *after* relabelling, or a hindsight row keeps the old goal's term
            scale, g = self.loop.potential_scale, batch["goal"]
            phi = shaping.negative_distance(batch.pop("achieved_goal"), g, scale)
            phi_next = shaping.negative_distance(batch.pop("next_achieved_goal"), g, scale)
            term = shaping.ng_shaping(phi, phi_next, self.learner.config.gamma, batch["terminated"])
            batch["reward"] = (batch["reward"] + term).astype(np.float32)
        return self.learner.update(batch)

    def act(self, obs: dict, explore: bool = False) -> np.ndarray:
        return self.learner.act(obs["observation"], obs["desired_goal"], explore=explore)

    def diagnostics(self, n: int = 1024) -> dict[str, float]:
        """The learner's instruments (:mod:`hrl_edu.diagnostics`) on one HER batch, as ``l0_*``: rows with
        the episode's own goal count as kind ``ha``, relabelled ones as ``hg``. Its own generator: the run
        is unchanged."""
        from hrl_edu import diagnostics as diag

        if len(self.buffer) == 0:
            return {}
        rng = np.random.default_rng(12345 + self.env_steps)
        batch = her.sample_her_batch(self.buffer, n, self.reward_fn, rng, strategy=self.loop.her_strategy,
                                     n_sampled_goal=self.loop.n_sampled_goal,
                                     terminate_on_success=self.terminate_on_success)
        batch["kind"] = np.asarray(batch["her_mask"], np.int8)
        return {f"l0_{k}": v for k, v in diag.level_instruments(self.learner, batch, rng).items()}

    # checkpoint.pt holds weights and optimisers; resume.pt the buffer and random states
    def state_dict(self) -> dict:
        return {"learner": self.learner.state_dict()}

    def load_state_dict(self, state: dict) -> None:
        self.learner.load_state_dict(state["learner"])

    def resume_state(self) -> dict:
        return {"buffer": self.buffer.state_dict(compact=True), "rng": self.rng.bit_generator.state, "env_steps": self.env_steps}

    def load_resume_state(self, state: dict) -> None:
        self.buffer.load_state_dict(state["buffer"])
        self.rng.bit_generator.state = state["rng"]
        self.env_steps = int(state["env_steps"])



#: What ``hrl-edu train sac-her`` / ``sac`` change in :class:`~hrl_edu.sac.SACConfig` (HSAC's sub-controllers too).
#: Chosen from the A/Bs of ``experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py`` (experiments ``sac_her_defaults``
#: and ``sac_her_vs_sb3``; the speeds are in benchmarks/README.md):
#: - ``hidden=(64, 64)``, for wall time: the HER paper's 256,256,256 learns in fewer env steps but not in less
#:   time (``--set hidden=256,256,256`` for sample efficiency);
#: - ``final_init=None`` (PyTorch's init, as SB3): the small init of the DDPG paper lags far behind on FetchReach.
FLAT_SAC = {"hidden": (64, 64), "final_init": None}


def flat_spec(learner: str, use_her: bool) -> AlgoSpec:
    learner_cls, cfg_cls = {"sac": (SAC, SACConfig), "ddpg": (DDPG, DDPGConfig)}[learner]

    def defaults(env, preset):
        if preset is not None:
            raise ValueError(f"{learner}: no presets for flat learners (got preset={preset!r})")
        loop = OffPolicyConfig(n_sampled_goal=4 if use_her else 0)
        return {"loop": loop, learner: cfg_cls(**FLAT_SAC) if learner == "sac" else cfg_cls()}

    def build(env, sections, seed):
        return FlatAgent(env, learner_cls, sections[learner], sections["loop"], seed)

    what = f"flat {learner.upper()}" + (" + HER (future, k=4)" if use_her else " without HER")
    return AlgoSpec(defaults, build, doc=what)
