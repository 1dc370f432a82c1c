"""Goal-conditioned MuJoCo tasks, registered with gymnasium as ``hrl_edu/<Name>-v0``.

>>> import gymnasium as gym, hrl_edu
>>> env = gym.make("hrl_edu/PointFourRooms-v0", render_mode="rgb_array")

:func:`make` is ``gymnasium.make`` with a clearer error for an unknown id.
"""

from __future__ import annotations

import difflib

import gymnasium as gym

from hrl_edu.envs.base import MujocoGoalEnv, success_reward

#: modules of this package that define ``SPECS = {name: (entry point, max_episode_steps)}``
_FAMILIES = ("point", "ant", "ur5", "causal", "arm", "pendulum")


def _collect_specs() -> dict[str, tuple[str, int]]:
    import importlib

    specs: dict[str, tuple[str, int]] = {}
    for family in _FAMILIES:
        try:
            module = importlib.import_module(f"hrl_edu.envs.{family}")
        except ModuleNotFoundError as exc:
            if exc.name != f"hrl_edu.envs.{family}":
                raise
            continue
        specs.update(module.SPECS)
    return specs


#: name -> (entry point, max_episode_steps), gathered from the env family modules
ENV_SPECS = _collect_specs()


def _register() -> None:
    for name, (entry, steps) in ENV_SPECS.items():
        env_id = f"hrl_edu/{name}"
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry, max_episode_steps=steps)


def env_ids() -> list[str]:
    """All hrl-edu env ids."""
    return [f"hrl_edu/{name}" for name in ENV_SPECS]


def make(env_id: str, **kwargs) -> gym.Env:
    """``gymnasium.make`` that accepts ``Name-v0`` or ``hrl_edu/Name-v0`` and names the allowed ids."""
    if env_id in ENV_SPECS:
        env_id = f"hrl_edu/{env_id}"
    if env_id not in gym.registry:
        close = difflib.get_close_matches(env_id, env_ids() + list(gym.registry), n=3)
        hint = f" Did you mean {', '.join(close)}?" if close else ""
        raise ValueError(
            f"unknown env id {env_id!r}.{hint} hrl-edu envs: {', '.join(env_ids())}; "
            "any registered gymnasium id with a dict goal observation also works."
        )
    return gym.make(env_id, **kwargs)


_register()

__all__ = ["MujocoGoalEnv", "success_reward", "make", "env_ids", "ENV_SPECS"]
