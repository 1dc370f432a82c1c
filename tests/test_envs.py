"""The goal-environment contract, checked on every hrl-edu env."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

import hrl_edu
from hrl_edu import envs
from hrl_edu.envs.point import ROOM_SIGNS, room_of

ENV_IDS = envs.env_ids()
POINT_IDS = ["hrl_edu/PointReach-v0", "hrl_edu/PointFourRooms-v0"]


@pytest.fixture(params=POINT_IDS)
def env(request):
    e = gym.make(request.param)
    yield e
    e.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_env_checker_passes(env_id):
    e = gym.make(env_id, render_mode="rgb_array")
    check_env(e.unwrapped)
    e.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_dict_observation_and_shapes(env_id):
    env = gym.make(env_id)
    obs, info = env.reset(seed=0)
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"}
    assert obs["achieved_goal"].shape == obs["desired_goal"].shape == env.unwrapped.goal_threshold.shape
    assert "is_success" in info


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_stepped_reward_equals_compute_reward(env_id):
    env = gym.make(env_id)
    obs, _ = env.reset(seed=1)
    env.action_space.seed(0)
    for _ in range(200):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert r == env.unwrapped.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
        assert info["is_success"] == float(r == 0.0)
        assert term is False  # goal envs do not terminate on success by default
        if trunc:
            obs, _ = env.reset()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_truncation_comes_from_time_limit_not_termination(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    steps, trunc = 0, False
    while not trunc:
        _, _, term, trunc, _ = env.step(np.zeros(env.action_space.shape, env.action_space.dtype))
        assert not term
        steps += 1
    assert steps == env.spec.max_episode_steps


@settings(max_examples=50, deadline=None)
@given(
    lead=st.lists(st.integers(1, 4), min_size=0, max_size=3),
    seed=st.integers(0, 2**31 - 1),
)
def test_compute_reward_vectorised_over_leading_axes(lead, seed):
    e = gym.make("hrl_edu/PointFourRooms-v0").unwrapped
    rng = np.random.default_rng(seed)
    shape = tuple(lead) + (2,)
    a = rng.uniform(-2, 2, shape)
    d = a + rng.normal(0, 0.1, shape)
    r = e.compute_reward(a, d, None)
    assert r.shape == tuple(lead)
    # equal to the per-element reward, and to the per-dimension threshold rule
    flat = [e.compute_reward(x, y, None) for x, y in zip(a.reshape(-1, 2), d.reshape(-1, 2), strict=True)]
    np.testing.assert_array_equal(r.reshape(-1), np.array(flat))
    expect = np.where(np.all(np.abs(a - d) < 0.1, axis=-1), 0.0, -1.0)
    np.testing.assert_array_equal(r, expect)


def test_reward_is_per_dimension_not_euclidean():
    e = gym.make("hrl_edu/PointReach-v0").unwrapped
    # 0.049 in each coordinate: Euclidean 0.069 > 0.05, but per-dimension it is a success
    assert e.compute_reward(np.array([0.0, 0.0]), np.array([0.049, 0.049]), None) == 0.0
    assert e.compute_reward(np.array([0.0, 0.0]), np.array([0.051, 0.0]), None) == -1.0


def test_four_rooms_goal_and_start_in_different_rooms():
    e = gym.make("hrl_edu/PointFourRooms-v0")
    for seed in range(50):
        obs, _ = e.reset(seed=seed)
        g, s = obs["desired_goal"], obs["observation"][:2]
        assert room_of(g) != room_of(s)
        assert np.all(np.abs(g) >= 0.75) and np.all(np.abs(g) <= 1.625)
    assert ROOM_SIGNS.shape == (4, 2)


def test_walls_block_the_point():
    e = gym.make("hrl_edu/PointFourRooms-v0").unwrapped
    e.reset(seed=0, options={"goal": np.array([1.0, 1.0])})
    e.data.qpos[:2] = [-0.5, 0.5]  # NW room; the centre wall (x=0, |y|<0.875) is east of here
    e.data.qvel[:] = 0
    for _ in range(40):
        obs, *_ = e.step(np.array([1.0, 0.0], np.float32))
    assert obs["observation"][0] < -0.1, "the point passed through the centre wall"


def test_project_to_subgoal_vectorised():
    e = gym.make("hrl_edu/PointFourRooms-v0").unwrapped
    states = np.random.default_rng(0).normal(size=(7, 3, 4))
    assert e.project_to_subgoal(states).shape == (7, 3, 2)
    assert e.subgoal_low.shape == e.subgoal_high.shape == e.subgoal_threshold.shape == (2,)
    ev = envs.point.PointFourRoomsEnv(subgoal_velocity=True)
    assert ev.project_to_subgoal(states).shape == (7, 3, 4)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_seeded_reset_is_reproducible(env_id):
    env = gym.make(env_id)
    a, _ = env.reset(seed=42)
    b, _ = env.reset(seed=42)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])


# -- bad input ---------------------------------------------------------------------------------


def test_unknown_env_id_names_the_allowed_ids():
    with pytest.raises(ValueError, match="PointFourRooms-v0"):
        envs.make("hrl_edu/PointFourRoom-v0")


def test_goal_of_wrong_shape(env):
    with pytest.raises(ValueError, match=r"goal must have shape \(2,\)"):
        env.reset(options={"goal": np.zeros(3)})
    with pytest.raises(ValueError, match="shape"):
        env.unwrapped.compute_reward(np.zeros((4, 3)), np.zeros((4, 3)), None)


def test_goal_outside_space(env):
    with pytest.raises(ValueError, match="outside the goal space"):
        env.reset(options={"goal": np.array([5.0, 0.0])})


def test_action_outside_space_is_an_error_not_clipped(env):
    env.reset(seed=0)
    with pytest.raises(ValueError, match="outside the action space"):
        env.step(np.array([1.5, 0.0], np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3, np.float32))


def test_make_accepts_short_names():
    e = envs.make("PointReach-v0")
    assert e.spec.id == "hrl_edu/PointReach-v0"
    assert hrl_edu.__version__
