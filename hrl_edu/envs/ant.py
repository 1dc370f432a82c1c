"""The ant family: HAC's quadruped navigation tasks (Levy et al., ICLR 2019).

The ant (``assets/ant_body.xml``) is a torso sphere with four two-hinge legs: 8 torque
motors, actions in [-1, 1]^8, each held for 15 physics steps of 0.02 s (RK4), i.e. 0.3 s.

* State ``s = qpos (15) || qvel (14)``, 29 numbers: torso xyz, torso quaternion (w, x, y, z),
  the 8 joint angles (hip_1, ankle_1, ..., hip_4, ankle_4), then the torso's linear and
  angular velocity and the 8 joint speeds.
* End goal = the torso position ``s[:3] = [x, y, z]``.
* Subgoal = ``[x, y, min(z, 1), clip(vx, -3, 3), clip(vy, -3, 3)]`` (``project_to_subgoal``):
  a higher level also says how fast the torso should be moving when it gets there. Variants
  (``subgoal=``): ``"xyz_v"`` (HAC's, the default), ``"xyz"`` and ``"xy"`` (position only).
* Body (``body=``): ``"hac"`` (default) is HAC's published ant: density 5, joint armature 1,
  friction "1 0.5 0.5", contact margin 0.01 (``assets/ant_body.xml``); ``"heavy"`` is the same
  geometry at density 50 (10x the mass), armature 0.5 and default contacts
  (``assets/ant_body_heavy.xml``), the body of hrl-edu's first ant.
* Physics (``physics=``): ``"hac"`` (default) is HAC's, RK4 at 0.02 s, 15 steps per action.
  ``"fast"`` keeps the 0.02 s steps and the 15 per action but integrates with MuJoCo's
  semi-implicit Euler (one model evaluation per step instead of RK4's four). The task's timing is
  unchanged; trajectories differ (``benchmarks/bench_ant_speed.py`` measures how much, and what
  it saves).
* Success: every coordinate within its threshold (not a Euclidean ball).

Tasks (docs/reference.md section 1a):

=====================  ==============================  ==============================
task                   ``AntReacher-v0``               ``AntFourRooms-v0``
=====================  ==============================  ==============================
arena                  open, walls at +-12             four rooms, outer walls at +-8.25
motor gear             16                              15
goal sampler           x, y ~ U(-9.5, 9.5)             random room, |x|, |y| ~ U(3, 6.5)
goal z                 U(0.45, 0.55)                   U(0.45, 0.55)
goal threshold         [0.5, 0.5, 0.2]                 [0.4, 0.4, 0.2]
subgoal bounds         x, y +-11.75; z [0, 1]; v +-3   x, y +-8; z [0, 1]; v +-3
subgoal threshold      [0.5, 0.5, 0.2, 0.5, 0.5]       [0.4, 0.4, 0.2, 0.8, 0.8]
start                  xy ~ U(+-9.5), >= 8 from goal   a *different* room, same magnitudes
episode (TimeLimit)    500 actions (150 s)             700 actions (210 s)
=====================  ==============================  ==============================

In both the rest of the start pose is HAC's fixed ``qpos = [x, y, 0.55, 1, 0, 0, 0, 0, 1, 0,
-1, 0, -1, 0, 1]`` with zero velocities, so the ant always starts facing the same way.

Choices where the reference left room:

* "at least 8 from the goal" is the Euclidean distance in the plane (xy).
* Four Rooms: HAC's nominal end-goal space is x, y in [-6, 6], but its sampler draws
  magnitudes up to 6.5. The ``desired_goal`` space here is x, y in [-6.5, 6.5] so that every
  sampled goal lies inside it (gymnasium checks this). :attr:`AntFourRoomsEnv.paper_goal_space`
  keeps the nominal [-6, 6] box for reference.
* ``AntReacherEnv(goal_sampler="chac")`` reproduces a quirk of CHAC's code: its AntReacher
  draws goals with the *four-rooms* sampler (|x|, |y| ~ U(3, 6.5), random quadrant), while the
  start rule (>= 8 from the goal) stays the reacher's. The default ``"paper"`` is HAC's.
* CHAC registers both tasks with 700 steps but really stops after ``prod(time_scales)`` actions;
  to mimic that pass ``max_episode_steps=`` to ``gym.make``.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from hrl_edu.envs.base import MujocoGoalEnv, box
from hrl_edu.envs.point import ROOM_SIGNS, room_of

#: registered as hrl_edu/<name>: (entry point, max_episode_steps)
SPECS = {
    "AntReacher-v0": ("hrl_edu.envs.ant:AntReacherEnv", 500),
    "AntFourRooms-v0": ("hrl_edu.envs.ant:AntFourRoomsEnv", 700),
}

#: HAC's start pose: torso at (x, y, 0.55), upright, hips 0, ankles bent (+1, -1, -1, +1)
INITIAL_QPOS = np.array([0.0, 0.0, 0.55, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0])
#: goal height range (the torso's standing height)
GOAL_Z = (0.45, 0.55)
#: room coordinates' magnitude range, for goals and starts in Four Rooms (and CHAC's Reacher goals)
ROOM_RANGE = (3.0, 6.5)
#: bound on the subgoal's z and velocity coordinates
SUBGOAL_Z_MAX, SUBGOAL_V_MAX = 1.0, 3.0

__all__ = ["AntReacherEnv", "AntFourRoomsEnv", "room_of", "ROOM_SIGNS", "INITIAL_QPOS", "SPECS"]


#: body variants: name -> the body file the arena includes
BODIES = {"hac": "ant_body.xml", "heavy": "ant_body_heavy.xml"}
#: physics variants: name -> MuJoCo integrator (the 0.02 s step and 15 steps per action stay)
PHYSICS = {"hac": "mjINT_RK4", "fast": "mjINT_EULER"}
#: subgoal variants: name -> indices into [x, y, z, vx, vy]
SUBGOALS = {"xyz_v": (0, 1, 2, 3, 4), "xyz": (0, 1, 2), "xy": (0, 1)}


class _AntEnv(MujocoGoalEnv):
    """Shared ant logic: state, goals, subgoal projection. Subclasses choose arena and sampling."""

    frame_skip = 15  # 15 x 0.02 s = 0.3 s per action
    nq, nv = 15, 14

    def __init__(
        self, xml_file, goal_low, goal_high, goal_threshold, subgoal_xy, subgoal_threshold,
        body: str = "hac", subgoal: str = "xyz_v", physics: str = "hac", **kwargs
    ):
        if body not in BODIES:
            raise ValueError(f"body={body!r} unknown; allowed: {', '.join(map(repr, BODIES))}")
        if subgoal not in SUBGOALS:
            raise ValueError(f"subgoal={subgoal!r} unknown; allowed: {', '.join(map(repr, SUBGOALS))}")
        if physics not in PHYSICS:
            raise ValueError(f"physics={physics!r} unknown; allowed: {', '.join(map(repr, PHYSICS))}")
        self.body, self.subgoal, self.physics = body, subgoal, physics
        kwargs.setdefault("camera", "top")
        super().__init__(xml_file, **kwargs)
        import mujoco

        self.model.opt.integrator = getattr(mujoco.mjtIntegrator, PHYSICS[physics])
        if (self.model.nq, self.model.nv, self.model.nu) != (self.nq, self.nv, 8):
            raise RuntimeError(
                f"{xml_file}: expected nq=15, nv=14, nu=8; got {self.model.nq}, {self.model.nv}, {self.model.nu}"
            )
        self.goal_threshold = np.asarray(goal_threshold, dtype=np.float64)
        keep = list(SUBGOALS[subgoal])
        self._sub_dims = np.asarray(keep)
        self.subgoal_low = np.array([-subgoal_xy, -subgoal_xy, 0.0, -SUBGOAL_V_MAX, -SUBGOAL_V_MAX])[keep]
        self.subgoal_high = np.array([subgoal_xy, subgoal_xy, SUBGOAL_Z_MAX, SUBGOAL_V_MAX, SUBGOAL_V_MAX])[keep]
        self.subgoal_threshold = np.asarray(subgoal_threshold, dtype=np.float64)[keep]
        #: which subgoal dimensions are positions (x, y, z): read by HAC's relabel instrument
        self.subgoal_position_dims = tuple(i for i, d in enumerate(keep) if d < 3)
        inf = np.inf
        self.observation_space = spaces.Dict(
            {
                # positions and velocities are not bounded by the physics; the arena bounds x, y
                "observation": box(np.full(self.nq + self.nv, -inf), np.full(self.nq + self.nv, inf)),
                "achieved_goal": box(np.full(3, -inf), np.full(3, inf)),
                "desired_goal": box(goal_low, goal_high),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(8,), dtype=np.float32)

    # -- state and goals -----------------------------------------------------------------------
    def _get_state(self):
        return np.concatenate([self.data.qpos, self.data.qvel])

    def achieved_goal(self, state):
        return np.asarray(state)[..., :3].copy()

    def _load_model(self, xml_file):
        import mujoco

        from hrl_edu.envs.base import ASSETS

        body = BODIES[self.body]
        if body == BODIES["hac"]:
            return super()._load_model(xml_file)
        text = (ASSETS / xml_file).read_text().replace(f'file="{BODIES["hac"]}"', f'file="{body}"')
        return mujoco.MjModel.from_xml_string(text, assets={body: (ASSETS / body).read_bytes()})

    def project_to_subgoal(self, state):
        """``[x, y, min(z, 1), clip(vx, +-3), clip(vy, +-3)]`` (the ``subgoal`` variant's entries), vectorised."""
        s = np.asarray(state)
        z = np.minimum(s[..., 2:3], SUBGOAL_Z_MAX)
        if self.subgoal == "xy":
            return s[..., :2].copy()
        if self.subgoal == "xyz":
            return np.concatenate([s[..., :2], z], axis=-1)
        v = np.clip(s[..., self.nq : self.nq + 2], -SUBGOAL_V_MAX, SUBGOAL_V_MAX)
        return np.concatenate([s[..., :2], z, v], axis=-1)

    def upright(self) -> float:
        """z of the torso's up axis: 1 upright, < 0 upside down (from the quaternion qpos[3:7]).

        TRAP: nothing in the HAC tasks ends an episode or resets the ant when it flips, and a flipped ant
        cannot turn back over. The light (HAC) body flips under random torques (measured in tutorial 09),
        the heavy one did not in the same test."""
        _, x, y, _ = self.data.qpos[3:7]
        return float(1.0 - 2.0 * (x * x + y * y))

    def goal_to_xyz(self, goal):
        """An end goal or a subgoal is drawn at its (x, y, z): the first three coordinates."""
        return np.asarray(goal, dtype=np.float64)[:3].copy()

    def subgoal_marker(self, subgoal, state) -> np.ndarray:
        """The goal-space point ``[x, y, z]`` where a subgoal is drawn when the ant is in ``state``.

        A subgoal with a z (``"xyz"``, ``"xyz_v"``) is drawn at its own height; an ``"xy"`` subgoal
        has none, so it is drawn at the torso's current height ``state[2]`` (level with the ant in
        every camera)."""
        sub = np.asarray(subgoal, dtype=np.float64)
        if sub.shape[-1] >= 3:
            return sub[..., :3].copy()
        z = np.asarray(state, dtype=np.float64)[..., 2:3]
        return np.concatenate([sub[..., :2], np.broadcast_to(z, sub.shape[:-1] + (1,))], axis=-1)

    def _goal_z(self) -> float:
        return float(self.np_random.uniform(*GOAL_Z))

    def _room_xy(self, room: int) -> np.ndarray:
        return ROOM_SIGNS[room] * self.np_random.uniform(*ROOM_RANGE, size=2)

    def _room_goal(self) -> np.ndarray:
        return np.append(self._room_xy(int(self.np_random.integers(4))), self._goal_z())

    def _place(self, xy) -> None:
        """HAC's start pose at torso position (x, y), at rest."""
        self.data.qpos[:] = INITIAL_QPOS
        self.data.qpos[:2] = xy
        self.data.qvel[:] = 0.0


class AntReacherEnv(_AntEnv):
    """Walk the ant's torso to a goal anywhere in an open 24 x 24 arena (see module docstring).

    Parameters
    ----------
    goal_sampler:
        ``"paper"`` (default): HAC's x, y ~ U(-9.5, 9.5). ``"chac"``: CHAC's code, which uses the
        four-rooms sampler here (|x|, |y| ~ U(3, 6.5), random quadrant).
    """

    GOAL_SAMPLERS = ("paper", "chac")
    goal_range = 9.5
    min_start_distance = 8.0

    def __init__(self, goal_sampler: str = "paper", goal_distance: tuple[float, float] | None = None, **kwargs):
        if goal_sampler not in self.GOAL_SAMPLERS:
            raise ValueError(
                f"goal_sampler={goal_sampler!r} unknown; allowed: {', '.join(map(repr, self.GOAL_SAMPLERS))}"
            )
        if goal_distance is not None:
            lo, hi = (float(v) for v in goal_distance)
            if not 0 <= lo <= hi <= 2 * self.goal_range:
                raise ValueError(f"goal_distance=(lo, hi) needs 0 <= lo <= hi <= {2 * self.goal_range}; got {goal_distance}")
            goal_distance = (lo, hi)
        self.goal_sampler = goal_sampler
        #: (lo, hi): "level 0 alone" mode, the goal is drawn lo..hi from the start in the plane
        self.goal_distance = goal_distance
        r = self.goal_range
        super().__init__(
            "ant_reacher.xml",
            goal_low=[-r, -r, GOAL_Z[0]],
            goal_high=[r, r, GOAL_Z[1]],
            goal_threshold=[0.5, 0.5, 0.2],
            subgoal_xy=11.75,
            subgoal_threshold=[0.5, 0.5, 0.2, 0.5, 0.5],
            **kwargs,
        )

    def _sample_goal(self):
        if self.goal_sampler == "chac":
            return self._room_goal()
        r = self.goal_range
        return np.append(self.np_random.uniform(-r, r, size=2), self._goal_z())

    def reset(self, *, seed=None, options=None):
        # a goal given in options is kept as given: goal_distance only places sampled goals
        self._goal_given = bool(options and "goal" in options)
        return super().reset(seed=seed, options=options)

    def _reset_state(self, goal):
        r = self.goal_range
        if self.goal_distance is not None and not getattr(self, "_goal_given", False):
            # start anywhere; move the goal to lo..hi from it
            lo, hi = self.goal_distance
            while True:
                xy = self.np_random.uniform(-r, r, size=2)
                angle = self.np_random.uniform(0, 2 * np.pi)
                dist = self.np_random.uniform(lo, hi)
                g = xy + dist * np.array([np.cos(angle), np.sin(angle)])
                if np.all(np.abs(g) <= r):
                    break
            goal[:2] = g  # the base class keeps this array as the episode's goal
            self._place(xy)
            return
        while True:  # rejection sampling; at worst (goal in a corner) at least about 1 draw in 2 is kept
            xy = self.np_random.uniform(-r, r, size=2)
            if np.linalg.norm(xy - goal[:2]) >= self.min_start_distance:
                break
        self._place(xy)


class AntFourRoomsEnv(_AntEnv):
    """Walk the ant to a goal in another of four rooms joined by 3 m doorways (see module docstring).

    Geometry (``assets/ant_four_rooms.xml``): outer walls centred at +-8.25 (0.5 thick, so the
    free area is +-8); a centre cross reaching 3.5 from the origin along both axes; stick-outs
    from the outer walls covering 6.5..8 on each axis. The doorways span 3.5..6.5 from the
    centre. Rooms are the quadrants, indexed as in :data:`ROOM_SIGNS` (NE, NW, SW, SE).
    """

    #: HAC's nominal end-goal space; its sampler reaches 6.5, hence the wider ``desired_goal`` space
    paper_goal_space = (np.array([-6.0, -6.0, GOAL_Z[0]]), np.array([6.0, 6.0, GOAL_Z[1]]))

    def __init__(self, **kwargs):
        r = ROOM_RANGE[1]
        super().__init__(
            "ant_four_rooms.xml",
            goal_low=[-r, -r, GOAL_Z[0]],
            goal_high=[r, r, GOAL_Z[1]],
            goal_threshold=[0.4, 0.4, 0.2],
            subgoal_xy=8.0,
            subgoal_threshold=[0.4, 0.4, 0.2, 0.8, 0.8],
            **kwargs,
        )

    def _sample_goal(self):
        return self._room_goal()

    def _reset_state(self, goal):
        others = [r for r in range(4) if r != room_of(goal[:2])]
        self._place(self._room_xy(others[int(self.np_random.integers(3))]))
