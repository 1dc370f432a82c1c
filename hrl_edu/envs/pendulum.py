"""Goal-conditioned pendulum: HAC's swing-up-and-balance task (docs/reference.md section 1c).

Rebuilt from its facts (``assets/goal_pendulum.xml`` is our own): a hinge with damping 0.1, a
1 kg bob 0.5 m from the axis, torque +-2 N m, 2 ms physics steps, 10 per action (0.02 s).

* **Angle convention:** theta = 0 is upright, theta in (-pi, pi]; hanging down is +-pi.
* **Action** ``a`` in [-1, 1]: torque ``2 a`` N m (HAC's action bound +-2, rescaled to +-1).
* **Observation** ``[cos theta, sin theta, theta_dot]`` (theta_dot clipped to +-50, a bound the
  damped pendulum never reaches).
* **Goals** ``[theta, theta_dot]``; achieved = ``[theta, clip(theta_dot, +-15)]``. Training
  goals are uniform in +-16 degrees x +-0.6 rad/s (the desired-goal space); HAC's test goal
  ``[0, 0]`` (balanced upright) is ``reset(options={"goal": [0, 0]})``. Thresholds 9.5 degrees and
  0.6 rad/s per dimension, for goals and subgoals. The angle test is a plain difference, as in
  HAC (no wrap-around; it matters only far from upright, where no goal lies).
* **Subgoals** ``[theta, theta_dot]`` in ``[-pi, pi] x [-15, 15]``.
* **Start:** theta ~ U[pi/4, 7pi/4] (at least 45 degrees from upright), theta_dot ~ U(+-0.05).
* ``GoalPendulum-v0``: 1000 steps (HAC's single-level budget; its 2- and 3-level agents also
  get 1000 actions).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from hrl_edu.envs.base import MujocoGoalEnv, box

#: registered as hrl_edu/<name>: (entry point, max_episode_steps)
SPECS = {"GoalPendulum-v0": ("hrl_edu.envs.pendulum:GoalPendulumEnv", 1000)}

PIVOT_Z, POLE_LENGTH = 1.0, 0.5
GOAL_ANGLE, GOAL_SPEED = np.deg2rad(16.0), 0.6  # training goals: +- these
THRESHOLD = np.array([np.deg2rad(9.5), 0.6])
SPEED_MAX = 15.0  # achieved goal and subgoal bound on theta_dot
OBS_SPEED_MAX = 50.0


def wrap_angle(theta):
    """Angle(s) mapped to (-pi, pi]."""
    theta = np.asarray(theta, dtype=np.float64)
    return np.pi - np.mod(np.pi - theta, 2 * np.pi)


class GoalPendulumEnv(MujocoGoalEnv):
    """Swing the pendulum up and hold it at a goal angle and speed (see module docstring)."""

    frame_skip = 10

    def __init__(self, **kwargs):
        kwargs.setdefault("camera", "view")
        super().__init__("goal_pendulum.xml", **kwargs)
        self.goal_threshold = THRESHOLD.copy()
        self.subgoal_low, self.subgoal_high = np.array([-np.pi, -SPEED_MAX]), np.array([np.pi, SPEED_MAX])
        self.subgoal_threshold = THRESHOLD.copy()
        self.observation_space = spaces.Dict(
            {
                "observation": box([-1.0, -1.0, -OBS_SPEED_MAX], [1.0, 1.0, OBS_SPEED_MAX]),
                "achieved_goal": box(self.subgoal_low, self.subgoal_high),
                "desired_goal": box([-GOAL_ANGLE, -GOAL_SPEED], [GOAL_ANGLE, GOAL_SPEED]),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)

    def angle(self) -> float:
        """The pole's angle from upright, in (-pi, pi]."""
        return float(wrap_angle(self.data.qpos[0]))

    def set_state(self, theta: float, theta_dot: float = 0.0) -> None:
        """Place the pole (for hand-made states in tests and tutorials)."""
        import mujoco

        self.data.qpos[0] = wrap_angle(theta)
        self.data.qvel[0] = theta_dot
        mujoco.mj_forward(self.model, self.data)

    def _get_state(self):
        th, w = self.data.qpos[0], self.data.qvel[0]
        return np.array([np.cos(th), np.sin(th), np.clip(w, -OBS_SPEED_MAX, OBS_SPEED_MAX)])

    def achieved_goal(self, state):
        state = np.asarray(state)
        theta = np.arctan2(state[..., 1], state[..., 0])
        return np.stack([theta, np.clip(state[..., 2], -SPEED_MAX, SPEED_MAX)], axis=-1)

    def project_to_subgoal(self, state):
        return self.achieved_goal(state)

    def goal_to_xyz(self, goal):
        """Where the bob would be at the goal's angle."""
        theta = float(np.asarray(goal)[0])
        return np.array([POLE_LENGTH * np.sin(theta), 0.0, PIVOT_Z + POLE_LENGTH * np.cos(theta)])

    def _marker_size(self) -> float:
        return 0.06

    def _sample_goal(self):
        return self.np_random.uniform([-GOAL_ANGLE, -GOAL_SPEED], [GOAL_ANGLE, GOAL_SPEED])

    def _reset_state(self, goal):
        self.data.qpos[0] = wrap_angle(self.np_random.uniform(np.pi / 4, 7 * np.pi / 4))
        self.data.qvel[0] = self.np_random.uniform(-0.05, 0.05)
