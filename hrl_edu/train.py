"""The training loop: episodes, greedy evaluation on a fixed schedule, run directories, resume.

A *run directory* holds everything needed to load a run back, and nothing else is needed::

    config.json        what ran: algorithm, env, seed, every config field, version, commit
    metrics.csv        one row per evaluation: env_steps, episodes, eval_success_rate, eval_return,
                       wall_s, train_success_rate and the mean losses since the previous row
    checkpoint.pt      the agent's weights and optimisers (small; what data/ ships)
    resume.pt          replay buffers and random states (only needed by --resume)

The loop (the same for every algorithm; an *agent* owns how an episode is played)::

    for each training episode:
        stats = agent.run_episode(env, train=True)      # acts, stores transitions, updates
        env_steps += stats["steps"]
        if env_steps >= next_eval:                      # fixed schedule, in env steps
            evaluate greedily on a fixed set of seeded episodes
            append a row to metrics.csv; save checkpoint.pt and resume.pt

Flat agents (``sac``, ``sac-her``, ``ddpg``, ``ddpg-her``) live here too: one off-policy step
loop with HER sampling. Hierarchies (``hac``, ...) are added to :data:`ALGORITHMS` from their modules'
``ALGORITHM_SPECS`` the first time an algorithm is looked up.

CRITICAL: ``truncated`` (time limit) never becomes ``terminated`` in the replay buffer: a learner
must bootstrap through a time limit (the state was not terminal, the clock just ran out).
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import subprocess
import time
import typing
from collections import defaultdict
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from gymnasium import spaces

from hrl_edu import her, shaping
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.envs.contract import contract
from hrl_edu.replay import EpisodeReplay, goal_fields
from hrl_edu.sac import SAC, SACConfig

# -------------------------------------------------------------------------------------------------
# Configs
# -------------------------------------------------------------------------------------------------


@dataclass
class TrainConfig:
    """What every run has, whatever the algorithm."""

    algo: str = "sac-her"
    """Algorithm name, one of :data:`ALGORITHMS`."""
    env_id: str = "hrl_edu/PointReach-v0"
    """A gymnasium id with a dict goal observation."""
    seed: int = 0
    """Seeds torch, the agent's generators and the training env. One seed fixes a CPU run."""
    total_steps: int = 20_000
    """Env steps of training (the run stops at the first episode end at or past it)."""
    eval_every: int = 2_000
    """Greedy evaluation every this many env steps (at the next episode end)."""
    eval_episodes: int = 20
    """Episodes per evaluation, seeded ``eval_seed + i``: the same goals every time."""
    eval_seed: int = 10_000
    """First seed of the evaluation episodes (kept away from training seeds)."""
    torch_threads: int = 1
    """torch intra-op threads. Small MLPs are fastest on one thread; it also keeps runs reproducible."""

    def __post_init__(self):
        # zero or negative counts would train nothing, evaluate nothing, or (eval_every) never leave the loop
        for name, what in (("total_steps", "env steps of training"), ("eval_every", "env steps between evaluations"),
                           ("eval_episodes", "episodes per evaluation"), ("torch_threads", "torch threads")):
            check_positive(name, getattr(self, name), what)


class InconsistentResume(ValueError):
    """resume.pt and checkpoint.pt of a run directory are at different env steps (stopped between two saves)."""


def check_positive(name: str, value, what: str) -> None:
    """ValueError naming ``name``, its value and what is allowed unless ``value`` is an int >= 1."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1 ({what}); got {value!r}")


@dataclass
class OffPolicyConfig:
    """The flat off-policy loop: replay, HER and the update schedule (SB3's names and defaults)."""

    buffer_size: int = 1_000_000
    """Replay capacity in transitions (preallocated)."""
    batch_size: int = 256
    """Transitions per gradient step."""
    learning_starts: int = 1_000
    """Env steps of uniform random actions before the first update. SB3's 100 was measured against it for
    SAC+HER (64,64, 6 seeds each): on PointReach-v0 it learned sooner (mean greedy success over the evaluations
    at 1k-4k steps 0.62 vs 0.43, Welch 95 % of the difference [+0.11, +0.26]; final inconclusive); on
    FetchReach-v4 (15k steps) it decided nothing, with either init (with PyTorch's: final -0.13 [-0.41, +0.15],
    mean over the evaluations +0.04 [-0.12, +0.19]), and 2 of 12 of its seeds ended at or below 0.35. Kept at
    1000, as HSAC's ``learning_starts``."""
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


# -------------------------------------------------------------------------------------------------
# Environments
# -------------------------------------------------------------------------------------------------

GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")


def make_env(env_id: str, **kwargs) -> gym.Env:
    """Make and check a goal env: dict observation with the three keys, vectorised compute_reward."""
    from hrl_edu import envs

    env = envs.make(env_id, **kwargs)
    check_goal_env(env)
    return env


def check_goal_env(env: gym.Env) -> None:
    space = env.observation_space
    if not isinstance(space, spaces.Dict) or not set(GOAL_KEYS) <= set(space.spaces):
        raise ValueError(
            f"{env.spec.id if env.spec else env}: the observation space must be a Dict with keys "
            f"{list(GOAL_KEYS)} (the gymnasium-robotics goal API); got {space}"
        )
    if not isinstance(env.action_space, spaces.Box):
        raise ValueError(f"continuous learners need a Box action space; got {env.action_space}")
    c = contract(env)
    if not hasattr(c, "compute_reward"):
        raise ValueError(
            f"{c.label} has no compute_reward(achieved_goal, desired_goal, info) in its wrapper chain: HER cannot "
            "relabel (hrl_edu.envs.GoalEnvAdapter adds one to a goal env that has it under another layer)"
        )
    her.check_vectorised_reward(c.compute_reward, space["desired_goal"].shape[0])


def _dims(env: gym.Env) -> tuple[int, int, int]:
    s = env.observation_space
    return s["observation"].shape[0], s["desired_goal"].shape[0], env.action_space.shape[0]


# -------------------------------------------------------------------------------------------------
# The flat agent: one off-policy learner, optionally with HER
# -------------------------------------------------------------------------------------------------


class FlatAgent:
    """A goal-conditioned off-policy learner (DDPG or SAC) with a replay buffer and HER sampling.

    Per env step (SB3's schedule): act (uniform random before ``learning_starts``), store the
    transition, and every ``train_freq`` steps do ``gradient_steps`` updates on HER batches.
    """

    def __init__(self, env: gym.Env, learner_cls, learner_cfg, loop: OffPolicyConfig, seed: int):
        self.loop = loop
        obs_dim, goal_dim, act_dim = _dims(env)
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


# -------------------------------------------------------------------------------------------------
# The algorithm registry
# -------------------------------------------------------------------------------------------------


@dataclass
class AlgoSpec:
    """How to build an algorithm: its config sections (name -> dataclass) and an agent factory.

    ``defaults(env, preset)`` returns the config sections, ``build(env, sections, seed)`` the agent.
    """

    defaults: Callable[[gym.Env, str | None], dict]
    build: Callable[[gym.Env, dict, int], object]
    default_steps: int = 20_000
    doc: str = ""
    train_defaults: dict = field(default_factory=dict)
    """TrainConfig fields this algorithm sets differently (e.g. a sparser eval schedule for long episodes)."""


#: What ``hrl-edu train sac-her`` / ``sac`` change in :class:`~hrl_edu.sac.SACConfig` (HSAC's sub-controllers too).
#: Chosen from the A/B of ``benchmarks/bench_sac_her_vs_sb3.py`` (6 seeds per arm, greedy success on 20 fixed
#: episodes; numbers in benchmarks/README.md):
#: - ``hidden=(64, 64)``, for wall time: 256,256,256 runs at 0.18-0.25x the env steps/s. On PointReach-v0 (4k
#:   steps) 64,64 also ends higher, 0.93 against 0.80 (Welch 95 % of the difference [+0.07, +0.20]). On
#:   FetchReach-v4 (15k steps, PyTorch's init) 256,256,256 learns in fewer env steps (mean success over the
#:   evaluations +0.39 [+0.26, +0.52]; 1.00 in every seed at 7.5k) but not in less time (64,64 is at 0.95 after
#:   71 s of training, 256,256,256 at 1.00 after 129 s), and 2 of its 6 seeds later fell to 0.00 for an
#:   evaluation; final success -0.12 [-0.54, +0.31], inconclusive. ``--set hidden=256,256,256`` for sample
#:   efficiency (the HER paper's widths).
#: - ``final_init=None`` (PyTorch's init, as SB3): on FetchReach-v4 0.95 against 0.53 with U(+-3e-3)
#:   ([+0.13, +0.70]; SB3 at the same settings 0.96); on PointReach-v0 no difference ([-0.08, +0.06]).
FLAT_SAC = {"hidden": (64, 64), "final_init": None}


def _flat(learner: str, use_her: bool) -> AlgoSpec:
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


ALGORITHMS: dict[str, AlgoSpec] = {
    "sac-her": _flat("sac", True),
    "sac": _flat("sac", False),
    "ddpg-her": _flat("ddpg", True),
    "ddpg": _flat("ddpg", False),
}


def register(name: str, spec: AlgoSpec, replace: bool = False) -> None:
    """Add an algorithm under ``name``; a name already taken raises unless ``replace=True``."""
    if name in ALGORITHMS and ALGORITHMS[name] is not spec and not replace:
        raise ValueError(f"algorithm {name!r} is already registered ({ALGORITHMS[name].doc or 'no doc'}); "
                         "pass replace=True to replace it")
    ALGORITHMS[name] = spec


def _algo(name: str) -> AlgoSpec:
    _load_plugins()
    if name not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {name!r}; allowed: {', '.join(sorted(ALGORITHMS))}")
    return ALGORITHMS[name]


#: modules whose ``ALGORITHM_SPECS`` (name -> AlgoSpec) are registered on first use (importing them registers nothing)
PLUGINS = ("hrl_edu.hac", "hrl_edu.curiosity", "hrl_edu.rchac", "hrl_edu.hsac")


def _load_plugins() -> None:
    import importlib

    for mod in PLUGINS:
        try:
            module = importlib.import_module(mod)
        except ModuleNotFoundError as exc:
            if exc.name != mod:
                raise
            continue
        for name, spec in module.ALGORITHM_SPECS.items():
            register(name, spec)


# -------------------------------------------------------------------------------------------------
# Overrides: --set key=value
# -------------------------------------------------------------------------------------------------


def _parse_value(text: str, default, hint):
    """Turn ``text`` into the type of the field (from its annotation and default)."""
    low = text.strip().lower()
    hint_s = str(hint)
    if low in ("none", "null") and ("None" in hint_s or default is None):
        return None
    if isinstance(default, bool) or hint_s in ("bool", "<class 'bool'>"):
        if low in ("1", "true", "yes", "on"):
            return True
        if low in ("0", "false", "no", "off"):
            return False
        raise ValueError(f"expected true/false, got {text!r}")
    if isinstance(default, tuple) or "tuple" in hint_s:
        parts = [p for p in text.replace("(", "").replace(")", "").split(",") if p.strip()]
        elem = default[0] if isinstance(default, tuple) and default else (0 if "int" in hint_s else 0.0)
        kind = "int" if isinstance(elem, int) else type(elem).__name__
        try:
            values = tuple(_to_int(p) if isinstance(elem, int) else type(elem)(p) for p in parts)
        except ValueError:
            raise ValueError(f"expected comma-separated {kind} values (the field is a tuple of {kind}), got {text!r}") from None
        if any(isinstance(v, float) and not np.isfinite(v) for v in values):
            raise ValueError(f"expected comma-separated finite {kind} values, got {text!r}")
        return values
    if isinstance(default, int) or hint_s in ("int", "<class 'int'>") or hint_s.replace(" ", "") in (
        "int|None", "typing.Optional[int]", "Optional[int]"
    ):
        try:
            return _to_int(text)
        except ValueError:
            raise ValueError(f"expected an integer (the field is an int), got {text!r}") from None
    if isinstance(default, float) or "float" in hint_s:
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"expected a number (the field is a float), got {text!r}") from None
        if not np.isfinite(value):  # nan or inf would train on NaN weights without an error
            raise ValueError(f"expected a finite number (the field is a float), got {text!r}")
        return value
    return text


def _to_int(text: str) -> int:
    """``"64"``, ``"1e4"`` -> int; ValueError for anything that is not a whole finite number."""
    value = float(text)  # accepts 1e4, which int() alone would not
    if not np.isfinite(value) or value != int(value):
        raise ValueError(text)
    return int(value)


def apply_overrides(sections: dict, train_cfg: TrainConfig, overrides: dict[str, str]) -> None:
    """Set ``key=value`` pairs on the config sections; ``section.key`` picks a section explicitly."""
    all_sections = {"train": train_cfg, **sections}
    for key, text in overrides.items():
        if "." in key:
            sec, name = key.split(".", 1)
            targets = [(sec, all_sections[sec])] if sec in all_sections else []
        else:
            name = key
            targets = [(s, c) for s, c in all_sections.items() if name in {f.name for f in dataclasses.fields(c)}]
        if not targets or name not in {f.name for f in dataclasses.fields(targets[0][1])}:
            allowed = sorted(f"{s}.{f.name}" for s, c in all_sections.items() for f in dataclasses.fields(c))
            raise ValueError(f"--set {key}: no such config field; allowed: {', '.join(allowed)}")
        if len(targets) > 1:
            raise ValueError(f"--set {key}: ambiguous, it is a field of {[s for s, _ in targets]}; write section.{name}")
        sec, cfg = targets[0]
        hints = typing.get_type_hints(type(cfg))
        try:
            setattr(cfg, name, _parse_value(text, getattr(cfg, name), hints.get(name)))
            if hasattr(cfg, "__post_init__"):
                cfg.__post_init__()
        except ValueError as exc:
            raise ValueError(f"--set {key}={text}: {exc}") from None


# -------------------------------------------------------------------------------------------------
# Evaluation
# -------------------------------------------------------------------------------------------------


def evaluate(agent, env: gym.Env, episodes: int, seed: int) -> dict[str, float]:
    """Greedy episodes seeded ``seed + i``; success = ``info["is_success"]`` at the last step."""
    check_positive("episodes", episodes, "evaluation episodes")
    succ, rets, lens = [], [], []
    for i in range(episodes):
        s = agent.run_episode(env, train=False, seed=seed + i)
        succ.append(s["is_success"])
        rets.append(s["return"])
        lens.append(s["steps"])
    return {
        "eval_success_rate": float(np.mean(succ)),
        "eval_return": float(np.mean(rets)),
        "eval_success_std": float(np.std(succ, ddof=1)) if len(succ) > 1 else float("nan"),  # ddof=1, as everywhere
        "eval_ep_len": float(np.mean(lens)),
    }


# -------------------------------------------------------------------------------------------------
# Run directories
# -------------------------------------------------------------------------------------------------


def git_commit(root: str | Path | None = None) -> str:
    """The commit of the hrl-edu checkout, or ``unknown``; ``-dirty+src.<hash>`` when it differs from that commit.

    Dirty means a source file (``hrl_edu/``, ``benchmarks/`` but its ``results/``, ``tools/``, ``pyproject.toml``,
    ``constraints.txt``) changed *or* is untracked: a run made with a new, uncommitted module is not clean, while
    outputs (``data/``, run directories) never make it dirty. ``<hash>`` is the first
    12 hex digits of the SHA-256 of every ``.py`` file of the package (path and bytes), so two runs with the same
    dirty tree carry the same tag. ``root``: the checkout (default: the one this package was loaded from)."""
    import hashlib

    root = Path(__file__).resolve().parent.parent if root is None else Path(root)
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        if sha.returncode != 0:
            return "unknown"
        source = ["--", "hrl_edu", "benchmarks", "tools", "pyproject.toml", "constraints.txt", ":!benchmarks/results"]
        tracked = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", *source], cwd=root,
                                 capture_output=True, text=True, timeout=10)
        untracked = subprocess.run(["git", "ls-files", "--others", "--exclude-standard", *source], cwd=root,
                                   capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    if not (tracked.stdout.strip() or untracked.stdout.strip()):
        return sha.stdout.strip()
    h = hashlib.sha256()
    for f in sorted((root / "hrl_edu").rglob("*.py")):
        h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes())
    return f"{sha.stdout.strip()}-dirty+src.{h.hexdigest()[:12]}"


def _atomic_torch_save(obj, path: Path) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(obj, tmp)
    os.replace(tmp, path)


def _write_metrics(path: Path, rows: list[dict]) -> None:
    cols: list[str] = []
    for row in rows:
        cols.extend(k for k in row if k not in cols)
    tmp = path.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=cols)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)


def _number(text: str):
    if text == "":
        return float("nan")  # a column that row has no value for (e.g. a loss before the first update)
    try:
        return int(text)
    except ValueError:
        return float(text)


def read_metrics(run_dir: str | Path) -> list[dict[str, float]]:
    """The rows of a run's metrics.csv as dicts of numbers (ints stay ints; empty cells become NaN).

    A row with fewer or more cells than the header (a truncated or garbled file) or a cell that is not a
    number raises ValueError naming the file, the line and the column: nothing is silently read as NaN.
    """
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist: not a run directory, or no evaluation yet")
    rows = []
    try:
        with path.open(newline="") as fh:
            reader = csv.DictReader(fh)
            for row in reader:
                line = reader.line_num
                if None in row or None in row.values():
                    n = len([v for k, v in row.items() if k is not None and v is not None]) + len(row.get(None) or [])
                    raise ValueError(f"{path}, line {line}: {n} cells, the header has {len(reader.fieldnames)} "
                                     "(a truncated or corrupt row)")
                parsed = {}
                for k, v in row.items():
                    try:
                        parsed[k] = _number(v)
                    except ValueError:
                        raise ValueError(f"{path}, line {line}, column {k!r}: {v!r} is not a number") from None
                rows.append(parsed)
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f"{path} is not a readable metrics file ({type(exc).__name__}: {exc})") from None
    if rows and "env_steps" not in rows[0]:
        raise ValueError(f"{path} has no env_steps column (columns: {list(rows[0])}): not a metrics.csv of hrl-edu")
    return rows


def _sections_to_json(sections: dict) -> dict:
    return {name: asdict(cfg) for name, cfg in sections.items()}


def _sections_from_json(spec: AlgoSpec, env, data: dict, preset: str | None) -> dict:
    sections = spec.defaults(env, preset)
    for name, cfg in sections.items():
        if name not in data:
            raise ValueError(f"config.json has no section {name!r} (sections: {sorted(data)})")
        known = {f.name for f in dataclasses.fields(cfg)}
        unknown = set(data[name]) - known
        if unknown:
            raise ValueError(f"config.json section {name!r} has unknown fields {sorted(unknown)}")
        kwargs = {k: tuple(v) if isinstance(getattr(cfg, k), tuple) and isinstance(v, list) else v for k, v in data[name].items()}
        # a field the saved run predates takes the value that run had, not today's default (SAVED_BEFORE)
        legacy = {k: v for k, v in getattr(type(cfg), "SAVED_BEFORE", {}).items() if k not in kwargs}
        sections[name] = type(cfg)(**{**legacy, **kwargs})
    return sections


def _read_config(run_dir: Path) -> tuple[dict, TrainConfig]:
    """config.json of a run directory and its TrainConfig; ValueError naming the file when it is corrupt."""
    cfg_path = run_dir / "config.json"
    try:
        data = json.loads(cfg_path.read_text())
        train_cfg = TrainConfig(**data["train"])
        if not isinstance(data["sections"], dict):
            raise TypeError(f"'sections' is a {type(data['sections']).__name__}, not a mapping")
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{cfg_path} is not valid JSON ({exc}): the file is corrupt") from None
    except KeyError as exc:
        raise ValueError(f"{cfg_path} is not a valid hrl-edu config: it has no field {exc}") from None
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{cfg_path} is not a valid hrl-edu config: {exc}") from None
    return data, train_cfg


def _load_torch(path: Path, fields: tuple[str, ...]) -> dict:
    """``torch.load`` of checkpoint.pt / resume.pt; ValueError naming the file when it cannot be read."""
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as exc:  # noqa: BLE001  (pickle, zip and EOF errors all mean a damaged file)
        raise ValueError(f"{path} could not be loaded ({type(exc).__name__}: {exc}): the file is corrupt or "
                         "truncated") from None
    missing = [f for f in fields if not isinstance(state, dict) or f not in state]
    if missing:
        raise ValueError(f"{path} has no {', '.join(missing)}: not a {path.name} written by hrl-edu")
    return state


#: what only training needs in a learner's state: optimiser moments (``opt``, ``*_opt``) and target networks
#: (``*_target``)
_TRAINING_ONLY = ("_opt", "_target")


def _training_only(key) -> bool:
    return isinstance(key, str) and (key == "opt" or key.endswith(_TRAINING_ONLY))


def slim_state(state):
    """An agent's ``state_dict()`` without what only training needs (optimiser state, target networks).

    What is left (actors, critics, temperatures, normalisers, counters) is what greedy evaluation, the instruments
    and the videos use: about a quarter of a DDPG checkpoint. :func:`load_run` rebuilds the rest (targets equal to
    their online networks, fresh optimisers); training cannot continue from it."""
    if isinstance(state, dict):
        return {k: slim_state(v) for k, v in state.items() if not _training_only(k)}
    if isinstance(state, (list, tuple)):
        return type(state)(slim_state(v) for v in state)
    return state


def _unslim(slim, fresh):
    """``fresh`` (a newly built agent's state) with ``slim``'s values: a missing ``X_target`` takes ``X``'s values,
    a missing optimiser keeps the fresh one."""
    if isinstance(fresh, dict) and isinstance(slim, dict):
        out = {}
        for k, v in fresh.items():
            if k in slim:
                out[k] = _unslim(slim[k], v)
            elif isinstance(k, str) and k.endswith("_target") and k[: -len("_target")] in slim:
                out[k] = _unslim(slim[k[: -len("_target")]], v)
            else:
                out[k] = v
        return out
    if isinstance(fresh, (list, tuple)) and isinstance(slim, (list, tuple)) and len(fresh) == len(slim):
        return type(fresh)(_unslim(a, b) for a, b in zip(slim, fresh, strict=True))
    return slim


def slim_checkpoint(run_dir: str | Path) -> tuple[int, int]:
    """Rewrite ``run_dir/checkpoint.pt`` as an evaluation-only checkpoint (:func:`slim_state`); returns its size in
    bytes before and after. ``hrl-edu slim RUN_DIR`` on the command line."""
    path = Path(run_dir) / "checkpoint.pt"
    if not path.exists():
        raise FileNotFoundError(f"{run_dir} has no checkpoint.pt to slim")
    state = _load_torch(path, ("agent", "env_steps"))
    before = path.stat().st_size
    if not state.get("slim"):
        _atomic_torch_save({"agent": slim_state(state["agent"]), "env_steps": state["env_steps"], "slim": True}, path)
    return before, path.stat().st_size


def _refuse_slim(path: Path, ckpt: dict) -> None:
    if ckpt.get("slim"):
        raise ValueError(f"{path} is an evaluation-only checkpoint (`hrl-edu slim`: no optimiser state or target "
                         "networks), so training cannot continue from it; load it with load_run / `hrl-edu eval`, "
                         "or train the run again")


@dataclass
class Run:
    """A loaded run: the agent, its configs and its env id."""

    agent: object
    train_cfg: TrainConfig
    sections: dict
    env_kwargs: dict = field(default_factory=dict)
    preset: str | None = None

    def make_env(self, **kwargs) -> gym.Env:
        return make_env(self.train_cfg.env_id, **{**self.env_kwargs, **kwargs})


def load_run(run_dir: str | Path) -> Run:
    """Load an agent from its run directory alone (config.json + checkpoint.pt)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run directory {run_dir} does not exist")
    cfg_path, ckpt_path = run_dir / "config.json", run_dir / "checkpoint.pt"
    if not cfg_path.exists():
        raise FileNotFoundError(f"{run_dir} has no config.json: not a run directory made by `hrl-edu train`")
    if not ckpt_path.exists():
        raise FileNotFoundError(
            f"{run_dir} has no checkpoint.pt: the run stopped before its first evaluation (checkpoints are "
            "written at each evaluation); train longer or lower eval_every"
        )
    data, train_cfg = _read_config(run_dir)
    spec = _algo(train_cfg.algo)
    env = make_env(train_cfg.env_id, **data.get("env_kwargs", {}))
    sections = _sections_from_json(spec, env, data["sections"], data.get("preset"))
    agent = spec.build(env, sections, train_cfg.seed)
    state = _load_torch(ckpt_path, ("agent",))
    if state.get("slim"):
        state["agent"] = _unslim(state["agent"], agent.state_dict())
    try:
        agent.load_state_dict(state["agent"])
    except Exception as exc:
        raise ValueError(f"{ckpt_path} could not be loaded ({type(exc).__name__}: {exc})") from exc
    env.close()
    return Run(agent, train_cfg, sections, data.get("env_kwargs", {}), data.get("preset"))


# -------------------------------------------------------------------------------------------------
# The loop
# -------------------------------------------------------------------------------------------------


def train(
    algo: str,
    env_id: str,
    steps: int | None = None,
    seed: int = 0,
    out: str | Path = "runs/run",
    overrides: dict[str, str] | None = None,
    preset: str | None = None,
    resume: bool = False,
    progress: bool = True,
    env_kwargs: dict | None = None,
    overwrite: bool = False,
) -> Path:
    """Train ``algo`` on ``env_id`` into the run directory ``out`` and return its path.

    ``overrides`` are ``--set`` pairs (strings, typed by the config field). ``resume=True``
    continues the run found in ``out`` exactly (its config wins; ``steps`` may extend it).
    ``resume="warm"`` continues a run that has no ``resume.pt`` (replay buffers are too large to ship
    in git, so a clone has only ``checkpoint.pt``): weights, optimisers and counters from the checkpoint,
    *empty* replay buffers, a fresh env stream. Not exact; ``config.json`` records each warm restart.
    ``overwrite=True`` deletes a run already in ``out`` first (tutorials re-run cells).
    """
    out = Path(out)
    spec = _algo(algo)
    env_kwargs = dict(env_kwargs or {})
    warm = resume == "warm"
    if resume not in (False, True, "warm"):
        raise ValueError(f"resume must be False, True or 'warm'; got {resume!r}")
    if warm:
        for name in ("config.json", "checkpoint.pt", "metrics.csv"):
            if not (out / name).exists():
                raise FileNotFoundError(f"warm resume: {out} has no {name} to continue from")
    if resume:
        if not warm and not (out / "resume.pt").exists():
            raise FileNotFoundError(f"--resume: {out} has no resume.pt to continue from")
        if not (out / "config.json").exists():
            raise FileNotFoundError(f"--resume: {out} has no config.json to continue from")
        data, train_cfg = _read_config(out)
        if train_cfg.algo != algo:
            raise ValueError(f"--resume: {out} was trained with {train_cfg.algo!r}, not {algo!r}")
        env_kwargs = data.get("env_kwargs", {})
        preset = data.get("preset")
        if steps is not None:
            check_positive("steps", steps, "env steps of training")
            train_cfg.total_steps = steps
        env = make_env(train_cfg.env_id, **env_kwargs)
        sections = _sections_from_json(spec, env, data["sections"], preset)
    else:
        if overwrite and out.exists():
            for name in ("config.json", "metrics.csv", "checkpoint.pt", "resume.pt"):
                (out / name).unlink(missing_ok=True)
        if (out / "checkpoint.pt").exists() or (out / "metrics.csv").exists():
            raise FileExistsError(f"{out} already holds a run; pass --resume to continue it or choose another --out")
        if steps is not None:
            check_positive("steps", steps, "env steps of training")
        env = make_env(env_id, **env_kwargs)
        train_cfg = TrainConfig(algo=algo, env_id=env.spec.id if env.spec else env_id, seed=seed, **spec.train_defaults)
        train_cfg.total_steps = steps if steps is not None else spec.default_steps
        sections = spec.defaults(env, preset)
        apply_overrides(sections, train_cfg, overrides or {})

    torch.set_num_threads(train_cfg.torch_threads)
    torch.manual_seed(train_cfg.seed)
    eval_env = make_env(train_cfg.env_id, **env_kwargs)
    agent = spec.build(env, sections, train_cfg.seed)
    out.mkdir(parents=True, exist_ok=True)

    rows: list[dict] = []
    env_steps = episodes = 0
    wall_before = 0.0
    next_eval = train_cfg.eval_every
    first_seed: int | None = train_cfg.seed
    if warm:
        ckpt = _load_torch(out / "checkpoint.pt", ("agent", "env_steps"))
        _refuse_slim(out / "checkpoint.pt", ckpt)
        agent.load_state_dict(ckpt["agent"])
        env_steps = int(ckpt["env_steps"])
        rows = [r for r in _read_rows(out) if r["env_steps"] <= env_steps]
        if not rows or int(rows[-1]["env_steps"]) != env_steps:
            raise ValueError(f"warm resume: {out}/checkpoint.pt is at {env_steps} env steps but metrics.csv "
                             "has no row there; the run cannot be continued")
        episodes, wall_before = int(rows[-1]["episodes"]), float(rows[-1]["wall_s"])
        next_eval = train_cfg.eval_every * (env_steps // train_cfg.eval_every + 1)
        for name, value in (("env_steps", env_steps), ("train_episodes", episodes)):
            if hasattr(agent, name):  # counters the agent keeps (HAC: learning_starts_episodes)
                setattr(agent, name, value)
        first_seed = train_cfg.seed + 1_000_003 * (episodes + 1)  # a fresh env stream, seeded
        data = json.loads((out / "config.json").read_text())
        data.setdefault("warm_restarts", []).append(
            {"env_steps": env_steps, "commit": git_commit(), "note": "replay buffers started empty"})
        (out / "config.json").write_text(json.dumps(data, indent=2))
    elif resume:
        ckpt = _load_torch(out / "checkpoint.pt", ("agent", "env_steps"))
        _refuse_slim(out / "checkpoint.pt", ckpt)
        res = _load_torch(out / "resume.pt", ("agent", "env_steps", "episodes", "next_eval", "wall_s", "env_rng"))
        if int(ckpt["env_steps"]) != int(res["env_steps"]):
            # checkpoint.pt and resume.pt are saved one after the other: a kill in between leaves them apart
            raise InconsistentResume(
                f"--resume: {out}/checkpoint.pt is at {int(ckpt['env_steps'])} env steps but resume.pt at "
                f"{int(res['env_steps'])}: the run was stopped between the two saves of an evaluation, so it "
                "cannot continue exactly. Continue from checkpoint.pt with empty replay buffers "
                "(train(..., resume=\"warm\"), what `hrl-edu sweep` does) or train it again")
        agent.load_state_dict(ckpt["agent"])
        agent.load_resume_state(res["agent"])
        env_steps, episodes, next_eval, wall_before = res["env_steps"], res["episodes"], res["next_eval"], res["wall_s"]
        env.reset(seed=train_cfg.seed)  # then overwrite its random state with the saved one
        env.unwrapped.np_random.bit_generator.state = res["env_rng"]
        first_seed = None
        rows = [r for r in _read_rows(out) if r["env_steps"] <= env_steps]
    else:
        (out / "config.json").write_text(
            json.dumps(
                {
                    "train": asdict(train_cfg),
                    "sections": _sections_to_json(sections),
                    "preset": preset,
                    "env_kwargs": env_kwargs,
                    "hrl_edu_version": _version(),
                    "commit": git_commit(),
                    "command": _command_line(algo, env_id, train_cfg, overrides, preset, env_kwargs),
                },
                indent=2,
            )
        )

    from tqdm.auto import tqdm

    writer = _tensorboard_writer(out)

    bar = tqdm(total=train_cfg.total_steps, initial=min(env_steps, train_cfg.total_steps), disable=not progress,
               desc=f"{algo} {train_cfg.env_id.split('/')[-1]} seed {train_cfg.seed}", unit="step")
    start = time.perf_counter()
    window: dict[str, list[float]] = defaultdict(list)
    while env_steps < train_cfg.total_steps:
        stats = agent.run_episode(env, train=True, seed=first_seed)
        first_seed = None
        env_steps += stats["steps"]
        episodes += 1
        bar.update(min(stats["steps"], max(0, train_cfg.total_steps - bar.n)))
        window["train_success_rate"].append(stats["is_success"])
        for k, v in stats.items():
            if k not in ("steps", "return", "is_success"):
                window[k].append(v)
        if env_steps >= next_eval or env_steps >= train_cfg.total_steps:
            row = {"env_steps": env_steps, "episodes": episodes}
            row.update(evaluate(agent, eval_env, train_cfg.eval_episodes, train_cfg.eval_seed))
            row["wall_s"] = round(wall_before + time.perf_counter() - start, 3)
            row.update({k: float(np.mean(v)) for k, v in window.items()})
            if hasattr(agent, "diagnostics"):  # per-level instruments (hrl_edu.diagnostics)
                row.update(agent.diagnostics())
            rows.append(row)
            window.clear()
            while next_eval <= env_steps:
                next_eval += train_cfg.eval_every
            _write_metrics(out / "metrics.csv", rows)
            if writer is not None:
                for k, v in row.items():
                    if k != "env_steps":
                        writer.add_scalar(k, v, env_steps)
                writer.flush()
            _atomic_torch_save({"agent": agent.state_dict(), "env_steps": env_steps}, out / "checkpoint.pt")
            _atomic_torch_save(
                {
                    "agent": agent.resume_state(),
                    "env_steps": env_steps,
                    "episodes": episodes,
                    "next_eval": next_eval,
                    "wall_s": row["wall_s"],
                    "env_rng": env.unwrapped.np_random.bit_generator.state,
                },
                out / "resume.pt",
            )
            bar.set_postfix(success=f"{row['eval_success_rate']:.2f}")
    bar.close()
    if writer is not None:
        writer.close()
    env.close()
    eval_env.close()
    return out


def _tensorboard_writer(out: Path):
    """A TensorBoard writer into ``out/tb`` when the ``tensorboard`` package is installed (optional), else None."""
    if os.environ.get("HRL_EDU_TENSORBOARD", "1") == "0":
        return None
    try:
        from torch.utils.tensorboard import SummaryWriter
    except ImportError:  # tensorboard not installed: metrics.csv is the record
        return None
    return SummaryWriter(log_dir=str(out / "tb"))


def _read_rows(out: Path) -> list[dict]:
    return read_metrics(out) if (out / "metrics.csv").exists() else []


def _version() -> str:
    from hrl_edu import __version__

    return __version__


def _command_line(algo, env_id, cfg: TrainConfig, overrides, preset, env_kwargs=None) -> str:
    parts = ["hrl-edu", "train", algo, env_id, "--steps", str(cfg.total_steps), "--seed", str(cfg.seed)]
    if preset:
        parts += ["--preset", preset]
    for k, v in (env_kwargs or {}).items():
        text = v if isinstance(v, str) and v.strip() == v and v else json.dumps(v, separators=(",", ":"))
        parts += ["--env-kwarg", f"{k}={text}"]
    for k, v in (overrides or {}).items():
        parts += ["--set", f"{k}={v}"]
    return " ".join(parts)


def evaluate_run(run_dir: str | Path, episodes: int = 20, seed: int = 12345, video: str | Path | None = None,
                 video_episodes: int = 1) -> dict:
    """Load a run from its directory and evaluate it greedily; optionally write an mp4 of the first episodes."""
    check_positive("episodes", episodes, "evaluation episodes")
    check_positive("video_episodes", video_episodes, "episodes in the video")
    run = load_run(run_dir)
    env = run.make_env(render_mode="rgb_array") if video else run.make_env()
    result = evaluate(run.agent, env, episodes, seed)
    if video:
        from hrl_edu import video as _video

        frames = []
        for i in range(video_episodes):
            def grab(markers, _env=env):
                contract(_env).set_markers(markers)
                frames.append(_env.render())

            run.agent.run_episode(env, train=False, seed=seed + i, on_step=grab)
        _video.write_mp4(frames, video, fps=env.metadata.get("render_fps", 20))
        result["video"] = str(video)
    env.close()
    return {"episodes": episodes, **result}
