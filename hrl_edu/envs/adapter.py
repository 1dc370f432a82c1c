"""One wrapper that turns a gymnasium(-robotics) goal env into the hrl-edu contract.

The package's learners assume what ``hrl_edu/envs/base.py`` promises; a goal env written elsewhere
usually keeps most of it (dict observations, a vectorised ``compute_reward``) but not all:

============================  ==============================  ==========================================
the package needs             e.g. gymnasium-robotics gives   :class:`GoalEnvAdapter` does
============================  ==============================  ==========================================
reward -1 (miss) / 0 (hit)    mazes: 0 / 1; Fetch: -1 / 0     finds the convention by asking
                                                              ``compute_reward`` at and far from a goal,
                                                              then shifts by -1 where needed (steps
                                                              and relabelled batches alike)
``info["is_success"]``        mazes: ``info["success"]``      copies it to ``is_success`` (a float)
a subgoal space and           none                            the achieved-goal coordinates: found in
``project_to_subgoal(s)``                                     the observation (which entries equal
                                                              ``achieved_goal``), bounds and threshold
                                                              from the task (:mod:`.robotics`) or given
the achieved goal readable    AntMaze's observation leaves    appends ``achieved_goal`` to the
from the state                out the torso's x, y            observation, so ``project_to_subgoal``
                                                              is the state's last G entries
``set_markers`` for videos    none                            draws the markers into the task's own
                                                              MuJoCo renderer
============================  ==============================  ==========================================

What cannot be found out is asked for, by a ``ValueError`` naming the missing piece and the argument
that supplies it. The adapter probes the env once when made (one seeded reset and a few random
steps), so reset it before use as usual.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from hrl_edu.envs.contract import contract

GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")
#: random steps of the probe that finds the achieved goal in the observation
PROBE_STEPS = 3


class GoalEnvAdapter(gym.Wrapper):
    """A goal env with the hrl-edu contract (see the module docstring).

    Parameters
    ----------
    env:
        A gymnasium env with dict observations ``observation`` / ``achieved_goal`` / ``desired_goal``
        and a vectorised, sparse ``compute_reward(achieved, desired, info)`` in either convention.
    subgoal_low, subgoal_high:
        Bounds of the subgoal space (the achieved-goal coordinates). Default: the task's
        (:func:`hrl_edu.envs.robotics.task_facts`), else the ``desired_goal`` space when it is bounded.
    subgoal_threshold:
        When a subgoal counts as reached, per coordinate (a number or one per coordinate).
        Default: ``goal_threshold``.
    goal_threshold:
        The task's success distance, per coordinate (used for markers and as the default subgoal
        threshold; the reward stays the task's own). Default: the task's, else measured by bisection
        on ``compute_reward`` along the first coordinate.
    subgoal_dims:
        Which observation entries are the achieved goal. Default: found by comparing observations
        with achieved goals on the probe.
    append_achieved_goal:
        ``True``: append ``achieved_goal`` to the observation (then the subgoal is its last G
        entries); ``False``: never; ``None`` (default): only when the observation lacks it.
    terminate_on_success:
        Whether the task ends on success (HER's relabelled terminals follow it). Default: asked from
        the task's ``compute_terminated`` at a reached goal (``False`` without one).
    marker_z:
        Height at which 2-d goals are drawn (default: the task's, else 0).
    probe_seed:
        Seed of the probe reset and its random actions.
    """

    def __init__(
        self,
        env: gym.Env,
        *,
        subgoal_low=None,
        subgoal_high=None,
        subgoal_threshold=None,
        goal_threshold=None,
        subgoal_dims=None,
        append_achieved_goal: bool | None = None,
        terminate_on_success: bool | None = None,
        marker_z: float | None = None,
        probe_seed: int = 0,
    ):
        super().__init__(env)
        from hrl_edu.envs import robotics

        self._label = contract(env).label
        self._check_spaces(env)
        inner = contract(env)
        if not hasattr(inner, "compute_reward"):
            raise ValueError(
                f"{self._label}: no compute_reward(achieved_goal, desired_goal, info) in its wrapper chain; "
                "the adapter converts a goal env's sparse reward and cannot invent one"
            )
        self._env_reward = inner.compute_reward
        goal_dim = env.observation_space["desired_goal"].shape[0]
        facts = robotics.task_facts(env)
        samples, info = self._probe(env, probe_seed)
        ag = samples[0][1]

        self.reward_offset = self._reward_offset(ag, info)
        if goal_threshold is None:
            goal_threshold = facts["threshold"] if "threshold" in facts else self._bisect_threshold(ag, info)
        self.goal_threshold = self._per_dim(goal_threshold, goal_dim, "goal_threshold")
        # where the achieved goal sits in the (possibly extended) observation
        obs_dim = env.observation_space["observation"].shape[0]
        if subgoal_dims is not None:
            dims = np.asarray(subgoal_dims, dtype=np.int64).reshape(-1)
            self.append_achieved_goal = bool(append_achieved_goal)
            size = obs_dim + goal_dim * self.append_achieved_goal  # indices into the observation the learners see
            if dims.size != goal_dim or dims.min(initial=0) < 0 or dims.max(initial=0) >= size:
                raise ValueError(
                    f"subgoal_dims={dims.tolist()}: need {goal_dim} observation indices in [0, {size})"
                )
        else:
            found = None if append_achieved_goal else _find_goal_dims(samples)
            if found is None and append_achieved_goal is False:
                raise ValueError(
                    f"{self._label}: the observation does not contain the achieved goal (no entries equal "
                    "achieved_goal on the probe), so a subgoal cannot be computed from the state; pass "
                    "append_achieved_goal=True (or None) to append it, or subgoal_dims=[...] to name its entries"
                )
            self.append_achieved_goal = found is None
            dims = found if found is not None else np.arange(obs_dim, obs_dim + goal_dim)
        self.subgoal_dims = dims
        if self.append_achieved_goal:
            o = env.observation_space["observation"]
            g = env.observation_space["achieved_goal"]
            self.observation_space = spaces.Dict(
                {
                    "observation": spaces.Box(np.concatenate([o.low, g.low]), np.concatenate([o.high, g.high]),
                                              dtype=np.result_type(o.dtype, g.dtype)),
                    "achieved_goal": g,
                    "desired_goal": env.observation_space["desired_goal"],
                }
            )

        low, high = self._bounds(subgoal_low, subgoal_high, facts, env)
        self.subgoal_low, self.subgoal_high = low, high
        self.subgoal_threshold = (
            self.goal_threshold.copy() if subgoal_threshold is None
            else self._per_dim(subgoal_threshold, goal_dim, "subgoal_threshold")
        )
        if terminate_on_success is None:
            ct = getattr(inner, "compute_terminated", None)
            terminate_on_success = bool(np.all(ct(ag, ag, info))) if callable(ct) else False
        self.terminate_on_success = bool(terminate_on_success)
        self.marker_z = float(marker_z if marker_z is not None else facts.get("marker_z", 0.0))
        self._markers: list[tuple[np.ndarray, tuple]] = []

    # -- construction helpers -------------------------------------------------------------------
    def _check_spaces(self, env) -> None:
        space = env.observation_space
        if not isinstance(space, spaces.Dict) or not set(GOAL_KEYS) <= set(space.spaces):
            raise ValueError(
                f"{self._label}: the observation space must be a Dict with keys {list(GOAL_KEYS)} "
                f"(the gymnasium-robotics goal API); got {space}"
            )
        for key in GOAL_KEYS:
            if not isinstance(space[key], spaces.Box) or len(space[key].shape) != 1:
                raise ValueError(f"{self._label}: observation[{key!r}] must be a 1-d Box; got {space[key]}")
        if space["achieved_goal"].shape != space["desired_goal"].shape:
            raise ValueError(
                f"{self._label}: achieved_goal {space['achieved_goal'].shape} and desired_goal "
                f"{space['desired_goal'].shape} must have one shape"
            )

    @staticmethod
    def _probe(env, seed):
        """(observation, achieved goal) pairs of one seeded reset and a few random steps, and the reset's info."""
        obs, info = env.reset(seed=seed)
        samples = [(np.array(obs["observation"]), np.array(obs["achieved_goal"]))]
        rng = np.random.default_rng(seed)
        box = env.action_space
        for _ in range(PROBE_STEPS):
            if isinstance(box, spaces.Box):
                action = rng.uniform(box.low, box.high).astype(box.dtype)
            else:
                action = box.sample()
            obs, _, terminated, truncated, _ = env.step(action)
            samples.append((np.array(obs["observation"]), np.array(obs["achieved_goal"])))
            if terminated or truncated:
                break
        return samples, info

    def _reward_offset(self, ag, info) -> float:
        far = ag + 1e3  # no sparse task counts a goal a thousand units away as reached
        hit = float(np.asarray(self._env_reward(ag, ag, info)))
        miss = float(np.asarray(self._env_reward(ag, far, info)))
        # a sparse reward takes only these two values in between too (a dense one, e.g. exp(-d), does not)
        offsets = np.geomspace(1e-3, 1e2, 16)[:, None] * np.ones_like(ag)
        between = np.unique(np.asarray(self._env_reward(np.broadcast_to(ag, offsets.shape), ag + offsets, info)))
        two_valued = set(between.tolist()) <= {hit, miss}
        if two_valued and (hit, miss) == (1.0, 0.0):
            return -1.0
        if two_valued and (hit, miss) == (0.0, -1.0):
            return 0.0
        seen = sorted({hit, miss, *between.tolist()})
        raise ValueError(
            f"{self._label}: compute_reward takes the values {seen[:6]}{' ...' if len(seen) > 6 else ''} (at the goal "
            f"{hit}, far from it {miss}); the adapter converts sparse rewards, either 1 (reached) / 0 (not) or "
            "0 / -1. A dense reward cannot be converted: make the task sparse (gymnasium-robotics: reward_type='sparse')"
        )

    def _bisect_threshold(self, ag, info) -> float:
        """The largest offset along the first coordinate that still counts as reached."""
        lo, hi = 0.0, 1e3
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            g = np.array(ag, dtype=np.float64)
            g[0] += mid
            if float(np.asarray(self._env_reward(ag, g, info))) + self.reward_offset == 0.0:
                lo = mid
            else:
                hi = mid
        if lo == 0.0:
            raise ValueError(
                f"{self._label}: could not measure the success threshold (no offset of the goal counts as "
                "reached); pass goal_threshold="
            )
        return lo

    @staticmethod
    def _per_dim(value, dim: int, name: str) -> np.ndarray:
        """One positive number per coordinate, from a number or a sequence; ValueError naming ``name``."""
        arr = np.asarray(value, dtype=np.float64)
        if arr.ndim == 0:
            arr = np.full(dim, float(arr))
        if arr.shape != (dim,) or not np.all(arr > 0):
            raise ValueError(f"{name}={value!r}: need a positive number or {dim} positive numbers")
        return arr

    def _bounds(self, low, high, facts, env) -> tuple[np.ndarray, np.ndarray]:
        space = env.observation_space["desired_goal"]
        dim = space.shape[0]
        if low is None and high is None:
            if "low" in facts:
                low, high = facts["low"], facts["high"]
            elif space.is_bounded():
                low, high = space.low, space.high
            else:
                raise ValueError(
                    f"{self._label}: no subgoal bounds: the achieved-goal space is unbounded and the task is "
                    "not one whose bounds hrl-edu knows (gymnasium-robotics mazes, Fetch); pass "
                    f"subgoal_low=[{dim} numbers] and subgoal_high=[{dim} numbers]"
                )
        elif low is None or high is None:
            raise ValueError("pass both subgoal_low and subgoal_high, or neither (to take the task's)")
        low = np.asarray(low, dtype=np.float32).reshape(-1)
        high = np.asarray(high, dtype=np.float32).reshape(-1)
        if low.shape != (dim,) or high.shape != (dim,) or not np.all(np.isfinite(low) & np.isfinite(high) & (low < high)):
            raise ValueError(
                f"subgoal bounds low={low.tolist()}, high={high.tolist()}: need {dim} finite numbers each, low < high"
            )
        return low, high

    # -- the contract ---------------------------------------------------------------------------
    def _observation(self, obs: dict) -> dict:
        if not self.append_achieved_goal:
            return obs
        out = dict(obs)
        out["observation"] = np.concatenate([obs["observation"], obs["achieved_goal"]])
        return out

    def _info(self, info: dict, reward: float | None) -> dict:
        info = dict(info)
        if "is_success" not in info:
            if "success" in info:
                info["is_success"] = float(info["success"])
            elif reward is not None:
                info["is_success"] = float(reward == 0.0)
        else:
            info["is_success"] = float(info["is_success"])
        return info

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        reward = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], info))
        return self._observation(obs), self._info(info, reward)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        reward = float(reward) + self.reward_offset
        return self._observation(obs), reward, terminated, truncated, self._info(info, reward)

    def compute_reward(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """The task's reward shifted to 0 (reached) / -1 (not), vectorised as the task's is."""
        r = np.asarray(self._env_reward(achieved_goal, desired_goal, info), dtype=np.float32)
        return r + np.float32(self.reward_offset)

    def compute_terminated(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """True where the goal is reached, if the task ends on success (vectorised)."""
        return (self.compute_reward(achieved_goal, desired_goal, info) == 0.0) & self.terminate_on_success

    def project_to_subgoal(self, state) -> np.ndarray:
        """The achieved-goal entries of a state (S,) or a batch of states (..., S)."""
        return np.asarray(state)[..., self.subgoal_dims]

    def goal_to_xyz(self, goal) -> np.ndarray:
        """Where to draw a goal: 3-d goals as they are, 2-d ones at height ``marker_z``."""
        g = np.asarray(goal, dtype=np.float64).reshape(-1)
        if g.size == 3:
            return g
        if g.size == 2:
            return np.array([g[0], g[1], self.marker_z])
        raise ValueError(f"cannot place a {g.size}-d goal in the scene; only 2-d (x, y) and 3-d goals are drawn")

    # -- rendering ------------------------------------------------------------------------------
    def set_markers(self, markers) -> None:
        """Markers to draw at the next renders: (goal-space point, rgba) pairs; ``None`` points skipped."""
        self._markers = [(np.asarray(p, dtype=np.float64), tuple(c)) for p, c in markers if p is not None]

    def render(self):
        from hrl_edu import render as _render

        choice = _render.backend_choice()
        if choice.backend is None:  # the task's own renderer would fail with mujoco's less helpful FatalError
            raise _render.GLBackendError(_render._no_backend_message(choice.failures))
        if self._markers:
            viewer = self._viewer()
            size = float(np.max(self.goal_threshold)) * 0.8
            import mujoco

            for point, rgba in self._markers:
                viewer.add_marker(pos=self.goal_to_xyz(point), size=np.full(3, size),
                                  rgba=np.asarray(rgba, np.float32), type=mujoco.mjtGeom.mjGEOM_SPHERE)
        return self.env.render()

    def _viewer(self):
        """The task's off-screen MuJoCo viewer (markers are added to its scene, cleared after each frame)."""
        if self.render_mode != "rgb_array":
            raise ValueError(f"markers need render_mode='rgb_array' at construction; this env has {self.render_mode!r}")
        u = self.env.unwrapped
        # mazes keep the MuJoCo env one level down (point_env, ant_env); Fetch is one itself
        for holder in [u, *vars(u).values()]:
            renderer = getattr(holder, "mujoco_renderer", None)
            if renderer is not None and hasattr(renderer, "_get_viewer"):
                return renderer._get_viewer("rgb_array")
        raise ValueError(f"{self._label}: no gymnasium MuJoCo renderer found to draw markers into")


def _find_goal_dims(samples) -> np.ndarray | None:
    """Observation indices that equal the achieved goal in every sample, one per goal coordinate, or None."""
    obs = np.stack([o for o, _ in samples])
    ag = np.stack([g for _, g in samples])
    dims = []
    for k in range(ag.shape[1]):
        match = np.flatnonzero(np.all(np.abs(obs - ag[:, k : k + 1]) <= 1e-9 * (1 + np.abs(ag[:, k : k + 1])), axis=0))
        if match.size == 0:
            return None
        # an entry that equals the goal coordinate at every probed state: prefer the first unused one
        free = [int(i) for i in match if int(i) not in dims]
        if not free:
            return None
        dims.append(free[0])
    return np.asarray(dims, dtype=np.int64)
