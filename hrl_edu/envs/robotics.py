"""gymnasium-robotics tasks (mazes, Fetch) in hrl-edu: registration, a mujoco fix, the tasks' own facts.

Needs the ``robotics`` extra (``pip install -e ".[robotics]"``). :func:`hrl_edu.envs.make` calls
:func:`register` when it meets an id it does not know, and wraps every gymnasium-robotics env in
:class:`hrl_edu.envs.adapter.GoalEnvAdapter` with the facts :func:`task_facts` reads from the task.

**The Fetch / mujoco >= 3.12 fix.** gymnasium-robotics 1.4.2 checks joint types in
``gymnasium_robotics/utils/mujoco_utils.py`` with ``assert joint_type in (mjJNT_HINGE, mjJNT_SLIDE)``,
where ``joint_type`` is a numpy integer read from ``model.jnt_type``. From mujoco 3.12 on, the members
of the ``mjtJoint`` enum no longer compare equal to numpy integers when the enum is on the left of
``==``, which is the side ``in`` compares from, so every Fetch task fails to load with an
``AssertionError``. :func:`fix_joint_type_comparison` hands that one module a view of ``mujoco`` whose
``mjtJoint`` members are plain ``int`` (every other name is the real mujoco's), so its joint-type tests
compare int with int. It changes nothing on disk, nothing outside that module, and only when the
comparison is broken: the user's mujoco is not pinned down.
"""

from __future__ import annotations

import importlib.util
import types

import numpy as np

#: how a maze reports success: gymnasium-robotics' mazes reward distance <= 0.45 (hard-coded there)
MAZE_THRESHOLD = 0.45


def available() -> bool:
    """Is gymnasium-robotics installed?"""
    return importlib.util.find_spec("gymnasium_robotics") is not None


def joint_types_compare_broken() -> bool:
    """True when ``mjtJoint`` members fail ``in`` against numpy ints (mujoco >= 3.12)."""
    import mujoco

    hinge = mujoco.mjtJoint.mjJNT_HINGE
    return np.int32(int(hinge)) not in (hinge,)


class _IntJointMujoco(types.ModuleType):
    """``mujoco`` as one module sees it: ``mjtJoint`` holds ints, every other name is forwarded."""

    def __init__(self, real):
        super().__init__(real.__name__, real.__doc__)
        self._real = real
        names = [n for n in dir(real.mjtJoint) if n.startswith("mjJNT_")]
        self.mjtJoint = types.SimpleNamespace(**{n: int(getattr(real.mjtJoint, n)) for n in names})

    def __getattr__(self, name):  # only called for names not set above: the real module answers
        return getattr(self._real, name)


def fix_joint_type_comparison() -> bool:
    """Apply the Fetch fix of the module docstring if it is needed; returns whether it is in place."""
    if not joint_types_compare_broken():
        return False
    from gymnasium_robotics.utils import mujoco_utils

    if not isinstance(mujoco_utils.mujoco, _IntJointMujoco):
        mujoco_utils.mujoco = _IntJointMujoco(mujoco_utils.mujoco)
    return True


def register() -> None:
    """Register gymnasium-robotics' ids with gymnasium (and apply the Fetch fix); ImportError if absent."""
    if not available():
        raise ImportError(
            "gymnasium-robotics is not installed: pip install -e \".[robotics]\" (or pip install gymnasium-robotics)"
        )
    import gymnasium as gym
    import gymnasium_robotics

    gym.register_envs(gymnasium_robotics)
    fix_joint_type_comparison()


def is_robotics(env) -> bool:
    """Is ``env`` (possibly wrapped) a gymnasium-robotics task?"""
    return type(env.unwrapped).__module__.startswith("gymnasium_robotics.")


def task_facts(env) -> dict:
    """What the adapter needs and the task knows: subgoal bounds, threshold, marker height.

    Mazes: the square inside the outer wall, threshold 0.45 (their success radius). Fetch: the box the
    goals are sampled from (the initial gripper position + target offset +- target range in every
    coordinate) and ``distance_threshold``. Other tasks: ``{}`` (the adapter then asks for them).
    """
    u = env.unwrapped
    maze = getattr(u, "maze", None)
    if maze is not None and hasattr(maze, "x_map_center"):
        s = maze.maze_size_scaling
        half = np.array([maze.x_map_center - s, maze.y_map_center - s])
        return {"low": -half, "high": half, "threshold": MAZE_THRESHOLD, "marker_z": 0.5 * s * maze.maze_height}
    if hasattr(u, "initial_gripper_xpos") and hasattr(u, "target_range"):
        centre = np.asarray(u.initial_gripper_xpos[:3], np.float64) + np.asarray(u.target_offset, np.float64)
        r = float(u.target_range)
        return {"low": centre - r, "high": centre + r, "threshold": float(u.distance_threshold)}
    return {}
