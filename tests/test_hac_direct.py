"""hrl_edu.hac's pure helpers on tiny hand-made inputs: HACConfig's checks and their messages, the default time
scales, the hindsight-goal transitions' dtypes and strategies, the goal window and the buffer-capacity rule.

Each test pins one behaviour that tests/test_hac.py leaves open (mutation testing found them: see
data/benchmarks/mutation.md). Expected values are written out here, not computed by hrl_edu.
"""

import math

import numpy as np
import pytest
from messages import full

from hrl_edu import hac
from hrl_edu.hac import HACConfig

# ----------------------------------------------------------------------------- default_time_scales


def test_default_time_scales_table_and_the_rule_beyond_three_levels():
    assert hac.default_time_scales(1) == (500,)
    assert hac.default_time_scales(2) == (20, 25)
    assert hac.default_time_scales(3) == (8, 8, 8)
    assert hac.default_time_scales(4) == (5, 5, 5, 5)  # 500 ** 0.25 = 4.73
    assert hac.default_time_scales(5) == (4,) * 5  # 500 ** 0.2 = 3.47
    assert all(type(h) is int for h in hac.default_time_scales(4))


# ----------------------------------------------------------------------------- HACConfig


def test_levels_must_be_an_int_of_at_least_one():
    for bad in (0, -1, True, 2.0, "2"):
        with pytest.raises(ValueError, match=full(
                f"levels must be an int >= 1 (1 = flat, 2 or 3 as in the papers); got {bad!r}")):
            HACConfig(levels=bad)
    cfg = HACConfig(levels=np.int64(1))
    assert cfg.levels == 1 and type(cfg.levels) is int and cfg.time_scales == (500,)


def test_time_scales_must_be_ints_of_at_least_one_and_become_ints():
    with pytest.raises(ValueError, match=full("time_scales must be a tuple of ints >= 1, one per level; got 5")):
        HACConfig(time_scales=5)
    for bad in ((), (20, 0), (20, True), (20, 2.5)):
        with pytest.raises(ValueError, match=full(
                f"time_scales must be ints >= 1, one per level (level 0 first); got {bad!r}")):
            HACConfig(time_scales=bad)
    cfg = HACConfig(time_scales=[1, 25.0])
    assert cfg.time_scales == (1, 25) and all(type(h) is int for h in cfg.time_scales)


def test_a_default_time_scales_follows_the_number_of_levels_and_a_chosen_one_stays():
    assert HACConfig(levels=3).time_scales == (8, 8, 8)
    assert HACConfig(levels=2, time_scales=(500,)).time_scales == (20, 25)  # 1 level's default
    assert HACConfig(levels=3, time_scales=(10, 10)).time_scales == (10, 10)
    assert HACConfig(levels=2, time_scales=(8, 8, 8)).time_scales == (20, 25)


def test_learner_and_hindsight_goal_must_be_known_names():
    with pytest.raises(ValueError, match=full("learner must be one of ['ddpg', 'sac']; got 'td3'")):
        HACConfig(learner="td3")
    with pytest.raises(ValueError, match=full(
            "hindsight_goal must be one of ['future', 'final', 'episode', 'hac']; got 'nearest'")):
        HACConfig(hindsight_goal="nearest")
    for name in ("future", "final", "episode", "hac"):
        assert HACConfig(hindsight_goal=name).hindsight_goal == name
    assert HACConfig(learner="sac").learner == "sac"


@pytest.mark.parametrize("name", ["subgoal_test_prob", "random_action_prob", "gamma"])
def test_probabilities_take_the_closed_unit_interval(name):
    for ok in (0.0, 1.0):
        assert getattr(HACConfig(**{name: ok}), name) == ok
    for bad in (-0.1, 1.5):
        with pytest.raises(ValueError, match=full(f"{name} must be in [0, 1]; got {bad!r}")):
            HACConfig(**{name: bad})


@pytest.mark.parametrize("name, low", [
    ("n_sampled_goal", 0), ("n_hindsight_goals", 1), ("updates_per_episode", 0), ("batch_size", 1),
    ("buffer_episodes", 1), ("max_buffer_size", 1), ("learning_starts_episodes", 0), ("min_buffer_size", 0),
    ("l0_goal_horizon", 0)])
def test_counts_are_ints_from_their_lower_end(name, low):
    assert getattr(HACConfig(**{name: low}), name) == low
    assert getattr(HACConfig(**{name: np.int64(low + 1)}), name) == low + 1
    for bad in (low - 1, True, float(low + 1)):
        with pytest.raises(ValueError, match=full(f"{name} must be an int >= {low}; got {bad!r}")):
            HACConfig(**{name: bad})


def test_l0_updates_per_episode_is_none_or_an_int_of_at_least_zero():
    assert HACConfig().l0_updates_per_episode is None
    cfg = HACConfig(l0_updates_per_episode=3.0)
    assert cfg.l0_updates_per_episode == 3 and type(cfg.l0_updates_per_episode) is int
    assert HACConfig(l0_updates_per_episode=0).l0_updates_per_episode == 0
    for bad in (-1, True, 2.5):
        with pytest.raises(ValueError, match=full(
                f"l0_updates_per_episode must be None or an int >= 0; got {bad!r}")):
            HACConfig(l0_updates_per_episode=bad)


def test_subgoal_radius_is_none_or_a_finite_positive_float():
    assert HACConfig().subgoal_radius is None
    cfg = HACConfig(subgoal_radius=2)
    assert cfg.subgoal_radius == 2.0 and type(cfg.subgoal_radius) is float
    for bad in (0, -1.0, math.inf, math.nan):
        with pytest.raises(ValueError, match=full(
                f"subgoal_radius must be None or a finite number > 0; got {bad!r}")):
            HACConfig(subgoal_radius=bad)


@pytest.mark.parametrize("name", ["atomic_noise", "subgoal_noise"])
def test_noise_fractions_are_at_least_zero(name):
    assert getattr(HACConfig(**{name: 0.0}), name) == 0.0
    with pytest.raises(ValueError, match=full(f"{name} must be >= 0; got -0.1")):
        HACConfig(**{name: -0.1})


def test_check_lengths_message_gives_the_default_for_the_levels():
    cfg = HACConfig(levels=3, time_scales=(10, 10))
    with pytest.raises(ValueError, match=full(
            "time_scales=(10, 10) has 2 entries but levels=3; give one H per level, level 0 first, "
            "e.g. --set time_scales=8,8,8")):
        cfg.check_lengths()
    HACConfig(levels=3, time_scales=(10, 10, 10)).check_lengths()


# ----------------------------------------------------------------------------- the transition maths


def test_goal_reward_hindsight_action_and_subgoal_penalty_types():
    assert hac.goal_reward(True) == (0.0, 1.0) and hac.goal_reward(False) == (-1.0, 0.0)
    a = hac.hindsight_action(2, np.array([1, 2]), False, np.array([3, 4]))
    assert a.dtype == np.float32 and a.tolist() == [3.0, 4.0]
    src = np.array([1.0, 2.0])
    b = hac.hindsight_action(0, src, True, None)
    b[0] = 9.0
    assert src[0] == 1.0  # a new array
    p = hac.subgoal_penalty(True, True, 7)
    assert p == (-7.0, 1.0) and type(p[0]) is float


def _reward(achieved, desired, info=None):
    return -(np.abs(achieved - desired).max(-1) > 0.5).astype(np.float64)  # float64: the output is cast


def test_hindsight_goal_transitions_final_goals_and_dtypes():
    ag = np.array([[0.0], [1.0], [2.0]])  # float64 in
    out = hac.hindsight_goal_transitions(ag, _reward, np.random.default_rng(0), "final", n_sampled_goal=2)
    assert out["row"].tolist() == [0, 0, 1, 1, 2, 2] and out["row"].dtype == np.int64
    assert out["goal"].tolist() == [[2.0]] * 6 and out["goal"].dtype == np.float32
    assert out["reward"].tolist() == [-1.0, -1.0, -1.0, -1.0, 0.0, 0.0] and out["reward"].dtype == np.float32
    assert out["terminated"].tolist() == [0.0, 0.0, 0.0, 0.0, 1.0, 1.0] and out["terminated"].dtype == np.float32


def test_hindsight_goal_transitions_with_no_goal_is_empty_of_the_right_shapes():
    ag = np.zeros((3, 2))
    out = hac.hindsight_goal_transitions(ag, _reward, np.random.default_rng(0), "future", n_sampled_goal=0)
    assert out["row"].shape == (0,) and out["row"].dtype == np.int64
    assert out["goal"].shape == (0, 2) and out["goal"].dtype == np.float32
    for key in ("reward", "terminated"):
        assert out[key].shape == (0,) and out[key].dtype == np.float32


def test_hindsight_goal_transitions_hac_relabels_every_transition_per_goal_in_float32():
    ag = np.array([[0.0], [1.0], [2.0], [3.0]])
    out = hac.hindsight_goal_transitions(ag, _reward, np.random.default_rng(0), "hac", n_hindsight_goals=1)
    # one goal: the last achieved one only
    assert out["row"].tolist() == [0, 1, 2, 3] and out["row"].dtype == np.int64
    assert out["goal"].tolist() == [[3.0]] * 4 and out["goal"].dtype == np.float32
    assert out["reward"].tolist() == [-1.0, -1.0, -1.0, 0.0] and out["reward"].dtype == np.float32
    assert out["terminated"].tolist() == [0.0, 0.0, 0.0, 1.0] and out["terminated"].dtype == np.float32
    out = hac.hindsight_goal_transitions(ag, _reward, np.random.default_rng(0), "hac", n_hindsight_goals=3)
    assert out["row"].tolist() == [0, 1, 2, 3] * 3 and out["goal"][8:].tolist() == [[3.0]] * 4


def test_hindsight_goal_transitions_episode_draws_goals_of_the_whole_attempt():
    ag = np.arange(5.0)[:, None]
    out = hac.hindsight_goal_transitions(ag, _reward, np.random.default_rng(0), "episode", n_sampled_goal=40)
    goals = out["goal"][:, 0]
    assert set(goals.tolist()) == {0.0, 1.0, 2.0, 3.0, 4.0}
    assert np.any(goals < out["row"])  # not only future goals
    np.testing.assert_array_equal(out["reward"], np.where(goals == out["row"], 0.0, -1.0))


def test_window_goal_indices_are_uniform_on_the_clipped_window():
    rows = np.array([0, 2, 4])
    u = np.random.default_rng(3).random(3)
    last = np.array([2, 4, 4])  # min(t + 2, T - 1) with T = 5
    expected = rows + np.floor(u * (last - rows + 1)).astype(np.int64)
    idx = hac.window_goal_indices(rows.tolist(), 5, 2, np.random.default_rng(3))
    assert idx.dtype == np.int64 and idx.tolist() == expected.tolist()
    many = hac.window_goal_indices(np.zeros(2000, np.int64), 10, 3, np.random.default_rng(0))
    assert set(many.tolist()) == {0, 1, 2, 3}
    assert np.all(np.abs(np.bincount(many) / 2000 - 0.25) < 0.04)
    at_end = hac.window_goal_indices(np.full(200, 8), 10, 3, np.random.default_rng(0))
    assert set(at_end.tolist()) == {8, 9}


def test_buffer_capacity_per_level_with_hac_goals_and_three_levels():
    cfg = HACConfig(levels=3, time_scales=(2, 3, 4), hindsight_goal="hac", n_hindsight_goals=2, n_sampled_goal=7,
                    subgoal_test_prob=0.5, buffer_episodes=10, max_buffer_size=10**9)
    assert hac.buffer_capacity(0, cfg) == 2 * 3 * 3 * 4 * 10  # H_0 (1 + 2), 12 attempts, no penalties
    assert hac.buffer_capacity(1, cfg) == (3 * 3 + 2) * 4 * 10  # ceil(0.5 * 3) = 2 penalties
    assert hac.buffer_capacity(2, cfg) == (4 * 3 + 2) * 1 * 10
    assert type(hac.buffer_capacity(0, cfg)) is int
    capped = HACConfig(levels=3, time_scales=(2, 3, 4), n_sampled_goal=1, buffer_episodes=10, max_buffer_size=100)
    assert hac.buffer_capacity(0, capped) == 100  # 2 * 2 * 12 * 10 = 480, capped
    assert hac.buffer_capacity(2, capped) == 100  # (8 + ceil(0.3 * 4) = 2) * 10 = 100 exactly
    tiny = HACConfig(levels=2, time_scales=(3, 5), n_sampled_goal=2, max_buffer_size=1)
    assert hac.buffer_capacity(1, tiny) == 5 * 4  # never below one worst-case attempt, H (2 + n_g)
    with pytest.raises(ValueError, match="one H per level"):
        hac.buffer_capacity(0, HACConfig(levels=3, time_scales=(10, 10)))


def test_hindsight_goal_transitions_defaults_are_future_with_four_goals_and_hac_with_two():
    ag = np.arange(3.0)[:, None]
    out = hac.hindsight_goal_transitions(ag, _reward, np.random.default_rng(0))
    assert out["row"].tolist() == [0] * 4 + [1] * 4 + [2] * 4
    assert np.all(out["goal"][:, 0] >= out["row"])  # future goals
    out = hac.hindsight_goal_transitions(ag, _reward, np.random.default_rng(0), "hac")
    assert out["row"].tolist() == [0, 1, 2] * 2


def test_hindsight_goal_transitions_hand_reward_fn_float32_goals():
    seen = []

    def reward(achieved, desired, info=None):
        seen.append((achieved.dtype, desired.dtype))
        return _reward(achieved, desired)

    ag = np.array([[0.0], [1.0]])  # float64 in
    for strategy in ("future", "hac"):
        hac.hindsight_goal_transitions(ag, reward, np.random.default_rng(0), strategy, 2, 2)
    assert seen and all(s == (np.float32, np.float32) for s in seen)


def test_hindsight_goal_transitions_of_one_transition_and_one_goal():
    out = hac.hindsight_goal_transitions(np.array([[5.0]]), _reward, np.random.default_rng(0), "future", 1)
    assert out["row"].tolist() == [0] and out["goal"].tolist() == [[5.0]]
    assert out["reward"].tolist() == [0.0] and out["terminated"].tolist() == [1.0]


def test_subgoal_radius_below_one_is_allowed():
    assert HACConfig(subgoal_radius=0.5).subgoal_radius == 0.5
