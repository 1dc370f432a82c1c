"""UR5 Reacher: put a UR5-like arm's three big joints at goal angles (HAC, Levy et al. 2019).

The arm (``assets/ur5.xml``) has three actuated hinges: shoulder pan, shoulder lift, elbow.
Its actuators are HAC's ``general`` actuators, gain 10 and bias ``0 0 -10`` on the joint
*velocity*: force = 10 (a - q_dot), so an action is a commanded joint speed (rad/s) within
``[-3.15, 3.15] x [-5, 5] x [-3.15, 3.15]`` (the XML's ctrlrange). Gravity acts on the arm, so
staying still at a raised pose takes a small non-zero action. Each action lasts 15 physics
steps of 0.002 s (MuJoCo's default timestep), i.e. 0.03 s.

* State ``s = [q1, q2, q3, q1_dot, q2_dot, q3_dot]`` (joint angles in rad, speeds in rad/s).
* End goal = the joint angles, with HAC's ``bound_angle``: ``sign(q) (|q| mod 2 pi)``
  (the identity inside the joint limits); goal space [-pi, pi] x [-pi/4, 0] x [-pi/4, pi/4].
  Shoulder lift and elbow *raise* the arm when negative (see the XML's conventions).
* Threshold 10 degrees per joint (per dimension, not Euclidean).
* Subgoal = angles || speeds clipped to +-4; bounds +-2 pi / +-4; thresholds 10 degrees / 2 rad/s.
* Start: q1 ~ U(-pi/8, pi/8), q2 and q3 fixed at HAC's values (0.0032, -0.128), at rest.
* Episode: 600 actions (18 s), HAC's ``10^2 * 6``.

Goal sampling is rejection sampling, as the brief states it: "rejection-sampled (|q1| > pi/4,
forearm z > 0.05, wrist z > 0.15)". We read the parenthesis as the conditions a goal must
*meet* to be kept: its pan angle is more than 45 degrees away from straight ahead (so the
start, |q1| <= pi/8, is always at least 22.5 degrees from it), the forearm's start (the elbow)
is more than 0.05 above the floor and the wrist more than 0.15 above it, measured by forward
kinematics in the model. (With this arm's shoulder 0.089 above the floor and q2 <= 0 the elbow
rule always holds; the wrist rule removes goals that point the forearm down too steeply.)
``reset(options={"goal": g})`` accepts any ``g`` in the goal box, also ones the sampler would
reject.

``variant="chac"`` switches to CHAC's UR5 (``wtm_envs/mujoco/ur5``): gains 100 / 100 / 50
(bias -100 / -100 / -50), 20 physics steps per action (0.04 s), end-goal thresholds
5 deg / (3 - i) = [1.67, 2.5, 5] degrees, and actions bounded to [-1, 1]^3 (CHAC's EnvWrapper
overrides the action bounds with ones; the command is still a joint speed in rad/s, so the
arm is slower). Subgoal thresholds stay HAC's (the reference gives no others). The damping,
masses and time limit (600, set at registration: pass ``max_episode_steps=`` to ``gym.make``
for CHAC's 100) are shared.

``goal_to_xyz`` draws a goal (or the angle part of a subgoal) where the hand would be at those
angles: forward kinematics in a scratch ``MjData``, reading the ``ee`` site.
"""

from __future__ import annotations

import mujoco
import numpy as np
from gymnasium import spaces

from hrl_edu.envs.base import MujocoGoalEnv, box

#: registered as hrl_edu/<name>: (entry point, max_episode_steps)
SPECS = {"UR5Reacher-v0": ("hrl_edu.envs.ur5:UR5ReacherEnv", 600)}

GOAL_LOW = np.array([-np.pi, -np.pi / 4, -np.pi / 4])
GOAL_HIGH = np.array([np.pi, 0.0, np.pi / 4])
#: HAC's fixed start for shoulder lift and elbow (the pan angle is drawn from U(+-pi/8))
INITIAL_LIFT_ELBOW = (3.22757851e-03, -1.27944547e-01)
START_PAN = np.pi / 8
#: the sampler keeps goals with |q1| > MIN_GOAL_PAN, elbow z > MIN_ELBOW_Z and wrist z > MIN_WRIST_Z
MIN_GOAL_PAN, MIN_ELBOW_Z, MIN_WRIST_Z = np.pi / 4, 0.05, 0.15
SUBGOAL_V_MAX = 4.0

#: the two variants: actuator gains, physics steps per action, end-goal thresholds (degrees), action bound
VARIANTS = {
    "levy": {
        "gains": (10.0, 10.0, 10.0),
        "frame_skip": 15,
        "threshold_deg": (10.0, 10.0, 10.0),
        "action_bound": None,
    },
    "chac": {
        "gains": (100.0, 100.0, 50.0),
        "frame_skip": 20,
        "threshold_deg": (5 / 3, 2.5, 5.0),
        "action_bound": 1.0,
    },
}


def bound_angle(q) -> np.ndarray:
    """HAC's angle bound: ``sign(q) (|q| mod 2 pi)``, into (-2 pi, 2 pi), vectorised."""
    return np.fmod(np.asarray(q, dtype=np.float64), 2 * np.pi)


class UR5ReacherEnv(MujocoGoalEnv):
    """Move the UR5-like arm's three joints to goal angles (see the module docstring).

    Parameters
    ----------
    variant:
        ``"levy"`` (default, HAC's paper code) or ``"chac"`` (CHAC's gains, substeps,
        thresholds and [-1, 1] action bounds).
    """

    VARIANTS = tuple(VARIANTS)
    frame_skip = 15

    def __init__(self, variant: str = "levy", **kwargs):
        if variant not in VARIANTS:
            raise ValueError(f"variant={variant!r} unknown; allowed: {', '.join(map(repr, VARIANTS))}")
        self.variant = variant
        cfg = VARIANTS[variant]
        self.frame_skip = cfg["frame_skip"]  # before the base reads it for render_fps
        kwargs.setdefault("camera", "front")
        super().__init__("ur5.xml", **kwargs)
        m = self.model
        gains = np.asarray(cfg["gains"])
        m.actuator_gainprm[:, 0] = gains
        m.actuator_biasprm[:, :3] = 0.0
        m.actuator_biasprm[:, 2] = -gains
        self._fk = mujoco.MjData(m)  # scratch data for forward kinematics (goal markers, sampling)
        self._site = {name: m.site(name).id for name in ("elbow", "wrist", "ee")}

        self.goal_threshold = np.deg2rad(np.asarray(cfg["threshold_deg"]))
        angle_thr = np.deg2rad(10.0)
        self.subgoal_low = np.concatenate([np.full(3, -2 * np.pi), np.full(3, -SUBGOAL_V_MAX)])
        self.subgoal_high = -self.subgoal_low
        self.subgoal_threshold = np.array([angle_thr] * 3 + [2.0] * 3)
        inf = np.inf
        self.observation_space = spaces.Dict(
            {
                "observation": box(np.full(6, -inf), np.full(6, inf)),
                "achieved_goal": box(np.full(3, -2 * np.pi), np.full(3, 2 * np.pi)),
                "desired_goal": box(GOAL_LOW, GOAL_HIGH),
            }
        )
        if cfg["action_bound"] is None:
            low, high = m.actuator_ctrlrange[:, 0], m.actuator_ctrlrange[:, 1]
        else:
            b = cfg["action_bound"]
            low, high = np.full(3, -b), np.full(3, b)
        self.action_space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)

    # -- state and goals -----------------------------------------------------------------------
    def _get_state(self):
        return np.concatenate([self.data.qpos, self.data.qvel])

    def achieved_goal(self, state):
        return bound_angle(np.asarray(state)[..., :3])

    def project_to_subgoal(self, state):
        """``bound_angle(q) || clip(q_dot, +-4)``, vectorised over leading axes."""
        s = np.asarray(state)
        return np.concatenate(
            [bound_angle(s[..., :3]), np.clip(s[..., 3:6], -SUBGOAL_V_MAX, SUBGOAL_V_MAX)], axis=-1
        )

    def site_positions(self, angles) -> dict[str, np.ndarray]:
        """World positions of the ``elbow``, ``wrist`` and ``ee`` sites at joint ``angles`` (FK)."""
        self._fk.qpos[:] = np.asarray(angles, dtype=np.float64)[:3]
        mujoco.mj_kinematics(self.model, self._fk)
        return {name: self._fk.site_xpos[i].copy() for name, i in self._site.items()}

    def goal_to_xyz(self, goal):
        """Where the hand (``ee`` site) would be with the joints at ``goal[:3]``."""
        return self.site_positions(goal)["ee"]

    def goal_is_feasible(self, goal) -> bool:
        """The sampler's acceptance rule: |q1| > pi/4, elbow z > 0.05 and wrist z > 0.15."""
        p = self.site_positions(goal)
        return bool(
            abs(goal[0]) > MIN_GOAL_PAN and p["elbow"][2] > MIN_ELBOW_Z and p["wrist"][2] > MIN_WRIST_Z
        )

    def _sample_goal(self):
        while True:  # about 5 draws in 8 are kept
            goal = self.np_random.uniform(GOAL_LOW, GOAL_HIGH)
            if self.goal_is_feasible(goal):
                return goal

    def _reset_state(self, goal):
        self.data.qpos[0] = self.np_random.uniform(-START_PAN, START_PAN)
        self.data.qpos[1:3] = INITIAL_LIFT_ELBOW
        self.data.qvel[:] = 0.0

    def _marker_size(self) -> float:
        return 0.05  # a hand-sized ball (the threshold is an angle, not a length)
