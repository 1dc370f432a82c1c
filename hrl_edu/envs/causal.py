"""Causal Dependency: press the button(s) first, then the caged goal can be reached.

A simplified, faithful rebuild of CHAC's causal-dependency task (docs/reference.md section 1d);
the model (``assets/causal_dependency.xml``) is our own.

* **Scene.** A table (``table0``, centre (0.922, 0.25, 0.25), half-size 0.35 x 0.35 x 0.25,
  top at z = 0.5); a vertical rod hovering at a fixed height; a red goal cylinder ``object0``
  under a glass cage on a vertical hinge (range [-2, 0]); ``n_buttons`` white buttons (never the blue of a subgoal marker).
* **Action** ``a`` in [-1, 1]^2: the rod's mocap target moves to ``rod_xy + 0.05 a`` (clipped to
  the rod's area, table centre +- 0.25); a ``connect`` constraint pulls the rod there during the
  20 physics steps (2 ms each, so one action lasts 0.04 s). z never changes.
* **Buttons.** After each action, every unpressed button whose centre is within 0.041 (xy
  distance) of the rod becomes pressed and turns green. When all are pressed the cage swings
  open: the hinge jumps to -1.99 rad, held there by an equality constraint.
* **Why success is impossible before that: physics.** While closed, the cage is held shut by an
  equality constraint and its glass collides with the rod, so the rod's centre stays at least
  0.05 + 0.015 = 0.065 from object0 in x or y (minus a few mm of soft-contact give), far beyond
  the 0.041 threshold. The reward itself stays a pure function of (achieved, desired) goals, as
  HER needs. Once open, the glass stops colliding (it is out of the way; this also avoids the
  jump knocking the rod).
* **Goals.** desired = object0 xy, uniform in table xy +- 0.2; achieved = rod xy; threshold
  0.041 per dimension. Subgoal space = goal space (table xy +- 0.2), same threshold.
* **Placement** (under the reset seed): buttons uniform in the goal area, >= 0.15 from object0
  and >= 0.1 from each other; the rod starts uniform in the same area, >= 0.12 from object0 and
  >= 0.08 from every button.
* **Observation** (simplified from CHAC's): rod xyz (3) | object0 xyz (3) | button xyz (3n) |
  button pressed flags (n) | cage centre xyz (3) | rod velocity x dt (3), dt = 0.04 s.
  object0 and the buttons are fixed (mocap) bodies, so CHAC's object Euler angles and object
  velocities would be constant zeros and are left out; the pressed flags stand in for CHAC's
  swap of a pressed button with a green copy (which showed in the object positions) and keep
  the state Markov with several buttons. Size 12 + 4n.
* **Episodes:** ``max(50, 50 n)`` steps: ``CausalDependency-v0`` (1 button, 50),
  ``CausalDependency2-v0`` (2, 100), ``CausalDependency3-v0`` (3, 150).
"""

from __future__ import annotations

import mujoco
import numpy as np
from gymnasium import spaces

from hrl_edu.envs.base import MujocoGoalEnv, box, check_action

#: registered as hrl_edu/<name>: (entry point, max_episode_steps)
SPECS = {
    "CausalDependency-v0": ("hrl_edu.envs.causal:CausalDependencyEnv", 50),
    "CausalDependency2-v0": ("hrl_edu.envs.causal:CausalDependency2Env", 100),
    "CausalDependency3-v0": ("hrl_edu.envs.causal:CausalDependency3Env", 150),
}

MAX_BUTTONS = 3
TABLE_XY = np.array([0.922, 0.25])
TABLE_TOP = 0.5
ROD_Z = 0.55
OBJ_RANGE = 0.2  # goals, buttons and rod start: table xy +- this
ROD_RANGE = 0.25  # the rod's mocap target is clipped to table xy +- this
ACTION_SCALE = 0.05
THRESHOLD = 0.041
PRESS_DISTANCE = 0.041
CAGE_OPEN_ANGLE = -1.99
BUTTON_RGBA = np.array([0.96, 0.96, 0.92, 1.0])  # white: never the blue of a level-1 subgoal marker
PRESSED_RGBA = np.array([0.15, 0.85, 0.25, 1.0])
# placement rules (xy distances)
BUTTON_GOAL_GAP, BUTTON_BUTTON_GAP = 0.15, 0.1
ROD_GOAL_GAP, ROD_BUTTON_GAP = 0.12, 0.08


class CausalDependencyEnv(MujocoGoalEnv):
    """Touch every button, then bring the rod onto the (formerly caged) red cylinder."""

    frame_skip = 20

    def __init__(self, n_buttons: int = 1, **kwargs):
        if isinstance(n_buttons, bool) or not isinstance(n_buttons, (int, np.integer)):
            raise ValueError(f"n_buttons must be an integer in 1..{MAX_BUTTONS}; got {n_buttons!r}")
        if not 1 <= n_buttons <= MAX_BUTTONS:
            raise ValueError(f"n_buttons must be in 1..{MAX_BUTTONS} (allowed range); got {n_buttons}")
        kwargs.setdefault("camera", "view")
        super().__init__("causal_dependency.xml", **kwargs)
        self.n_buttons = int(n_buttons)
        m = self.model
        self.dt = m.opt.timestep * self.frame_skip

        def bid(name):
            return mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)

        def mocap(name):
            return int(m.body_mocapid[bid(name)])

        self._rod_body = bid("rod")
        self._rod_mocap = mocap("rod_target")
        self._obj_mocap = mocap("object0")
        self._obj_body = bid("object0")
        self._button_mocap = [mocap(f"button{i + 1}") for i in range(MAX_BUTTONS)]
        self._button_geom = [
            mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"button{i + 1}") for i in range(MAX_BUTTONS)
        ]
        self._rod_qpos = [
            m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)] for j in ("rod_x", "rod_y")
        ]
        self._rod_dof = [
            m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)] for j in ("rod_x", "rod_y")
        ]
        hinge = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "cage_hinge")
        self._hinge_qpos, self._hinge_dof = int(m.jnt_qposadr[hinge]), int(m.jnt_dofadr[hinge])
        self._eq_shut = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, "cage_shut")
        self._eq_open = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, "cage_open")
        self._cage_site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "cage_centre")
        self._glass = [g for g in range(m.ngeom) if (m.geom(g).name or "").startswith("glass_")]
        self._glass_contype = m.geom_contype[self._glass].copy()
        self._glass_conaffinity = m.geom_conaffinity[self._glass].copy()
        # buttons beyond n_buttons: hidden for good
        for i in range(self.n_buttons, MAX_BUTTONS):
            m.geom_rgba[self._button_geom[i], 3] = 0.0
        self.pressed = np.zeros(self.n_buttons, dtype=bool)

        self.goal_threshold = np.full(2, THRESHOLD)
        glow, ghigh = TABLE_XY - OBJ_RANGE, TABLE_XY + OBJ_RANGE
        self.subgoal_low, self.subgoal_high = glow.copy(), ghigh.copy()
        self.subgoal_threshold = self.goal_threshold.copy()
        # observation bounds: rod/object/button/cage xyz within the table's box (the open cage's
        # centre swings up to ~0.14 beyond its corner), pressed flags in {0, 1}, velocity*dt small
        xyz_lo = np.array([TABLE_XY[0] - 0.5, TABLE_XY[1] - 0.5, TABLE_TOP - 0.1])
        xyz_hi = np.array([TABLE_XY[0] + 0.5, TABLE_XY[1] + 0.5, TABLE_TOP + 0.2])
        n = self.n_buttons
        self._obs_low = np.concatenate([np.tile(xyz_lo, 2 + n), np.zeros(n), xyz_lo, np.full(3, -0.5)])
        self._obs_high = np.concatenate([np.tile(xyz_hi, 2 + n), np.ones(n), xyz_hi, np.full(3, 0.5)])
        rlow, rhigh = TABLE_XY - (ROD_RANGE + 0.02), TABLE_XY + (ROD_RANGE + 0.02)
        self.observation_space = spaces.Dict(
            {
                "observation": box(self._obs_low, self._obs_high),
                "achieved_goal": box(rlow, rhigh),
                "desired_goal": box(glow, ghigh),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    # -- state -------------------------------------------------------------------------------
    def rod_pos(self) -> np.ndarray:
        return self.data.xpos[self._rod_body].copy()

    def object_pos(self) -> np.ndarray:
        return self.data.mocap_pos[self._obj_mocap].copy()

    def button_pos(self) -> np.ndarray:
        """(n_buttons, 3) button centres."""
        return self.data.mocap_pos[self._button_mocap[: self.n_buttons]].copy()

    def cage_angle(self) -> float:
        return float(self.data.qpos[self._hinge_qpos])

    def set_rod_xy(self, xy) -> None:
        """Put the rod (and its mocap target) at ``xy``, at rest, and update kinematics.

        For hand-made states in tests and tutorials; it does not press buttons (the next
        ``step`` does, if the rod is on one). Inside the closed cage is physically unreachable.
        """
        xy = np.clip(np.asarray(xy, dtype=np.float64), TABLE_XY - ROD_RANGE, TABLE_XY + ROD_RANGE)
        self.data.qpos[self._rod_qpos] = xy - TABLE_XY
        self.data.qvel[self._rod_dof] = 0.0
        self.data.mocap_pos[self._rod_mocap] = [xy[0], xy[1], ROD_Z]
        mujoco.mj_forward(self.model, self.data)

    @property
    def cage_open(self) -> bool:
        return bool(self.pressed.all())

    def _get_state(self):
        d = self.data
        vel = np.zeros(3)
        vel[:2] = d.qvel[self._rod_dof] * self.dt
        s = np.concatenate(
            [
                self.rod_pos(),
                self.object_pos(),
                self.button_pos().reshape(-1),
                self.pressed.astype(np.float64),
                d.site_xpos[self._cage_site],
                vel,
            ]
        )
        return np.clip(s, self._obs_low, self._obs_high)

    def achieved_goal(self, state):
        return np.asarray(state)[..., :2].copy()

    def project_to_subgoal(self, state):
        return np.asarray(state)[..., :2].copy()

    def goal_to_xyz(self, goal):
        goal = np.asarray(goal)
        return np.array([goal[0], goal[1], ROD_Z])

    # -- reset -------------------------------------------------------------------------------
    def _sample_goal(self):
        return TABLE_XY + self.np_random.uniform(-OBJ_RANGE, OBJ_RANGE, size=2)

    def _place(self, avoid, max_tries=1000) -> np.ndarray:
        """A uniform point of the goal area at least ``gap`` from every (point, gap) in ``avoid``."""
        for _ in range(max_tries):
            p = TABLE_XY + self.np_random.uniform(-OBJ_RANGE, OBJ_RANGE, size=2)
            if all(np.linalg.norm(p - q) >= gap for q, gap in avoid):
                return p
        raise RuntimeError("could not place the buttons and rod apart; the placement gaps are too large")

    def _reset_state(self, goal):
        d, m = self.data, self.model
        d.mocap_pos[self._obj_mocap] = [goal[0], goal[1], TABLE_TOP + 0.015]
        avoid = [(goal, BUTTON_GOAL_GAP)]
        buttons = []
        for i in range(self.n_buttons):
            b = self._place(avoid)
            buttons.append(b)
            avoid.append((b, BUTTON_BUTTON_GAP))
            d.mocap_pos[self._button_mocap[i]] = [b[0], b[1], TABLE_TOP + 0.004]
            m.geom_rgba[self._button_geom[i]] = BUTTON_RGBA
        for i in range(self.n_buttons, MAX_BUTTONS):
            d.mocap_pos[self._button_mocap[i]] = [TABLE_XY[0], TABLE_XY[1], -1.0]  # parked, hidden
        rod = self._place([(goal, ROD_GOAL_GAP)] + [(b, ROD_BUTTON_GAP) for b in buttons])
        d.qpos[self._rod_qpos] = rod - TABLE_XY
        d.mocap_pos[self._rod_mocap] = [rod[0], rod[1], ROD_Z]
        self.pressed[:] = False
        self._set_cage(open_=False)

    def _set_cage(self, open_: bool) -> None:
        d, m = self.data, self.model
        d.qpos[self._hinge_qpos] = CAGE_OPEN_ANGLE if open_ else 0.0
        d.qvel[self._hinge_dof] = 0.0
        d.eq_active[self._eq_shut] = not open_
        d.eq_active[self._eq_open] = open_
        m.geom_contype[self._glass] = 0 if open_ else self._glass_contype
        m.geom_conaffinity[self._glass] = 0 if open_ else self._glass_conaffinity

    # -- step --------------------------------------------------------------------------------
    def step(self, action):
        if self._goal is None:
            raise RuntimeError("call reset() before step()")
        a = check_action(action, self.action_space)
        d = self.data
        rod_xy = d.xpos[self._rod_body][:2]
        target = np.clip(rod_xy + ACTION_SCALE * a, TABLE_XY - ROD_RANGE, TABLE_XY + ROD_RANGE)
        d.mocap_pos[self._rod_mocap, :2] = target
        mujoco.mj_step(self.model, d, nstep=self.frame_skip)
        self._update_buttons()
        obs = self._obs()
        reward = float(self.compute_reward(obs["achieved_goal"], self._goal))
        success = reward == 0.0
        info = {
            "is_success": float(success),
            "buttons_pressed": int(self.pressed.sum()),
            "cage_open": self.cage_open,
        }
        return obs, reward, bool(success and self.terminate_on_success), False, info

    def _update_buttons(self) -> None:
        if self.cage_open:
            return
        rod_xy = self.data.xpos[self._rod_body][:2]
        for i, b in enumerate(self.button_pos()):
            if not self.pressed[i] and np.linalg.norm(rod_xy - b[:2]) < PRESS_DISTANCE:
                self.pressed[i] = True
                self.model.geom_rgba[self._button_geom[i]] = PRESSED_RGBA
        if self.pressed.all():
            self._set_cage(open_=True)
            mujoco.mj_forward(self.model, self.data)


class CausalDependency2Env(CausalDependencyEnv):
    """Two buttons (``CausalDependency2-v0``)."""

    def __init__(self, **kwargs):
        super().__init__(n_buttons=2, **kwargs)


class CausalDependency3Env(CausalDependencyEnv):
    """Three buttons (``CausalDependency3-v0``)."""

    def __init__(self, **kwargs):
        super().__init__(n_buttons=3, **kwargs)
