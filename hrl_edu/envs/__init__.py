"""Goal-conditioned MuJoCo tasks, registered with gymnasium as ``hrl_edu/<Name>-v0``.

>>> import gymnasium as gym, hrl_edu
>>> env = gym.make("hrl_edu/PointFourRooms-v0", render_mode="rgb_array")

:func:`make` is ``gymnasium.make`` with a clearer error for an unknown id, and with gymnasium-robotics
tasks (``PointMaze_UMaze-v3``, ``AntMaze_UMaze-v5``, ``FetchReach-v4``, ...) registered on demand and
wrapped in :class:`GoalEnvAdapter`. The learners read the contract with :func:`contract`, which walks
the wrapper chain.
"""

from __future__ import annotations

import difflib

import gymnasium as gym

from hrl_edu.envs import robotics
from hrl_edu.envs.adapter import GoalEnvAdapter
from hrl_edu.envs.base import MujocoGoalEnv, success_reward
from hrl_edu.envs.contract import contract, wrapper_chain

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


def env_kwargs(env_id: str) -> list[str] | None:
    """The keyword arguments ``make(env_id, ...)`` accepts: the env's constructors' and ``gymnasium.make``'s.

    ``None`` when a constructor takes ``**kwargs`` that go nowhere we can see (anything may then be right).
    """
    import inspect

    names: list[str] = []
    creator = gym.spec(env_id).entry_point
    if isinstance(creator, str):
        creator = gym.envs.registration.load_env_creator(creator)
    # Each __init__ up the MRO while it forwards **kwargs to the next one.
    for cls in inspect.getmro(creator) if inspect.isclass(creator) else (creator,):
        init = cls.__init__ if inspect.isclass(cls) else cls
        if init is object.__init__:
            break
        params = inspect.signature(init).parameters.values()
        # only those with a default: the others are filled in by the subclass (e.g. the model's xml file)
        names += [p.name for p in params if p.name not in names and p.default is not p.empty
                  and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
        if not any(p.kind is p.VAR_KEYWORD for p in params):
            break
    else:
        return None
    own = [p for p in inspect.signature(gym.make).parameters if p not in ("id", "kwargs")]
    return names + [p for p in own if p not in names]


def _check_kwargs(env_id: str, kwargs: dict) -> None:
    allowed = env_kwargs(env_id)
    unknown = sorted(set(kwargs) - set(allowed)) if allowed is not None else []
    if unknown:
        raise ValueError(f"{env_id} has no keyword argument {', '.join(map(repr, unknown))}; "
                         f"its keyword arguments: {', '.join(allowed)}")


def make(env_id: str, adapter: dict | None = None, **kwargs) -> gym.Env:
    """``gymnasium.make`` that accepts ``Name-v0`` or ``hrl_edu/Name-v0`` and names the allowed ids.

    A gymnasium-robotics id (registered here on first use when the package is installed) comes back
    wrapped in :class:`GoalEnvAdapter`; ``adapter`` holds that adapter's keyword arguments (e.g.
    ``{"subgoal_threshold": 0.3}``), the other keyword arguments go to ``gymnasium.make``.
    """
    if env_id in ENV_SPECS:
        env_id = f"hrl_edu/{env_id}"
    if env_id not in gym.registry and robotics.available():
        robotics.register()
    if env_id not in gym.registry:
        close = difflib.get_close_matches(env_id, env_ids() + list(gym.registry), n=3)
        hint = f" Did you mean {', '.join(close)}?" if close else ""
        extra = "" if robotics.available() else (
            " gymnasium-robotics ids (PointMaze_UMaze-v3, FetchReach-v4, ...) need pip install -e \".[robotics]\"."
        )
        raise ValueError(
            f"unknown env id {env_id!r}.{hint} hrl-edu envs: {', '.join(env_ids())}; "
            f"any registered gymnasium id with a dict goal observation also works.{extra}"
        )
    if env_id.startswith("hrl_edu/"):  # our envs' constructors name every argument; others may route **kwargs anywhere
        _check_kwargs(env_id, kwargs)
    if robotics.available() and "gymnasium_robotics" in str(gym.spec(env_id).entry_point):
        robotics.register()  # the Fetch fix, also for an id registered before hrl_edu was imported
        return GoalEnvAdapter(gym.make(env_id, **kwargs), **(adapter or {}))
    if adapter is not None:
        return GoalEnvAdapter(gym.make(env_id, **kwargs), **adapter)
    return gym.make(env_id, **kwargs)


_register()

__all__ = ["MujocoGoalEnv", "GoalEnvAdapter", "contract", "wrapper_chain", "success_reward", "make", "env_ids", "ENV_SPECS"]
