"""What the loop asks of an algorithm and of an env: :class:`AlgoSpec`, :class:`TrainConfig`, the goal-env checks and
``--set key=value`` overrides.

An *algorithm* is an :class:`AlgoSpec`: ``defaults(env, preset)`` returns its config sections (name -> dataclass),
``build(env, sections, seed)`` its agent. An *agent* plays episodes (``run_episode(env, train, seed, on_step)``)
and saves itself (``state_dict``, ``resume_state`` and their loaders); :mod:`hrl_edu.train` needs nothing else.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Callable
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from hrl_edu import her
from hrl_edu.envs.contract import contract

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
    torch_threads: int | None = None
    """torch intra-op threads; None = the cores this process is given (:func:`default_torch_threads`: a sweep
    worker gets 1, a run training alone all its CPUs). The thread count does not change a CPU run's results
    (``tests/test_ant_speed.py``)."""

    def __post_init__(self):
        # zero or negative counts would train nothing, evaluate nothing, or (eval_every) never leave the loop
        for name, what in (("total_steps", "env steps of training"), ("eval_every", "env steps between evaluations"),
                           ("eval_episodes", "episodes per evaluation"), ("torch_threads", "torch threads")):
            if name != "torch_threads" or self.torch_threads is not None:
                check_positive(name, getattr(self, name), what)


def default_torch_threads() -> int:
    """``OMP_NUM_THREADS`` when set (sweep workers set 1), else the CPUs this process may run on."""
    import os

    env = os.environ.get("OMP_NUM_THREADS", "")
    if env.isdigit() and int(env) >= 1:
        return int(env)
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # macOS, Windows
        return os.cpu_count() or 1


def check_positive(name: str, value, what: str) -> None:
    """ValueError naming ``name``, its value and what is allowed unless ``value`` is an int >= 1."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1 ({what}); got {value!r}")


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


def dims(env: gym.Env) -> tuple[int, int, int]:
    s = env.observation_space
    return s["observation"].shape[0], s["desired_goal"].shape[0], env.action_space.shape[0]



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

