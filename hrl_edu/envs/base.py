"""The goal-environment contract every hrl-edu task follows.

Observation (gymnasium-robotics convention)::

    {"observation": s, "achieved_goal": ag = f(s), "desired_goal": g}

Reward, vectorised over any leading axes (HER relabels whole batches in one call)::

    r(ag, g) = 0    if |ag_k - g_k| < threshold_k for every dimension k   (success)
             = -1   otherwise

The success test is per dimension, not a Euclidean norm, as in HAC's ``check_goals``.
``step`` returns ``reward == compute_reward(obs["achieved_goal"], obs["desired_goal"], info)``.

Hierarchies need a little more:

* ``subgoal_low`` / ``subgoal_high`` / ``subgoal_threshold``: the space a higher level
  proposes subgoals in, and when a subgoal counts as reached;
* ``project_to_subgoal(state)``: the state written in subgoal coordinates (vectorised);
* ``goal_to_xyz(goal)``: where to draw a goal or subgoal marker in the scene.
* optional ``subgoal_marker(subgoal, state)``: the goal-space point where a subgoal is drawn, for a
  subgoal space that is not the goal space's first coordinates (the ant's x-y subgoals).

``terminated`` (the task ended) and ``truncated`` (the time limit; added by gymnasium's
``TimeLimit`` wrapper) are never mixed: by default a goal env does *not* terminate on
success, like Fetch; pass ``terminate_on_success=True`` to end the episode there.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from hrl_edu import render as _render

ASSETS = Path(__file__).parent / "assets"


def success_reward(achieved, desired, threshold) -> np.ndarray:
    """Sparse reward ``-1 + 1[all_k |a_k - d_k| < thr_k]`` over the last axis (float32).

    Pure and vectorised: ``achieved`` and ``desired`` may have any matching leading shape.
    """
    achieved = np.asarray(achieved)
    desired = np.asarray(desired)
    if achieved.shape != desired.shape:
        raise ValueError(
            f"achieved_goal shape {achieved.shape} and desired_goal shape {desired.shape} must match"
        )
    if achieved.shape[-1:] != np.shape(threshold):
        raise ValueError(
            f"goals must have {np.shape(threshold)[0]} coordinates in the last axis; got shape {achieved.shape}"
        )
    reached = np.all(np.abs(achieved - desired) < threshold, axis=-1)
    return reached.astype(np.float32) - 1.0


def check_action(action, space) -> np.ndarray:
    """The action as float64 inside ``space``, or a ValueError naming it and the bounds.

    Not clipped silently: a learner must bound its own actions. Values within 1e-6 of a bound
    (float32 rounding) are accepted and clipped onto it.
    """
    a = np.asarray(action, dtype=np.float64)
    low, high = space.low, space.high
    if a.shape != low.shape:
        raise ValueError(f"action must have shape {low.shape}; got {a.shape}")
    if not (np.all(a >= low - 1e-6) and np.all(a <= high + 1e-6)):
        raise ValueError(f"action {a.tolist()} outside the action space [{low.tolist()}, {high.tolist()}]")
    return np.clip(a, low, high)


class MujocoGoalEnv(gym.Env):
    """Base class: a MuJoCo model, frame skip, dict observations, sparse goal reward, rendering.

    Subclasses set the spaces and thresholds in ``__init__`` and implement ``_get_state``,
    ``achieved_goal``, ``_sample_goal`` and ``_reset_state``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    #: number of physics steps per action
    frame_skip: int = 5
    goal_threshold: np.ndarray
    subgoal_low: np.ndarray
    subgoal_high: np.ndarray
    subgoal_threshold: np.ndarray

    def __init__(
        self,
        xml_file: str,
        render_mode: str | None = None,
        width: int = 320,
        height: int = 240,
        camera: str | int = -1,
        pretty: bool = False,
        terminate_on_success: bool = False,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} not supported; allowed: {self.metadata['render_modes']} or None")
        self.model = self._load_model(xml_file)
        self.data = mujoco.MjData(self.model)
        self.render_mode = render_mode
        self.width, self.height, self.camera, self.pretty = width, height, camera, pretty
        self.terminate_on_success = terminate_on_success
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / (self.model.opt.timestep * self.frame_skip))))
        self._renderer = None
        self._goal = None
        #: extra markers drawn at render time: list of (goal-space point, rgba)
        self._markers: list[tuple[np.ndarray, tuple]] = []

    def _load_model(self, xml_file: str) -> mujoco.MjModel:
        """Compile ``assets/<xml_file>``; a subclass may edit the model first (the ant's body variants)."""
        return mujoco.MjModel.from_xml_path(str(ASSETS / xml_file))

    # -- to implement -------------------------------------------------------------------------
    def _get_state(self) -> np.ndarray:
        raise NotImplementedError

    def achieved_goal(self, state: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _sample_goal(self) -> np.ndarray:
        raise NotImplementedError

    def _reset_state(self, goal: np.ndarray) -> None:
        raise NotImplementedError

    def project_to_subgoal(self, state: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def goal_to_xyz(self, goal: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    # -- the contract --------------------------------------------------------------------------
    def compute_reward(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """Sparse reward, vectorised over leading axes; 0 on success, -1 otherwise."""
        return success_reward(achieved_goal, desired_goal, self.goal_threshold)

    def compute_terminated(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """True where the goal is reached, if this env terminates on success (vectorised)."""
        done = self.compute_reward(achieved_goal, desired_goal, info) == 0.0
        return done & self.terminate_on_success

    def _obs(self) -> dict[str, np.ndarray]:
        s = self._get_state()
        return {"observation": s, "achieved_goal": self.achieved_goal(s), "desired_goal": self._goal.copy()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = options or {}
        unknown = set(options) - {"goal"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: ['goal']")
        if "goal" in options:
            goal = np.asarray(options["goal"], dtype=np.float64)
            space = self.observation_space["desired_goal"]
            if goal.shape != space.shape:
                raise ValueError(f"goal must have shape {space.shape}; got {goal.shape}")
            if not space.contains(goal):
                raise ValueError(f"goal {goal.tolist()} lies outside the goal space [{space.low}, {space.high}]")
        else:
            goal = self._sample_goal()
        mujoco.mj_resetData(self.model, self.data)
        self._goal = goal
        self._reset_state(goal)
        mujoco.mj_forward(self.model, self.data)
        self._markers = []
        obs = self._obs()
        return obs, {"is_success": float(self.compute_reward(obs["achieved_goal"], goal) == 0.0)}

    def step(self, action):
        if self._goal is None:
            raise RuntimeError("call reset() before step()")
        self.data.ctrl[:] = check_action(action, self.action_space)
        mujoco.mj_step(self.model, self.data, nstep=self.frame_skip)
        obs = self._obs()
        reward = float(success_reward(obs["achieved_goal"], self._goal, self.goal_threshold))
        success = reward == 0.0
        info = {"is_success": float(success)}
        terminated = bool(success and self.terminate_on_success)
        return obs, reward, terminated, False, info

    # -- rendering -----------------------------------------------------------------------------
    def set_markers(self, markers) -> None:
        """Markers to draw besides the desired goal: a list of (goal-space point, rgba) pairs.

        Use :func:`hrl_edu.render.level_rgba` for a subgoal's colour. ``None`` points are skipped.
        """
        self._markers = [(np.asarray(p, dtype=np.float64), tuple(c)) for p, c in markers if p is not None]

    def render(self):
        if self.render_mode != "rgb_array":
            raise ValueError(f"render() needs render_mode='rgb_array' at construction; this env has {self.render_mode!r}")
        if self._renderer is None:
            self._renderer = _render.make_renderer(self.model, self.width, self.height, self.pretty)
        r = self._renderer
        r.update_scene(self.data, camera=self.camera)
        size = self._marker_size()
        if self._goal is not None:
            _render.add_marker(r.scene, self.goal_to_xyz(self._goal), _render.GOAL_RGBA, size)
        for point, rgba in self._markers:
            _render.add_marker(r.scene, self.goal_to_xyz(point), rgba, size * 0.8)
        return r.render()

    def _marker_size(self) -> float:
        return float(np.max(self.goal_threshold))

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        super().close()


def box(low, high) -> spaces.Box:
    return spaces.Box(np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64), dtype=np.float64)
