"""The point-mass family: fast goal-conditioned navigation for tutorials.

A disc slides in the plane under two damped force motors, so an action in [-1, 1]^2 is
close to a velocity command (terminal speed 1 unit/s; one action lasts 0.1 s, i.e. at
most about 0.1 units per step). State ``s = [x, y, vx, vy]``, goal = ``[x, y]``.

* ``PointReach-v0``: an open 2x2 arena; start and goal uniform in [-0.9, 0.9]^2;
  threshold 0.05 per coordinate; 50 steps.
* ``PointFourRooms-v0``: HAC's Ant Four Rooms scaled by 1/4 (``assets/point_four_rooms.xml``
  lists the geometry). The goal is drawn in a random room with each coordinate's magnitude
  in U(0.75, 1.625) (the ant's U(3, 6.5) scaled); the disc starts in a *different* room with
  the same rule, as in HAC. Threshold 0.1 per coordinate (the ant's 0.4 scaled); 500 steps.

Subgoal space: ``[x, y]`` by default (``subgoal_velocity=True`` adds the clipped velocity,
as the Ant tasks do), bounds = the arena, threshold = the goal threshold (velocity: 0.2).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from hrl_edu.envs.base import MujocoGoalEnv, box

#: registered as hrl_edu/<name>: (entry point, max_episode_steps)
SPECS = {
    "PointReach-v0": ("hrl_edu.envs.point:PointReachEnv", 50),
    "PointFourRooms-v0": ("hrl_edu.envs.point:PointFourRoomsEnv", 500),
}

#: the four rooms' signs (quadrants), in the order NE, NW, SW, SE
ROOM_SIGNS = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])


class _PointEnv(MujocoGoalEnv):
    frame_skip = 5  # 5 x 0.02 s = 0.1 s per action
    arena: float  # half-size of the free area (disc centre can reach)
    max_speed = 1.0
    velocity_bound = 10.0  # observation bound; the damped disc never gets near it

    def __init__(self, xml_file, goal_threshold, subgoal_velocity=False, **kwargs):
        super().__init__(xml_file, **kwargs)
        a = self.arena
        self.goal_threshold = np.full(2, goal_threshold)
        self.subgoal_velocity = subgoal_velocity
        if subgoal_velocity:
            v = self.max_speed
            self.subgoal_low, self.subgoal_high = np.array([-a, -a, -v, -v]), np.array([a, a, v, v])
            self.subgoal_threshold = np.array([goal_threshold, goal_threshold, 0.2, 0.2])
        else:
            self.subgoal_low, self.subgoal_high = np.array([-a, -a]), np.array([a, a])
            self.subgoal_threshold = self.goal_threshold.copy()
        vm = self.velocity_bound
        self.observation_space = spaces.Dict(
            {
                "observation": box([-a, -a, -vm, -vm], [a, a, vm, vm]),
                "achieved_goal": box([-a, -a], [a, a]),
                "desired_goal": box([-a, -a], [a, a]),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def _get_state(self):
        d = self.data
        # clip: contacts are soft, the centre may sink a hair into a wall
        xy = np.clip(d.qpos[:2], -self.arena, self.arena)
        return np.concatenate([xy, np.clip(d.qvel[:2], -self.velocity_bound, self.velocity_bound)])

    def achieved_goal(self, state):
        return np.asarray(state)[..., :2].copy()

    def project_to_subgoal(self, state):
        state = np.asarray(state)
        if self.subgoal_velocity:
            v = np.clip(state[..., 2:4], -self.max_speed, self.max_speed)
            return np.concatenate([state[..., :2], v], axis=-1)
        return state[..., :2].copy()

    def goal_to_xyz(self, goal):
        goal = np.asarray(goal)
        return np.array([goal[0], goal[1], 0.02])

    def _set_xy(self, xy):
        self.data.qpos[:2] = xy
        self.data.qvel[:2] = 0.0


class PointReachEnv(_PointEnv):
    """Open-arena reach: drive the disc to a goal anywhere in the arena (see module docstring)."""

    arena = 0.95
    sample_range = 0.9

    def __init__(self, goal_threshold: float = 0.05, **kwargs):
        kwargs.setdefault("camera", "top")
        super().__init__("point_reach.xml", goal_threshold, **kwargs)

    def _sample_goal(self):
        return self.np_random.uniform(-self.sample_range, self.sample_range, size=2)

    def _reset_state(self, goal):
        self._set_xy(self.np_random.uniform(-self.sample_range, self.sample_range, size=2))


class PointFourRoomsEnv(_PointEnv):
    """Four rooms joined by doorways; the goal is always in another room than the start."""

    arena = 2.0 - 0.1  # inner face of the outer wall minus the disc radius
    room_low, room_high = 0.75, 1.625

    def __init__(self, goal_threshold: float = 0.1, **kwargs):
        kwargs.setdefault("camera", "top")
        super().__init__("point_four_rooms.xml", goal_threshold, **kwargs)

    def _room_point(self, room: int) -> np.ndarray:
        mag = self.np_random.uniform(self.room_low, self.room_high, size=2)
        return ROOM_SIGNS[room] * mag

    def _sample_goal(self):
        return self._room_point(int(self.np_random.integers(4)))

    def _reset_state(self, goal):
        goal_room = room_of(goal)
        others = [r for r in range(4) if r != goal_room]
        self._set_xy(self._room_point(int(others[self.np_random.integers(3)])))


def room_of(xy) -> int:
    """Index into ROOM_SIGNS of the quadrant holding ``xy`` (points on an axis go to the + side)."""
    sx = 1.0 if xy[0] >= 0 else -1.0
    sy = 1.0 if xy[1] >= 0 else -1.0
    return int(np.flatnonzero((ROOM_SIGNS == [sx, sy]).all(axis=1))[0])
