"""A 7-DoF arm on a table: Reach a point, Push a block (the tasks of the HSAC-DCL paper).

The arm (``assets/arm7dof_robot.xml``) is our own design: shoulder yaw / pitch, upper-arm roll,
elbow pitch, forearm roll, wrist pitch / roll, about 0.83 m from the shoulder to the fingertip,
standing on a table whose top is at z = 0.4. Gravity on every link is cancelled (``gravcomp``)
and every joint has a stiff position servo, so the arm holds any posture it is sent.

**Actuation** (``control``), one action = 20 physics steps of 2 ms = 0.04 s:

* ``"ee"`` (default): ``a`` in [-1, 1]^3 moves the fingertip target by ``0.05 a`` metres (clipped
  to the workspace box ``EE_LOW``..``EE_HIGH``). One damped-least-squares step turns it into
  7 joint targets: position error plus keeping the fingertip pointing straight down, with a
  pull towards the home posture in the null space. All seven joints move. This is the
  Fetch-style Cartesian control that SAC + HER learns in minutes on a CPU.
* ``"joint"``: ``a`` in [-1, 1]^7 moves each joint target by ``0.05 a`` radians from the
  current angle (panda-gym's joint mode). Closer to the paper's "7-DoF arm", and slower to learn
  for flat SAC+HER (``experiments/arm_control/sweep.yaml``; the numbers are in experiments/arm_control/README.md).

**Sparse reward** (the hrl-edu convention, :mod:`hrl_edu.envs.base`): 0 when every coordinate
of the achieved goal is within the threshold of the desired goal, -1 otherwise. The paper's
"+1 for reaching, 0 otherwise" is this reward plus 1 (same optimal policies).

* ``ArmReach7DoF-v0`` (50 steps): goal = fingertip xyz, uniform in ``REACH_LOW``..``REACH_HIGH``
  (in front of the arm, 5-30 cm above the table); threshold 0.05 per coordinate. Observation:
  joint angles (7) | joint velocities (7, clipped to +-10 rad/s) | fingertip xyz (3) = 17.
  Subgoal space: fingertip xyz in the workspace box, threshold 0.05.
* ``ArmPush7DoF-v0`` (100 steps): a 5 cm, 0.5 kg block on the table; goal = block xy on the
  table, uniform in ``PUSH_LOW``..``PUSH_HIGH``; the block starts uniform in a smaller area,
  >= 0.1 from the goal; threshold 0.05 per coordinate. The arm has no gripper: the fingertip
  (or any link) must push the block. In ``"ee"`` mode the fingertip centre stays >= 0.43 (just
  above the table, at the block's mid-height). Observation: the 17 above | block xyz (3) |
  block Euler angles (3) | block - fingertip (3) | block linear velocity (3) | block angular
  velocity (3) = 32. Subgoal space (``subgoal``): ``"ee_block"`` (default) = fingertip xyz |
  block xy (5-D; what the staged "get behind the block, then push" subgoals need), or
  ``"block"`` = block xy (2-D). Thresholds 0.05.

``ee_pos()`` and ``block_pos()`` return the current fingertip and block positions.
"""

from __future__ import annotations

import mujoco
import numpy as np
from gymnasium import spaces

from hrl_edu.envs.base import MujocoGoalEnv, box, check_action

#: registered as hrl_edu/<name>: (entry point, max_episode_steps)
SPECS = {
    "ArmReach7DoF-v0": ("hrl_edu.envs.arm:ArmReach7DoFEnv", 50),
    "ArmPush7DoF-v0": ("hrl_edu.envs.arm:ArmPush7DoFEnv", 100),
}

CONTROLS = ("ee", "joint")
JOINTS = ("j1", "j2", "j3", "j4", "j5", "j6", "j7")
EE_STEP = 0.05  # metres per action in "ee" mode
JOINT_STEP = 0.05  # radians per action in "joint" mode
RAMP_CHUNKS = 5  # the joint targets move to their new values in 5 equal steps within an action
TABLE_TOP = 0.4
BLOCK_HALF = 0.025
#: fingertip target box in "ee" mode (= the subgoal box for the fingertip)
EE_LOW, EE_HIGH = np.array([0.2, -0.35, 0.43]), np.array([0.65, 0.35, 0.8])
REACH_LOW, REACH_HIGH = np.array([0.3, -0.25, 0.45]), np.array([0.6, 0.25, 0.7])
PUSH_LOW, PUSH_HIGH = np.array([0.3, -0.25]), np.array([0.6, 0.25])
BLOCK_START_LOW, BLOCK_START_HIGH = np.array([0.35, -0.2]), np.array([0.55, 0.2])
BLOCK_GOAL_GAP = 0.1
#: home postures (fingertip pointing down): Reach at (0.45, 0, 0.60), Push at (0.30, 0, 0.48)
HOME_REACH = np.array([0.0, 0.4835, 0.0, 1.6952, 0.0, 0.9629, 0.0])
HOME_PUSH = np.array([0.0, 0.4765, 0.0, 2.2552, 0.0, 0.4099, 0.0])
JOINT_NOISE = 0.02  # uniform +- noise on the home posture at reset
# bounds for observations (honest: values are clipped into them)
QVEL_MAX = 10.0
EE_BOUND_LOW, EE_BOUND_HIGH = np.array([-1.0, -1.0, -0.05]), np.array([1.0, 1.0, 1.6])
BLOCK_BOUND_LOW, BLOCK_BOUND_HIGH = np.array([-0.6, -1.0, -0.05]), np.array([1.4, 1.0, 1.5])
BLOCK_VEL_MAX, BLOCK_ANGVEL_MAX = 5.0, 30.0
# IK: orientation weight, damping, null-space gain
IK_ROT_WEIGHT, IK_DAMPING, IK_POSTURE_GAIN = 0.3, 0.05, 0.1
IK_MAX_DQ = 0.15  # radians: the largest joint-target change one action may ask for
SHOULDER = np.array([0.0, 0.0, 0.62])  # joint j2
TIP_LENGTH = 0.13  # wrist pitch axis (j6) to the fingertip centre
WRIST_REACH = 0.68  # < 0.70 = upper arm + forearm


class _ArmEnv(MujocoGoalEnv):
    frame_skip = 20  # 20 x 2 ms = 0.04 s per action, like Fetch
    home: np.ndarray

    def __init__(self, xml_file: str, control: str = "ee", **kwargs):
        if control not in CONTROLS:
            raise ValueError(f"control {control!r} unknown; allowed: {list(CONTROLS)}")
        kwargs.setdefault("camera", "view")
        super().__init__(xml_file, **kwargs)
        self.control = control
        m = self.model
        jids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in JOINTS]
        if any(int(m.jnt_type[j]) != int(mujoco.mjtJoint.mjJNT_HINGE) for j in jids):
            raise RuntimeError("the arm's joints must all be hinges")
        self._qadr = np.array([m.jnt_qposadr[j] for j in jids])
        self._dadr = np.array([m.jnt_dofadr[j] for j in jids])
        self._act = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in JOINTS])
        self.joint_low, self.joint_high = m.jnt_range[jids, 0].copy(), m.jnt_range[jids, 1].copy()
        self._ee = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "ee")
        self._jacp = np.zeros((3, m.nv))
        self._jacr = np.zeros((3, m.nv))
        n_act = 3 if control == "ee" else 7
        self.action_space = spaces.Box(-1.0, 1.0, shape=(n_act,), dtype=np.float32)
        self._arm_obs_low = np.concatenate([self.joint_low, np.full(7, -QVEL_MAX), EE_BOUND_LOW])
        self._arm_obs_high = np.concatenate([self.joint_high, np.full(7, QVEL_MAX), EE_BOUND_HIGH])

    # -- state -------------------------------------------------------------------------------
    def ee_pos(self) -> np.ndarray:
        """Fingertip centre (site ``ee``), world xyz."""
        return self.data.site_xpos[self._ee].copy()

    def joint_pos(self) -> np.ndarray:
        return self.data.qpos[self._qadr].copy()

    def _arm_state(self) -> np.ndarray:
        d = self.data
        s = np.concatenate([d.qpos[self._qadr], d.qvel[self._dadr], d.site_xpos[self._ee]])
        return np.clip(s, self._arm_obs_low, self._arm_obs_high)

    def set_joint_pos(self, q) -> None:
        """Place the arm at joint angles ``q`` (at rest, servos holding it) and update kinematics."""
        q = np.asarray(q, dtype=np.float64)
        if q.shape != (7,):
            raise ValueError(f"joint angles must have shape (7,); got {q.shape}")
        q = np.clip(q, self.joint_low, self.joint_high)
        self.data.qpos[self._qadr] = q
        self.data.qvel[self._dadr] = 0.0
        self.data.ctrl[self._act] = q
        mujoco.mj_forward(self.model, self.data)

    def _reset_arm(self) -> None:
        noise = self.np_random.uniform(-JOINT_NOISE, JOINT_NOISE, size=7)
        q = np.clip(self.home + noise, self.joint_low, self.joint_high)
        self.data.qpos[self._qadr] = q
        self.data.ctrl[self._act] = q

    # -- actuation ---------------------------------------------------------------------------
    def ik_targets(self, target) -> np.ndarray:
        """Joint targets that move the fingertip towards ``target`` (one damped-least-squares step).

        Task: fingertip position error, and its axis pointing straight down (weight
        ``IK_ROT_WEIGHT``); a pull towards the home posture acts in the remaining null space.
        """
        m, d = self.model, self.data
        mujoco.mj_jacSite(m, d, self._jacp, self._jacr, self._ee)
        q = d.qpos[self._qadr]
        axis = d.site_xmat[self._ee].reshape(3, 3)[:, 2]
        e = np.concatenate(
            [np.asarray(target) - d.site_xpos[self._ee], IK_ROT_WEIGHT * np.cross(axis, [0.0, 0.0, -1.0])]
        )
        J = np.vstack([self._jacp[:, self._dadr], IK_ROT_WEIGHT * self._jacr[:, self._dadr]])
        JJt = J @ J.T + IK_DAMPING**2 * np.eye(6)
        J_pinv = J.T @ np.linalg.solve(JJt, np.eye(6))
        dq = J_pinv @ e
        dq += (np.eye(7) - J_pinv @ J) @ (IK_POSTURE_GAIN * (self.home - q))
        biggest = np.abs(dq).max()
        if biggest > IK_MAX_DQ:  # near a singularity: keep the direction, cap the size
            dq *= IK_MAX_DQ / biggest
        return np.clip(q + dq, self.joint_low, self.joint_high)

    def _reachable(self, target) -> np.ndarray:
        """``target`` pulled in so that the wrist (0.13 above a downward fingertip) stays within
        ``WRIST_REACH`` of the shoulder: the elbow then never has to straighten (a singularity)."""
        w = np.asarray(target) + [0.0, 0.0, TIP_LENGTH] - SHOULDER
        r = np.linalg.norm(w)
        if r > WRIST_REACH:
            w *= WRIST_REACH / r
        return SHOULDER + w - [0.0, 0.0, TIP_LENGTH]

    def _ee_box(self) -> tuple[np.ndarray, np.ndarray]:
        return EE_LOW, EE_HIGH

    def step(self, action):
        if self._goal is None:
            raise RuntimeError("call reset() before step()")
        a = check_action(action, self.action_space)
        d = self.data
        if self.control == "ee":
            low, high = self._ee_box()
            target = self._reachable(np.clip(d.site_xpos[self._ee] + EE_STEP * a, low, high))
            ctrl = self.ik_targets(target)
        else:
            ctrl = np.clip(d.qpos[self._qadr] + JOINT_STEP * a, self.joint_low, self.joint_high)
        # Ramp the joint targets over the action instead of jumping: a jump makes the stiff servos
        # move in a burst (2-3x the mean speed) that kicks the block away.
        start = d.ctrl[self._act].copy()
        chunk = self.frame_skip // RAMP_CHUNKS
        for k in range(1, RAMP_CHUNKS + 1):
            d.ctrl[self._act] = start + (k / RAMP_CHUNKS) * (ctrl - start)
            mujoco.mj_step(self.model, d, nstep=chunk)
        obs = self._obs()
        reward = float(self.compute_reward(obs["achieved_goal"], self._goal))
        success = reward == 0.0
        return obs, reward, bool(success and self.terminate_on_success), False, {"is_success": float(success)}


class ArmReach7DoFEnv(_ArmEnv):
    """Bring the fingertip to a 3-D target (see module docstring)."""

    home = HOME_REACH

    def __init__(self, control: str = "ee", goal_threshold: float = 0.05, **kwargs):
        super().__init__("arm7dof.xml", control=control, **kwargs)
        self.goal_threshold = np.full(3, float(goal_threshold))
        self.subgoal_low, self.subgoal_high = EE_LOW.copy(), EE_HIGH.copy()
        self.subgoal_threshold = self.goal_threshold.copy()
        self.observation_space = spaces.Dict(
            {
                "observation": box(self._arm_obs_low, self._arm_obs_high),
                "achieved_goal": box(EE_BOUND_LOW, EE_BOUND_HIGH),
                "desired_goal": box(REACH_LOW, REACH_HIGH),
            }
        )

    def _get_state(self):
        return self._arm_state()

    def achieved_goal(self, state):
        return np.asarray(state)[..., 14:17].copy()

    def project_to_subgoal(self, state):
        return np.asarray(state)[..., 14:17].copy()

    def goal_to_xyz(self, goal):
        return np.asarray(goal, dtype=np.float64)[:3].copy()

    def _sample_goal(self):
        return self.np_random.uniform(REACH_LOW, REACH_HIGH)

    def _reset_state(self, goal):
        self._reset_arm()


class ArmPush7DoFEnv(_ArmEnv):
    """Push the block to a 2-D target on the table with the fingertip (see module docstring)."""

    home = HOME_PUSH
    SUBGOALS = ("ee_block", "block")

    def __init__(
        self, control: str = "ee", subgoal: str = "ee_block", goal_threshold: float = 0.05, **kwargs
    ):
        if subgoal not in self.SUBGOALS:
            raise ValueError(f"subgoal {subgoal!r} unknown; allowed: {list(self.SUBGOALS)}")
        super().__init__("arm7dof_push.xml", control=control, **kwargs)
        m = self.model
        self.subgoal = subgoal
        jb = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "block")
        if int(m.jnt_type[jb]) != int(mujoco.mjtJoint.mjJNT_FREE):
            raise RuntimeError("the block needs a free joint")
        self._bq, self._bd = int(m.jnt_qposadr[jb]), int(m.jnt_dofadr[jb])
        self._block = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "block")
        self.goal_threshold = np.full(2, float(goal_threshold))
        if subgoal == "ee_block":
            self.subgoal_low = np.concatenate([EE_LOW, EE_LOW[:2]])
            self.subgoal_high = np.concatenate([EE_HIGH, EE_HIGH[:2]])
            self.subgoal_threshold = np.full(5, float(goal_threshold))
        else:
            self.subgoal_low, self.subgoal_high = EE_LOW[:2].copy(), EE_HIGH[:2].copy()
            self.subgoal_threshold = self.goal_threshold.copy()
        rel = BLOCK_BOUND_HIGH - EE_BOUND_LOW
        self._obs_low = np.concatenate(
            [
                self._arm_obs_low,
                BLOCK_BOUND_LOW,
                np.full(3, -np.pi),
                -rel,
                np.full(3, -BLOCK_VEL_MAX),
                np.full(3, -BLOCK_ANGVEL_MAX),
            ]
        )
        self._obs_high = np.concatenate(
            [
                self._arm_obs_high,
                BLOCK_BOUND_HIGH,
                np.full(3, np.pi),
                rel,
                np.full(3, BLOCK_VEL_MAX),
                np.full(3, BLOCK_ANGVEL_MAX),
            ]
        )
        self.observation_space = spaces.Dict(
            {
                "observation": box(self._obs_low, self._obs_high),
                "achieved_goal": box(BLOCK_BOUND_LOW[:2], BLOCK_BOUND_HIGH[:2]),
                "desired_goal": box(PUSH_LOW, PUSH_HIGH),
            }
        )

    def block_pos(self) -> np.ndarray:
        """Block centre, world xyz."""
        return self.data.xpos[self._block].copy()

    def set_block_pos(self, xy) -> None:
        """Put the block at rest on the table at ``xy`` (axis-aligned) and update kinematics."""
        d = self.data
        d.qpos[self._bq : self._bq + 3] = [xy[0], xy[1], TABLE_TOP + BLOCK_HALF]
        d.qpos[self._bq + 3 : self._bq + 7] = [1.0, 0.0, 0.0, 0.0]
        d.qvel[self._bd : self._bd + 6] = 0.0
        mujoco.mj_forward(self.model, d)

    def _get_state(self):
        d = self.data
        arm = self._arm_state()
        pos = d.qpos[self._bq : self._bq + 3]
        euler = quat_to_euler(d.qpos[self._bq + 3 : self._bq + 7])
        s = np.concatenate([arm, pos, euler, pos - d.site_xpos[self._ee], d.qvel[self._bd : self._bd + 6]])
        return np.clip(s, self._obs_low, self._obs_high)

    def achieved_goal(self, state):
        return np.asarray(state)[..., 17:19].copy()

    def project_to_subgoal(self, state):
        state = np.asarray(state)
        if self.subgoal == "ee_block":
            return np.concatenate([state[..., 14:17], state[..., 17:19]], axis=-1)
        return state[..., 17:19].copy()

    def goal_to_xyz(self, goal):
        """A goal (block xy) is drawn on the table; an ``ee_block`` subgoal at its fingertip part."""
        goal = np.asarray(goal, dtype=np.float64)
        if goal.shape[-1] == 2:
            return np.array([goal[0], goal[1], TABLE_TOP + BLOCK_HALF])
        return goal[:3].copy()

    def _sample_goal(self):
        return self.np_random.uniform(PUSH_LOW, PUSH_HIGH)

    def _reset_state(self, goal):
        self._reset_arm()
        for _ in range(1000):
            xy = self.np_random.uniform(BLOCK_START_LOW, BLOCK_START_HIGH)
            if np.linalg.norm(xy - goal) >= BLOCK_GOAL_GAP:
                break
        d = self.data
        d.qpos[self._bq : self._bq + 3] = [xy[0], xy[1], TABLE_TOP + BLOCK_HALF]
        d.qpos[self._bq + 3 : self._bq + 7] = [1.0, 0.0, 0.0, 0.0]


def quat_to_euler(q) -> np.ndarray:
    """(w, x, y, z) unit quaternion -> (roll, pitch, yaw) in radians, xyz convention."""
    w, x, y, z = q
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.array([roll, pitch, yaw])
