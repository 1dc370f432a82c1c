"""GoalEnvAdapter checked piece by piece on a tiny hand-made goal env (no MuJoCo, seconds).

Each test places its inputs by hand and states the expected values in closed form: the reward
convention on both sides of the threshold, the observation and goal layouts, the probe, the
bisected threshold and every input check with its message.
"""

import re

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from hrl_edu.envs import adapter as adapter_module
from hrl_edu.envs.adapter import PROBE_STEPS, GoalEnvAdapter, _find_goal_dims

START, GOAL, RADIUS = np.array([0.5, -0.25]), np.array([0.625, 0.75]), np.array([0.25, 0.375])


class Goal(gym.Env):
    """A point in the plane; the observation is ``layout`` ("v": the velocity, "p": the position).

    Sparse reward in a box of half-widths ``radius`` around the goal, as ``kind``: "01" (1 / 0),
    "-10" (0 / -1), "dense" (exp(-distance)), "exact" (1 only at the goal itself), "three" (1 / 0.5 / 0).
    Every call of ``compute_reward`` is kept in ``calls``, every action in ``actions``.
    """

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, layout="vp", kind="01", radius=RADIUS, bounded=True, discrete=False, end_after=None,
                 reset_info=None, obs_dtype=np.float64, render_mode=None, goal_dtype=np.float64):
        self.layout, self.kind, self.radius = layout, kind, np.asarray(radius, np.float64)
        self.end_after, self.reset_info, self.render_mode, self.goal_dtype = end_after, reset_info, render_mode, goal_dtype
        n = 2 * len(layout)
        self.observation_space = spaces.Dict({
            "observation": spaces.Box(-np.arange(1, n + 1, dtype=obs_dtype), np.arange(1, n + 1, dtype=obs_dtype),
                                      dtype=obs_dtype),
            "achieved_goal": spaces.Box(-3.0, 3.0, (2,), goal_dtype) if bounded else spaces.Box(-np.inf, np.inf, (2,)),
            "desired_goal": spaces.Box(-3.0, 3.0, (2,), goal_dtype) if bounded else spaces.Box(-np.inf, np.inf, (2,)),
        })
        self.action_space = spaces.Discrete(4) if discrete else spaces.Box(np.array([-1.0, -0.5]),
                                                                            np.array([1.0, 2.0]), dtype=np.float32)
        self.calls, self.actions, self.resets = [], [], []

    def compute_reward(self, achieved_goal, desired_goal, info):
        self.calls.append((np.array(achieved_goal), np.array(desired_goal), info))
        diff = np.asarray(achieved_goal, np.float64) - np.asarray(desired_goal, np.float64)
        hit = np.all(np.abs(diff) <= self.radius, axis=-1)
        if self.kind == "01":
            return hit.astype(np.float64)
        if self.kind == "-10":
            return hit.astype(np.float64) - 1.0
        if self.kind == "dense":
            return np.exp(-np.linalg.norm(diff, axis=-1))
        if self.kind == "exact":
            return np.all(diff == 0, axis=-1).astype(np.float64)
        return np.where(hit, 1.0, np.where(np.linalg.norm(diff, axis=-1) > 50, 0.0, 0.5))  # "three"

    def _obs(self):
        parts = {"v": self.vel, "p": self.pos}
        obs = np.concatenate([parts[c] for c in self.layout]).astype(self.observation_space["observation"].dtype)
        return {"observation": obs, "achieved_goal": self.pos.astype(self.goal_dtype), "desired_goal": GOAL.copy()}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.resets.append((seed, options))
        self.pos, self.vel, self.t = START.copy(), np.zeros(2), 0
        return self._obs(), dict(self.reset_info if self.reset_info is not None else {"answer": 42})

    def step(self, action):
        self.actions.append(action)
        self.t += 1
        self.vel = 0.01 * np.resize(np.asarray(action, np.float64), 2) + 0.001
        self.pos = self.pos + self.vel
        r = float(self.compute_reward(self.pos, GOAL, None))
        ended = self.end_after is not None and self.t >= self.end_after
        return self._obs(), r, ended, False, {"step": self.t}


class Terminating(Goal):
    """Ends on success: compute_terminated is True at a reached goal."""

    def compute_terminated(self, achieved_goal, desired_goal, info):
        return np.asarray(self.compute_reward(achieved_goal, desired_goal, info)) == 1.0


class NeverTerminating(Goal):
    def compute_terminated(self, achieved_goal, desired_goal, info):
        return np.zeros(np.shape(achieved_goal)[:-1], bool)


def message(text):
    return "^" + re.escape(text) + "$"


# ---------------------------------------------------------------------------- the reward convention
@pytest.mark.parametrize("kind, offset", [("01", -1.0), ("-10", 0.0)])
def test_both_conventions_become_zero_at_the_goal_and_minus_one_off_it(kind, offset):
    a = GoalEnvAdapter(Goal(kind=kind))
    assert a.reward_offset == offset
    ag = np.array([[0.0, 0.0], [0.25, -0.375], [0.25 + 1e-9, 0.0], [0.0, -0.375 - 1e-9], [5.0, 5.0]])
    r = a.compute_reward(ag, np.zeros((5, 2)), None)
    assert r.dtype == np.float32 and r.tolist() == [0.0, 0.0, -1.0, -1.0, -1.0]
    assert a.compute_reward(np.zeros(2), np.array([0.1, 0.1]), None) == 0.0


def test_the_convention_is_asked_at_the_reset_goal_far_from_it_and_in_between():
    env = Goal()
    a = GoalEnvAdapter(env)
    assert a.reward_offset == -1.0
    # the probe's steps call compute_reward with info None; the adapter's calls have the reset's info
    calls = [c for c in env.calls if c[2] == {"answer": 42}]
    hit, miss, between = calls[:3]
    assert np.array_equal(hit[0], START) and np.array_equal(hit[1], START)
    assert np.array_equal(miss[0], START) and np.array_equal(miss[1], START + 1e3)
    offsets = np.geomspace(1e-3, 1e2, 16)
    assert between[0].shape == (16, 2) and np.array_equal(between[0], np.broadcast_to(START, (16, 2)))
    assert np.allclose(between[1], START + offsets[:, None], rtol=0, atol=1e-12)


def test_a_dense_reward_is_refused_with_its_values_and_the_fix():
    with pytest.raises(ValueError) as err:
        GoalEnvAdapter(Goal(kind="dense"))
    text = str(err.value)
    assert text.startswith("Goal: compute_reward takes the values [")
    assert " ...] (at the goal 1.0, far from it " not in text and "] ... (at the goal 1.0, far from it " in text
    assert text.endswith("the adapter converts sparse rewards, either 1 (reached) / 0 (not) or 0 / -1. A dense "
                         "reward cannot be converted: make the task sparse (gymnasium-robotics: reward_type='sparse')")
    shown = [float(x) for x in text.split("[", 1)[1].split("]", 1)[0].split(", ")]
    assert len(shown) == 6 and shown == sorted(shown) and shown[0] >= 0.0 and shown[-1] < 1.0


def test_a_third_value_between_is_refused_even_with_one_and_zero_at_the_ends():
    with pytest.raises(ValueError, match=re.escape("Goal: compute_reward takes the values [0.0, 0.5, 1.0] (at the "
                                                   "goal 1.0, far from it 0.0); the adapter")):
        GoalEnvAdapter(Goal(kind="three"))


@pytest.mark.parametrize("kind, hit, miss", [("0.5", 0.5, -0.5), ("swap", 0.0, 1.0), ("flat", -1.0, -1.0)])
def test_two_valued_rewards_of_other_values_are_refused(kind, hit, miss):
    class Other(Goal):
        def compute_reward(self, achieved_goal, desired_goal, info):
            r = super().compute_reward(achieved_goal, desired_goal, info)  # 1 / 0
            return {"0.5": r - 0.5, "swap": 1.0 - r, "flat": 0.0 * r - 1.0}[kind]

    seen = sorted({hit, miss})
    with pytest.raises(ValueError, match=re.escape(f"Other: compute_reward takes the values {seen} (at the goal "
                                                   f"{hit}, far from it {miss}); ")):
        GoalEnvAdapter(Other())


def test_steps_shift_the_reward_and_success_follows_it():
    a = GoalEnvAdapter(Goal(kind="01"), goal_threshold=0.1)
    obs, info = a.reset(seed=3)
    assert info == {"answer": 42, "is_success": 0.0}
    a.unwrapped.pos = GOAL - np.array([0.01, 0.01]) - 0.001
    obs, r, terminated, truncated, info = a.step(np.zeros(2, np.float32))
    assert r == 0.0 and isinstance(r, float) and info == {"step": 1, "is_success": 1.0}
    obs, r, terminated, truncated, info = a.step(np.full(2, 1.0, np.float32) * 100)
    assert r == -1.0 and info["is_success"] == 0.0


def test_reset_success_is_read_from_the_reward_at_the_reset_goal_and_passes_seed_and_options():
    env = Goal(kind="-10")
    a = GoalEnvAdapter(env)
    env.resets.clear()
    a.reset(seed=7, options={"x": 1})
    assert env.resets == [(7, {"x": 1})]

    class AtGoal(Goal):
        def reset(self, *, seed=None, options=None):
            obs, info = super().reset(seed=seed, options=options)
            obs["desired_goal"] = obs["achieved_goal"] + np.array([0.25, -0.375])
            return obs, info

    assert GoalEnvAdapter(AtGoal(kind="-10")).reset()[1]["is_success"] == 1.0


def test_info_keeps_is_success_as_a_float_copies_success_and_else_reads_the_reward():
    a = GoalEnvAdapter(Goal())
    given = {"is_success": True, "success": False}
    out = a._info(given, -1.0)
    assert out == {"is_success": 1.0, "success": False} and type(out["is_success"]) is float
    assert given == {"is_success": True, "success": False}  # the env's own dict is left alone
    out = a._info({"success": np.bool_(True)}, -1.0)
    assert out["is_success"] == 1.0 and type(out["is_success"]) is float
    assert a._info({"success": 0}, 0.0)["is_success"] == 0.0
    assert a._info({}, 0.0) == {"is_success": 1.0} and a._info({}, -1.0) == {"is_success": 0.0}
    assert type(a._info({}, 0.0)["is_success"]) is float
    assert a._info({"k": 1}, None) == {"k": 1}


@pytest.mark.parametrize("env", [Goal(kind="01"), Goal(kind="-10"), NeverTerminating()])
def test_terminated_is_the_hit_test_when_the_task_ends_on_success(env):
    a = GoalEnvAdapter(env, terminate_on_success=True)
    ag = np.array([[0.0, 0.0], [0.25, 0.375], [0.26, 0.0]])
    assert a.terminate_on_success is True
    assert a.compute_terminated(ag, np.zeros((3, 2))).tolist() == [True, True, False]
    b = GoalEnvAdapter(env, terminate_on_success=False)
    assert b.compute_terminated(ag, np.zeros((3, 2))).tolist() == [False, False, False]
    assert GoalEnvAdapter(env, terminate_on_success=0).terminate_on_success is False
    assert GoalEnvAdapter(env, terminate_on_success=1).terminate_on_success is True
    assert GoalEnvAdapter(env).terminate_on_success is False


def test_terminate_on_success_is_asked_of_the_task_at_the_reset_goal():
    env = Terminating()
    a = GoalEnvAdapter(env)
    assert a.terminate_on_success is True and type(a.terminate_on_success) is bool
    asked = []

    class Asked(Goal):
        def compute_terminated(self, achieved_goal, desired_goal, info):
            asked.append((np.array(achieved_goal), np.array(desired_goal), info))
            return np.array([True, False])

    assert GoalEnvAdapter(Asked()).terminate_on_success is False  # all of it, not any
    assert len(asked) == 1 and np.array_equal(asked[0][0], START) and np.array_equal(asked[0][1], START)
    assert asked[0][2] == {"answer": 42}
    assert GoalEnvAdapter(NeverTerminating()).terminate_on_success is False
    assert GoalEnvAdapter(Goal()).terminate_on_success is False


# ---------------------------------------------------------------------------- the threshold
@pytest.mark.parametrize("kind", ["01", "-10"])
def test_the_threshold_is_bisected_along_the_first_coordinate(kind):
    a = GoalEnvAdapter(Goal(kind=kind))
    t = a.goal_threshold
    assert t.shape == (2,) and t.dtype == np.float64
    assert t[0] == t[1] and abs(t[0] - 0.25) < 1e-12
    b = GoalEnvAdapter(Goal(kind=kind, radius=(0.05, 1.0)))
    assert abs(b.goal_threshold[0] - 0.05) < 1e-12
    assert np.array_equal(b.subgoal_threshold, b.goal_threshold) and b.subgoal_threshold is not b.goal_threshold


def test_the_bisection_uses_sixty_halvings_of_a_thousand():
    lo, hi = 0.0, 1e3
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if abs(START[0] - (START[0] + mid)) <= 0.25 else (lo, mid)
    assert GoalEnvAdapter(Goal()).goal_threshold[0] == lo


def test_the_bisection_keeps_the_other_coordinates_and_calls_with_the_reset_info():
    env = Goal()
    GoalEnvAdapter(env)
    probes = [c for c in env.calls if c[2] == {"answer": 42}][3:]
    assert len(probes) == 60
    for ag, g, _ in probes:
        assert np.array_equal(ag, START) and g.dtype == np.float64
        assert g[1] == START[1] and g[0] > START[0]
    assert probes[0][1][0] == START[0] + 500.0 and probes[1][1][0] == START[0] + 250.0


def test_a_threshold_that_cannot_be_measured_asks_for_goal_threshold():
    with pytest.raises(ValueError, match=message("Goal: could not measure the success threshold (no offset of the "
                                                 "goal counts as reached); pass goal_threshold=")):
        GoalEnvAdapter(Goal(kind="exact"))
    assert GoalEnvAdapter(Goal(kind="exact"), goal_threshold=0.1).goal_threshold.tolist() == [0.1, 0.1]


@pytest.mark.parametrize("name", ["goal_threshold", "subgoal_threshold"])
def test_thresholds_take_a_number_or_one_per_coordinate(name):
    a = GoalEnvAdapter(Goal(), **{name: 0.25})
    assert getattr(a, name).tolist() == [0.25, 0.25] and getattr(a, name).dtype == np.float64
    a = GoalEnvAdapter(Goal(), **{name: [0.1, 2]})
    assert getattr(a, name).tolist() == [0.1, 2.0]
    for bad in (0.0, -0.5, [0.1, 0.0], [0.1, 0.2, 0.3], [0.1], [[0.1, 0.2]]):
        with pytest.raises(ValueError, match=message(f"{name}={bad!r}: need a positive number or 2 positive numbers")):
            GoalEnvAdapter(Goal(), **{name: bad})


def test_per_dim_directly():
    assert GoalEnvAdapter._per_dim(3, 4, "t").tolist() == [3.0] * 4
    assert GoalEnvAdapter._per_dim(np.float32(0.5), 1, "t").dtype == np.float64
    with pytest.raises(ValueError, match=message("t=(1, 2): need a positive number or 3 positive numbers")):
        GoalEnvAdapter._per_dim((1, 2), 3, "t")


def test_subgoal_threshold_given_leaves_goal_threshold_to_the_task():
    a = GoalEnvAdapter(Goal(), subgoal_threshold=[0.5, 0.25])
    assert a.subgoal_threshold.tolist() == [0.5, 0.25] and abs(a.goal_threshold[0] - 0.25) < 1e-12


# ---------------------------------------------------------------------------- the task's facts
class Maze:
    x_map_center, y_map_center, maze_size_scaling, maze_height = 3.0, 2.0, 1.0, 0.5


def test_a_maze_gives_bounds_threshold_and_marker_height():
    env = Goal()
    env.maze = Maze()
    a = GoalEnvAdapter(env)
    assert a.subgoal_low.tolist() == [-2.0, -1.0] and a.subgoal_high.tolist() == [2.0, 1.0]
    assert a.subgoal_low.dtype == np.float32 and a.subgoal_high.dtype == np.float32
    assert a.goal_threshold.tolist() == [0.45, 0.45] and a.subgoal_threshold.tolist() == [0.45, 0.45]
    assert a.marker_z == 0.25 and type(a.marker_z) is float
    assert GoalEnvAdapter(env, marker_z=2).marker_z == 2.0 and GoalEnvAdapter(env, marker_z=0).marker_z == 0.0
    b = GoalEnvAdapter(env, goal_threshold=0.1, subgoal_low=[-1, -1], subgoal_high=[1, 1])
    assert b.goal_threshold.tolist() == [0.1, 0.1] and b.subgoal_high.tolist() == [1.0, 1.0]


def test_fetch_like_facts_give_bounds_and_threshold_and_no_marker_height():
    env = Goal()
    env.initial_gripper_xpos, env.target_offset, env.target_range, env.distance_threshold = [1.0, 2.0], [0.5, 0.5], 0.25, 0.05
    a = GoalEnvAdapter(env)
    assert a.subgoal_low.tolist() == [1.25, 2.25] and a.subgoal_high.tolist() == [1.75, 2.75]
    assert a.goal_threshold.tolist() == [0.05, 0.05] and a.marker_z == 0.0


def test_without_facts_the_bounds_are_the_bounded_goal_space_or_asked_for():
    a = GoalEnvAdapter(Goal(bounded=True))
    assert a.subgoal_low.tolist() == [-3.0, -3.0] and a.subgoal_high.tolist() == [3.0, 3.0]
    assert a.subgoal_low.dtype == np.float32 and a.marker_z == 0.0
    with pytest.raises(ValueError, match=message(
            "Goal: no subgoal bounds: the achieved-goal space is unbounded and the task is not one whose bounds "
            "hrl-edu knows (gymnasium-robotics mazes, Fetch); pass subgoal_low=[2 numbers] and subgoal_high=[2 numbers]")):
        GoalEnvAdapter(Goal(bounded=False))


def test_given_bounds_are_checked():
    a = GoalEnvAdapter(Goal(), subgoal_low=[[-1, -2]], subgoal_high=(1, 2.5))
    assert a.subgoal_low.tolist() == [-1.0, -2.0] and a.subgoal_high.tolist() == [1.0, 2.5]
    assert a.subgoal_low.dtype == np.float32 and a.subgoal_high.dtype == np.float32
    for low, high in ([None, [1, 1]], [[0, 0], None]):
        with pytest.raises(ValueError, match=message("pass both subgoal_low and subgoal_high, or neither (to take the "
                                                     "task's)")):
            GoalEnvAdapter(Goal(bounded=True), subgoal_low=low, subgoal_high=high)
    for low, high in (([0, 0, 0], [1, 1]), ([0, 0], [1, 1, 1]), ([0, 1], [1, 1]), ([0, 2], [1, 1]),
                      ([0, -np.inf], [1, 1]), ([0, 0], [1, np.inf]), ([np.nan, 0], [1, 1]), ([0, 0], [np.nan, 1])):
        lo, hi = np.asarray(low, np.float32), np.asarray(high, np.float32)
        with pytest.raises(ValueError, match=message(f"subgoal bounds low={lo.tolist()}, high={hi.tolist()}: need 2 "
                                                     "finite numbers each, low < high")):
            GoalEnvAdapter(Goal(), subgoal_low=low, subgoal_high=high)


# ---------------------------------------------------------------------------- observation layouts
def test_the_achieved_goal_is_found_in_the_observation_and_projects_batches():
    a = GoalEnvAdapter(Goal(layout="vp", bounded=True))
    assert a.append_achieved_goal is False and a.subgoal_dims.tolist() == [2, 3] and a.subgoal_dims.dtype == np.int64
    assert a.observation_space is a.env.observation_space
    obs, _ = a.reset()
    assert obs["observation"].tolist() == [0.0, 0.0, 0.5, -0.25]
    states = np.arange(24.0).reshape(2, 3, 4)
    assert np.array_equal(a.project_to_subgoal(states), states[..., [2, 3]])
    assert a.project_to_subgoal([0, 1, 2, 3]).tolist() == [2, 3]
    b = GoalEnvAdapter(Goal(layout="pv", bounded=True))
    assert b.subgoal_dims.tolist() == [0, 1] and b.append_achieved_goal is False


def test_an_observation_without_the_achieved_goal_gets_it_appended():
    env = Goal(layout="v", bounded=True, obs_dtype=np.float32)
    a = GoalEnvAdapter(env)
    assert a.append_achieved_goal is True and a.subgoal_dims.tolist() == [2, 3]
    box = a.observation_space["observation"]
    assert box.low.tolist() == [-1.0, -2.0, -3.0, -3.0] and box.high.tolist() == [1.0, 2.0, 3.0, 3.0]
    assert box.dtype == np.float64  # float32 observation and float64 goal
    assert a.observation_space["achieved_goal"] is env.observation_space["achieved_goal"]
    assert a.observation_space["desired_goal"] is env.observation_space["desired_goal"]
    obs, _ = a.reset()
    assert obs["observation"].tolist() == [0.0, 0.0, 0.5, -0.25] and np.array_equal(obs["achieved_goal"], START)
    obs, *_ = a.step(np.zeros(2, np.float32))
    assert np.array_equal(a.project_to_subgoal(obs["observation"]), obs["achieved_goal"])
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"}


def test_observation_is_passed_through_or_extended_into_a_new_dict():
    a = GoalEnvAdapter(Goal(bounded=True))
    raw = {"observation": np.array([1.0]), "achieved_goal": np.array([2.0, 3.0]), "desired_goal": np.array([4.0, 5.0])}
    assert a._observation(raw) is raw
    a = GoalEnvAdapter(Goal(bounded=True), append_achieved_goal=True)
    assert a.subgoal_dims.tolist() == [4, 5]
    out = a._observation(raw)
    assert out["observation"].tolist() == [1.0, 2.0, 3.0] and raw["observation"].tolist() == [1.0]
    assert out["desired_goal"] is raw["desired_goal"]


def test_append_achieved_goal_false_on_a_hidden_goal_is_refused_with_the_fixes():
    with pytest.raises(ValueError, match=message(
            "Goal: the observation does not contain the achieved goal (no entries equal achieved_goal on the probe), "
            "so a subgoal cannot be computed from the state; pass append_achieved_goal=True (or None) to append it, "
            "or subgoal_dims=[...] to name its entries")):
        GoalEnvAdapter(Goal(layout="v", bounded=True), append_achieved_goal=False)
    a = GoalEnvAdapter(Goal(layout="vp", bounded=True), append_achieved_goal=False)
    assert a.append_achieved_goal is False and a.subgoal_dims.tolist() == [2, 3]


def test_subgoal_dims_given_are_taken_and_checked_against_the_observation_seen():
    a = GoalEnvAdapter(Goal(layout="vp", bounded=True), subgoal_dims=[[3, 0]])
    assert a.subgoal_dims.tolist() == [3, 0] and a.subgoal_dims.dtype == np.int64 and a.append_achieved_goal is False
    a = GoalEnvAdapter(Goal(layout="v", bounded=True), subgoal_dims=[3, 2], append_achieved_goal=True)
    assert a.subgoal_dims.tolist() == [3, 2] and a.append_achieved_goal is True
    assert a.observation_space["observation"].shape == (4,)
    a = GoalEnvAdapter(Goal(layout="v", bounded=True), subgoal_dims=[0, 1], append_achieved_goal=None)
    assert a.append_achieved_goal is False and a.observation_space["observation"].shape == (2,)
    a = GoalEnvAdapter(Goal(layout="v", bounded=True), subgoal_dims=[0, 1], append_achieved_goal=0)
    assert a.append_achieved_goal is False
    for dims, append, size in (([0, 4], False, 4), ([-1, 0], False, 4), ([0], False, 4), ([0, 1, 2], False, 4),
                               ([0, 6], True, 6), ([-1, 5], True, 6), ([], True, 6)):
        with pytest.raises(ValueError, match=message(f"subgoal_dims={dims}: need 2 observation indices in [0, {size})")):
            GoalEnvAdapter(Goal(layout="vp", bounded=True), subgoal_dims=dims, append_achieved_goal=append)
    assert GoalEnvAdapter(Goal(layout="vp", bounded=True), subgoal_dims=[3, 3]).subgoal_dims.tolist() == [3, 3]
    assert GoalEnvAdapter(Goal(layout="vp", bounded=True), subgoal_dims=[5, 4],
                          append_achieved_goal=True).subgoal_dims.tolist() == [5, 4]


def test_subgoal_dims_of_a_one_entry_observation():
    class One(Goal):
        def __init__(self):
            super().__init__(bounded=True)
            self.observation_space = spaces.Dict({
                "observation": spaces.Box(-1.0, 1.0, (1,)),
                "achieved_goal": spaces.Box(-1.0, 1.0, (1,)), "desired_goal": spaces.Box(-1.0, 1.0, (1,))})

        def compute_reward(self, achieved_goal, desired_goal, info):
            return (np.abs(np.asarray(achieved_goal) - desired_goal)[..., 0] <= 0.2).astype(np.float64)

        def _obs(self):
            return {"observation": self.pos[:1].copy(), "achieved_goal": self.pos[:1].copy(),
                    "desired_goal": GOAL[:1].copy()}

    a = GoalEnvAdapter(One(), subgoal_dims=[0])
    assert a.subgoal_dims.tolist() == [0]
    assert GoalEnvAdapter(One()).subgoal_dims.tolist() == [0]
    with pytest.raises(ValueError, match=message("subgoal_dims=[1]: need 1 observation indices in [0, 1)")):
        GoalEnvAdapter(One(), subgoal_dims=[1])


# ---------------------------------------------------------------------------- the probe
def test_the_probe_is_one_seeded_reset_and_three_seeded_uniform_actions():
    env = Goal(bounded=True)
    GoalEnvAdapter(env, probe_seed=11)
    assert env.resets == [(11, None)] and PROBE_STEPS == 3 and len(env.actions) == 3
    rng = np.random.default_rng(11)
    box = env.action_space
    for a in env.actions:
        assert a.dtype == np.float32 and np.array_equal(a, rng.uniform(box.low, box.high).astype(np.float32))
    env = Goal(bounded=True)
    GoalEnvAdapter(env)
    assert env.resets == [(0, None)]
    assert np.array_equal(env.actions[0], np.random.default_rng(0).uniform(box.low, box.high).astype(np.float32))


@pytest.mark.parametrize("end", [1, 2])
def test_the_probe_stops_at_the_end_of_an_episode(end):
    env = Goal(bounded=True, end_after=end)
    GoalEnvAdapter(env)
    assert len(env.actions) == end

    class Truncating(Goal):
        def step(self, action):
            obs, r, terminated, truncated, info = super().step(action)
            return obs, r, False, self.t >= end, info

    env = Truncating(bounded=True)
    GoalEnvAdapter(env)
    assert len(env.actions) == end


def test_the_probe_samples_a_space_that_is_not_a_box():
    env = Goal(bounded=True, discrete=True)
    env.action_space.seed(5)
    expected = spaces.Discrete(4, seed=5)
    GoalEnvAdapter(env)
    assert [int(x) for x in env.actions] == [int(expected.sample()) for _ in range(3)]


def test_the_probe_keeps_copies_of_every_observation():
    class Shared(Goal):
        """Hands out the same arrays each time, changed in place."""

        def _obs(self):
            if not hasattr(self, "_buf"):
                self._buf = {"observation": np.zeros(4), "achieved_goal": np.zeros(2), "desired_goal": GOAL.copy()}
            self._buf["observation"][:] = np.concatenate([self.vel, self.pos])
            self._buf["achieved_goal"][:] = self.pos
            return self._buf

    samples, info = GoalEnvAdapter._probe(Shared(bounded=True), 0)
    assert len(samples) == 4 and info == {"answer": 42}
    assert np.array_equal(samples[0][0], [0.0, 0.0, 0.5, -0.25]) and np.array_equal(samples[0][1], START)
    assert not np.array_equal(samples[1][1], samples[2][1])
    assert all(np.array_equal(o[2:], g) for o, g in samples)


# ---------------------------------------------------------------------------- finding the goal's entries
def test_find_goal_dims_matches_within_a_relative_tolerance():
    ag = np.array([[0.0, 3.0]])
    assert _find_goal_dims([(np.array([7.0, 1e-9, 3.0 + 3e-9]), ag[0])]).tolist() == [1, 2]
    assert _find_goal_dims([(np.array([7.0, 2e-9, 3.0]), ag[0])]) is None
    assert _find_goal_dims([(np.array([7.0, -1e-9, 3.0 - 3e-9]), ag[0])]).tolist() == [1, 2]
    assert _find_goal_dims([(np.array([0.0, 3.0 + 5e-9]), ag[0])]) is None
    assert _find_goal_dims([(np.array([-5.0, 3.0]), ag[0])]) is None
    out = _find_goal_dims([(np.array([5.0, 0.0, 3.0]), ag[0])])
    assert out.dtype == np.int64 and out.tolist() == [1, 2]


def test_find_goal_dims_needs_the_match_at_every_sample_and_distinct_entries():
    s1 = (np.array([1.0, 2.0, 1.0, 2.0]), np.array([1.0, 2.0]))
    s2 = (np.array([1.0, 9.0, 1.0, 2.0]), np.array([1.0, 2.0]))
    assert _find_goal_dims([s1]).tolist() == [0, 1]
    assert _find_goal_dims([s1, s2]).tolist() == [0, 3]
    same = [(np.array([4.0, 0.0, 4.0]), np.array([4.0, 4.0]))]
    assert _find_goal_dims(same).tolist() == [0, 2]
    assert _find_goal_dims([(np.array([4.0, 0.0]), np.array([4.0, 4.0]))]) is None
    assert _find_goal_dims([(np.array([4.0, 0.0]), np.array([1.0, 4.0]))]) is None
    assert _find_goal_dims([(np.array([1.0, 4.0]), np.array([1.0, 3.0]))]) is None
    three = [(np.array([2.0, 1.0, 2.0, 3.0, 9.0]), np.array([1.0, 2.0, 3.0]))]
    assert _find_goal_dims(three).tolist() == [1, 0, 3]


# ---------------------------------------------------------------------------- the input checks
def test_the_observation_space_must_be_a_goal_dict():
    class Flat(Goal):
        def __init__(self):
            super().__init__()
            self.observation_space = spaces.Box(-1.0, 1.0, (3,))

    with pytest.raises(ValueError, match=message(
            "Flat: the observation space must be a Dict with keys ['observation', 'achieved_goal', 'desired_goal'] "
            f"(the gymnasium-robotics goal API); got {spaces.Box(-1.0, 1.0, (3,))}")):
        GoalEnvAdapter(Flat())
    for missing in ("observation", "achieved_goal", "desired_goal"):
        env = Goal()
        kept = {k: v for k, v in env.observation_space.spaces.items() if k != missing}
        env.observation_space = spaces.Dict(kept)
        with pytest.raises(ValueError, match="^Goal: the observation space must be a Dict with keys "):
            GoalEnvAdapter(env)


@pytest.mark.parametrize("key", ["observation", "achieved_goal", "desired_goal"])
@pytest.mark.parametrize("bad", [spaces.Discrete(3), spaces.Box(-1.0, 1.0, (2, 2)), spaces.Box(-1.0, 1.0, ())])
def test_each_goal_key_must_be_a_one_dimensional_box(key, bad):
    env = Goal()
    d = dict(env.observation_space.spaces)
    d[key] = bad
    env.observation_space = spaces.Dict(d)
    with pytest.raises(ValueError, match=message(f"Goal: observation[{key!r}] must be a 1-d Box; got {bad}")):
        GoalEnvAdapter(env)


def test_achieved_and_desired_goals_must_have_one_shape():
    env = Goal()
    d = dict(env.observation_space.spaces)
    d["desired_goal"] = spaces.Box(-1.0, 1.0, (3,))
    env.observation_space = spaces.Dict(d)
    with pytest.raises(ValueError, match=message("Goal: achieved_goal (2,) and desired_goal (3,) must have one shape")):
        GoalEnvAdapter(env)


def test_an_env_without_compute_reward_is_refused_by_its_label():
    class NoReward(gym.Env):
        def __init__(self):
            g = spaces.Box(-1.0, 1.0, (2,))
            self.observation_space = spaces.Dict({"observation": g, "achieved_goal": g, "desired_goal": g})
            self.action_space = g

    with pytest.raises(ValueError, match=message(
            "NoReward (in TimeLimit): no compute_reward(achieved_goal, desired_goal, info) in its wrapper chain; the "
            "adapter converts a goal env's sparse reward and cannot invent one")):
        GoalEnvAdapter(gym.wrappers.TimeLimit(NoReward(), 5))


def test_the_label_names_the_wrappers_in_the_messages():
    with pytest.raises(ValueError, match=r"^Goal \(in TimeLimit\): could not measure the success threshold"):
        GoalEnvAdapter(gym.wrappers.TimeLimit(Goal(kind="exact"), 5))


# ---------------------------------------------------------------------------- markers and rendering
def test_goals_are_placed_in_the_scene():
    env = Goal(bounded=True)
    a = GoalEnvAdapter(env, marker_z=0.75)
    out = a.goal_to_xyz([1, 2])
    assert out.tolist() == [1.0, 2.0, 0.75] and out.dtype == np.float64
    out = a.goal_to_xyz(np.array([[1, 2, 3]], np.int64))
    assert out.tolist() == [1.0, 2.0, 3.0] and out.dtype == np.float64 and out.shape == (3,)
    for size in (1, 4):
        with pytest.raises(ValueError, match=message(f"cannot place a {size}-d goal in the scene; only 2-d (x, y) and "
                                                     "3-d goals are drawn")):
            a.goal_to_xyz(np.zeros(size))


def test_set_markers_keeps_float_points_and_tuple_colours_and_skips_none():
    a = GoalEnvAdapter(Goal(bounded=True))
    assert a._markers == []
    a.set_markers([([1, 2], [1, 0, 0, 1]), (None, (0, 1, 0, 1)), (np.array([3, 4], np.int32), (0, 0, 1, 1))])
    assert len(a._markers) == 2
    (p1, c1), (p2, c2) = a._markers
    assert p1.dtype == np.float64 and p1.tolist() == [1.0, 2.0] and c1 == (1, 0, 0, 1)
    assert p2.dtype == np.float64 and p2.tolist() == [3.0, 4.0] and c2 == (0, 0, 1, 1)
    a.set_markers([])
    assert a._markers == []


class Viewer:
    def __init__(self):
        self.added = []

    def add_marker(self, **kw):
        self.added.append(kw)


class Renderer:
    def __init__(self):
        self.viewer, self.asked = Viewer(), []

    def _get_viewer(self, mode):
        self.asked.append(mode)
        return self.viewer


class Choice:
    def __init__(self, backend, failures=None):
        self.backend, self.failures = backend, failures or {}


def _rendering(monkeypatch, backend="egl", holder="self"):
    from hrl_edu import render

    monkeypatch.setattr(render, "backend_choice", lambda: Choice(backend, {"egl": "no GPU", "osmesa": "missing"}))
    env = Goal(bounded=True, render_mode="rgb_array")
    env.render = lambda: "frame"
    renderer = Renderer()
    if holder == "self":
        env.mujoco_renderer = renderer
    else:
        env.point_env = type("PointEnv", (), {})()
        env.point_env.mujoco_renderer = renderer
    return env, renderer


@pytest.mark.parametrize("holder", ["self", "inner"])
def test_markers_are_drawn_as_spheres_into_the_tasks_viewer(monkeypatch, holder):
    import mujoco

    env, renderer = _rendering(monkeypatch, holder=holder)
    a = GoalEnvAdapter(env, goal_threshold=[0.5, 0.25], marker_z=1.5)
    assert a.render() == "frame" and renderer.asked == []  # no markers: no viewer
    a.set_markers([([1, 2], (1, 0, 0, 1)), ([3, 4, 5], (0, 1, 0, 0.5))])
    assert a.render() == "frame" and renderer.asked == ["rgb_array"]
    first, second = renderer.viewer.added
    assert first["pos"].tolist() == [1.0, 2.0, 1.5] and second["pos"].tolist() == [3.0, 4.0, 5.0]
    for m, rgba in ((first, [1, 0, 0, 1]), (second, [0, 1, 0, 0.5])):
        assert m["size"].tolist() == [0.4, 0.4, 0.4] and m["rgba"].dtype == np.float32 and m["rgba"].tolist() == rgba
        assert m["type"] == mujoco.mjtGeom.mjGEOM_SPHERE
        assert set(m) == {"pos", "size", "rgba", "type"}


def test_render_without_a_gl_backend_says_what_was_tried(monkeypatch):
    from hrl_edu import render

    env, renderer = _rendering(monkeypatch, backend=None)
    a = GoalEnvAdapter(env)
    with pytest.raises(render.GLBackendError) as err:
        a.render()
    assert str(err.value) == render._no_backend_message({"egl": "no GPU", "osmesa": "missing"})


def test_markers_need_rgb_array_and_a_mujoco_renderer(monkeypatch):
    env, renderer = _rendering(monkeypatch)
    env.render_mode = "human"
    a = GoalEnvAdapter(env)
    a.set_markers([([0, 0], (1, 1, 1, 1))])
    with pytest.raises(ValueError, match=message("markers need render_mode='rgb_array' at construction; this env "
                                                 "has 'human'")):
        a.render()
    env, renderer = _rendering(monkeypatch)
    del env.mujoco_renderer
    env.other = type("Holder", (), {"mujoco_renderer": object()})()  # a renderer without _get_viewer
    a = GoalEnvAdapter(env)
    a.set_markers([([0, 0], (1, 1, 1, 1))])
    with pytest.raises(ValueError, match=message("Goal: no gymnasium MuJoCo renderer found to draw markers into")):
        a.render()


def test_the_module_lists_the_goal_keys():
    assert adapter_module.GOAL_KEYS == ("observation", "achieved_goal", "desired_goal")


# ---------------------------------------------------------------------------- written for the mutation run's survivors
def test_the_bisection_steps_the_goal_in_float64_for_a_float32_task():
    env = Goal(goal_dtype=np.float32)
    a = GoalEnvAdapter(env)
    assert abs(a.goal_threshold[0] - 0.25) < 1e-12
    probes = [c for c in env.calls if c[2] == {"answer": 42}][3:]
    assert all(g.dtype == np.float64 for _, g, _ in probes)


def test_thresholds_and_bounds_of_ints_or_nested_lists_become_flat_floats():
    a = GoalEnvAdapter(Goal(), goal_threshold=[1, 2], subgoal_threshold=np.array([1, 3], np.float32),
                       subgoal_low=[[-1, -2]], subgoal_high=[[1], [2]])
    assert a.goal_threshold.dtype == np.float64 and a.goal_threshold.tolist() == [1.0, 2.0]
    assert a.subgoal_threshold.dtype == np.float64 and a.subgoal_threshold.tolist() == [1.0, 3.0]
    assert a.subgoal_low.tolist() == [-1.0, -2.0] and a.subgoal_high.tolist() == [1.0, 2.0]


def test_the_info_given_reaches_the_tasks_reward():
    env = Terminating()
    a = GoalEnvAdapter(env, terminate_on_success=True)
    info = {"k": 1}
    assert a.compute_reward(START, START, info) == 0.0 and env.calls[-1][2] is info
    assert a.compute_terminated(START, START, info) and env.calls[-1][2] is info
    assert a.compute_terminated(START, START + 1) == np.False_ and env.calls[-1][2] is None
    env.reset_info = {"reset": 2}
    a.reset()
    assert env.calls[-1][2] == {"reset": 2}


def test_subgoal_dims_of_another_int_type_become_int64():
    a = GoalEnvAdapter(Goal(), subgoal_dims=np.array([3, 2], np.int32))
    assert a.subgoal_dims.dtype == np.int64 and a.subgoal_dims.tolist() == [3, 2]


@pytest.mark.parametrize("obs_dtype, goal_dtype", [(np.float32, np.float32), (np.float64, np.float32),
                                                   (np.float32, np.float64)])
def test_the_extended_observation_box_takes_the_wider_dtype(obs_dtype, goal_dtype):
    a = GoalEnvAdapter(Goal(layout="v", obs_dtype=obs_dtype, goal_dtype=goal_dtype))
    assert a.observation_space["observation"].dtype == np.result_type(obs_dtype, goal_dtype)
    assert a.observation_space["observation"].dtype == (np.float32 if obs_dtype == goal_dtype else np.float64)


@pytest.mark.parametrize("cap, shown", [(14, "[0.0, 0.01, 0.03, 0.06, 0.14, 1.0] (at"),
                                        (30, "[0.0, 0.01, 0.03, 0.06, 0.14, 0.3] ... (at")])
def test_the_refusal_lists_six_values_and_marks_more(cap, shown):
    class Steps(Goal):
        """1 in the box, 0 far away, floor(distance) / 100 (at most cap / 100) in between: 6 or 7 values."""

        def compute_reward(self, achieved_goal, desired_goal, info):
            hit = super().compute_reward(achieved_goal, desired_goal, info)
            d = np.linalg.norm(np.asarray(achieved_goal) - desired_goal, axis=-1)
            return np.where(hit == 1.0, 1.0, np.where(d > 50, 0.0, np.minimum(np.floor(d), cap) / 100))

    with pytest.raises(ValueError, match="^" + re.escape(f"Steps: compute_reward takes the values {shown} the goal 1.0,")):
        GoalEnvAdapter(Steps())
