"""Reading the goal-env contract through a chain of wrappers.

``gymnasium.make`` wraps every env (``TimeLimit``, ``OrderEnforcing``, ...), and an adapter such as
:class:`hrl_edu.envs.adapter.GoalEnvAdapter` adds the contract in a wrapper of its own. So the
learners must not read the contract from ``env.unwrapped`` alone (that would skip the adapter):

>>> c = contract(env)                     # doctest: +SKIP
>>> c.compute_reward(ag, g, None)         # the outermost layer that defines it answers

Each name is looked up from the outside in, and the first layer that defines it wins; a wrapper
that defines ``compute_reward`` therefore replaces the one of the env it wraps. A name no layer
defines raises an ``AttributeError`` that names the layers searched and how to add the contract.
"""

from __future__ import annotations

import gymnasium as gym

#: what the package reads from a goal env, beyond the gymnasium API (see hrl_edu/envs/base.py)
CONTRACT = (
    "compute_reward",
    "terminate_on_success",
    "goal_threshold",
    "subgoal_low",
    "subgoal_high",
    "subgoal_threshold",
    "project_to_subgoal",
    "goal_to_xyz",
    "set_markers",
)


def wrapper_chain(env: gym.Env) -> list:
    """The layers of ``env`` from the outermost wrapper to the unwrapped env."""
    layers, seen = [], set()
    while True:
        if id(env) in seen:  # a wrapper that wraps itself would loop forever
            raise ValueError(f"the wrapper chain of {env!r} contains a cycle")
        seen.add(id(env))
        layers.append(env)
        inner = getattr(env, "env", None) if isinstance(env, gym.Wrapper) else None
        if inner is None:
            return layers
        env = inner


class Contract:
    """A read-only view of ``env``'s contract: attribute access walks the wrapper chain.

    ``hasattr(contract(env), "subgoal_low")`` says whether any layer defines it, so the checks
    written for a bare env (``hasattr``, ``getattr(..., default)``) work unchanged.
    """

    __slots__ = ("env", "label", "_layers")

    def __init__(self, env: gym.Env):
        layers = wrapper_chain(env)
        object.__setattr__(self, "env", env)
        object.__setattr__(self, "_layers", layers)
        names = [type(layer).__name__ for layer in layers]
        label = names[-1] if len(names) == 1 else f"{names[-1]} (in {' > '.join(names[:-1])})"
        object.__setattr__(self, "label", label)

    def __getattr__(self, name: str):
        if name.startswith("__"):
            raise AttributeError(name)
        for layer in self._layers:
            # Wrappers of gymnasium >= 1.0 do not forward attributes, so hasattr asks this layer alone.
            if hasattr(layer, name):
                return getattr(layer, name)
        raise AttributeError(
            f"{self.label} has no {name!r} in any layer of its wrapper chain; a gymnasium goal env gets the "
            "hrl-edu contract from hrl_edu.envs.GoalEnvAdapter(env, ...)"
        )

    def __setattr__(self, name, value):
        raise AttributeError("the contract view is read-only; set attributes on the env itself")

    def __repr__(self) -> str:
        return f"Contract({self.label})"


def contract(env: gym.Env) -> Contract:
    """The contract of ``env`` read through its wrappers (see the module docstring)."""
    if isinstance(env, Contract):
        return env
    return Contract(env)
