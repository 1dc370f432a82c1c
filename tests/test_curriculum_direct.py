"""hrl_edu.curriculum on tiny hand-made inputs: the scaling helpers at their edges, learning progress and the
running ranges of sub-goals visited once or never, the goal sampler's wiring, and the argument checks' messages.

Each test pins one behaviour that tests/test_curriculum_shaping.py and tests/test_curriculum_scaling.py leave open
(mutation testing found them: see data/benchmarks/mutation.md). Expected values are written out by hand.
"""


import numpy as np
import pytest
from messages import full

from hrl_edu.curriculum import (
    CurriculumConfig,
    CurriculumGoalSampler,
    DynamicCurriculum,
    difficulty,
    in_range,
    minmax,
    softmax,
)


# ------------------------------------------------------------------------- softmax, difficulty
def test_softmax_is_float64_and_refuses_a_zero_temperature():
    p = softmax(np.float32([0.0, 1.0]), 1.0)
    assert p.dtype == np.float64
    np.testing.assert_allclose(p, [1 / (1 + np.e), np.e / (1 + np.e)], rtol=1e-12)
    for bad in (0, -1.0):
        with pytest.raises(ValueError, match=full(f"tau must be > 0 (a temperature); got {bad}")):
            softmax([0.0, 1.0], bad)


def test_difficulty_is_the_weighted_sum_written_out():
    # reward and entropy scaled across the two sub-goals to (0, 1); success (0.25, 1)
    # D = w_r (1 - r) + w_h (1 - h) + w_s (1 - s) = (1 + 2 + 4 * 0.75, 0 + 0 + 0)
    assert difficulty([-3.0, 1.0], [0.5, 2.0], [0.25, 1.0], weights=(1.0, 2.0, 4.0)).tolist() == [6.0, 0.0]
    # scaled by given ranges instead: reward -1 of [-2, 2] is 0.25, entropy 1.5 of [1, 2] is 0.5
    d = difficulty([-1.0], [1.5], [0.5], weights=(1.0, 2.0, 4.0), ranges=((-2.0, 2.0), (1.0, 2.0)))
    assert d.tolist() == [0.75 + 2 * 0.5 + 4 * 0.5]


# ------------------------------------------------------------------------- the scaling helpers
def test_minmax_of_integers_and_of_equal_entries():
    assert minmax([1, 3, 2]).tolist() == [0.0, 1.0, 0.5]  # (x - 1) / 2
    flat = minmax([2, 2])  # ints, all equal: 0.5 each, as floats
    assert flat.dtype == np.float64 and flat.shape == (2,) and flat.tolist() == [0.5, 0.5]
    assert minmax([0.0, 1e-12]).tolist() == [0.0, 1.0]  # a span of exactly 1e-12 is still a span


def test_in_range_clips_and_an_empty_range_gives_one_half():
    assert in_range([-1.0, 0.5, 2.0], 0.0, 1.0).tolist() == [0.0, 0.5, 1.0]
    assert in_range([3.0, 5.0], 1.0, 5.0).tolist() == [0.5, 1.0]
    flat = in_range([2, 2], 1.0, 1.0)
    assert flat.dtype == np.float64 and flat.shape == (2,) and flat.tolist() == [0.5, 0.5]
    assert in_range([0.0, 1e-12], 0.0, 1e-12).tolist() == [0.5, 0.5]  # a range of 1e-12 counts as empty


def test_difficulty_of_integer_inputs_is_float_and_visited_may_be_zeros_and_ones():
    # weights (1, 0, 0): D = 1 - reward scaled across sub-goals = 1 - (0, .5, 1)
    assert difficulty([0, 1, 2], [0, 0, 0], [0, 0, 0], weights=(1.0, 0.0, 0.0)).tolist() == [1.0, 0.5, 0.0]
    # sub-goal 1 unvisited: scaled over 0 and 2 only (D = 1, 0), and it gets their mean
    assert difficulty([0, 5, 2], [0, 0, 0], [0, 0, 0], weights=(1, 0, 0), visited=[1, 0, 1]).tolist() == [1.0, 0.5, 0.0]


def test_difficulty_argument_errors():
    with pytest.raises(ValueError, match=full("reward, entropy, success must be 1-D of one length; got (2, 1), (2, 1), "
                                              "(2, 1)")):
        difficulty(np.zeros((2, 1)), np.zeros((2, 1)), np.zeros((2, 1)))
    with pytest.raises(ValueError, match=full("reward, entropy, success must be 1-D of one length; got (2,), (3,), "
                                              "(2,)")):
        difficulty(np.zeros(2), np.zeros(3), np.zeros(2))
    with pytest.raises(ValueError, match=full("weights must be 3 numbers (reward, entropy, success); got shape (2,)")):
        difficulty([0.0], [0.0], [0.0], weights=(1.0, 1.0))


def test_config_checks_and_their_messages():
    CurriculumConfig(smoothing=1.0, slow_smoothing=0.5)  # smoothing 1 is allowed
    with pytest.raises(ValueError, match=full("scaling 'zscore' unknown; allowed: running, across")):
        CurriculumConfig(scaling="zscore")
    with pytest.raises(ValueError, match=full("variant 'easy' unknown; allowed: paper, reverse, learning_progress")):
        CurriculumConfig(variant="easy")
    for smoothing, slow in ((1.5, 0.02), (0.1, 0.0), (0.1, 0.1), (0.1, 0.2)):
        with pytest.raises(ValueError, match=full(f"need 0 < slow_smoothing < smoothing <= 1; got smoothing={smoothing}, "
                                                  f"slow_smoothing={slow}")):
            CurriculumConfig(smoothing=smoothing, slow_smoothing=slow)


def test_a_curriculum_of_one_subgoal_and_its_seeded_generator():
    one = DynamicCurriculum(1)
    assert one.probabilities().tolist() == [1.0] and one.sample() == 0
    assert one.counts.dtype == np.int64  # visit counts are integers
    assert DynamicCurriculum(2).rng.bit_generator.state == np.random.default_rng(0).bit_generator.state  # seed 0
    assert DynamicCurriculum(2, seed=3).rng.bit_generator.state == np.random.default_rng(3).bit_generator.state


def test_update_counts_visits_and_refuses_an_index_out_of_range():
    c = DynamicCurriculum(2)
    for _ in range(3):
        c.update(1, 0.0, 0.0, 1.0)
    assert c.counts.tolist() == [0, 3]
    for bad in (2, -1):
        with pytest.raises(ValueError, match=full(f"sub-goal index {bad} out of range [0, 2)")):
            c.update(bad, 0.0, 0.0, 1.0)


# ------------------------------------------------------------------------- learning progress, running ranges
def test_learning_progress_of_a_subgoal_visited_once_is_zero_and_an_unvisited_one_gets_the_mean():
    c = DynamicCurriculum(3, CurriculumConfig(variant="learning_progress", smoothing=0.1, slow_smoothing=0.02))
    c.update(0, 0.0, 0.0, 0.0)
    c.update(0, 0.0, 0.0, 1.0)  # fast 0.1, slow 0.02: progress 0.08
    c.update(1, 0.0, 0.0, 1.0)  # visited once: fast = slow = 1, no progress
    np.testing.assert_allclose(c.learning_progress(), [0.08, 0.0, 0.04])


def test_a_checkpoint_keeps_running_ranges_wider_than_the_current_values():
    c = DynamicCurriculum(2, CurriculumConfig(smoothing=1.0, slow_smoothing=0.5))
    c.update(0, reward=-1.0, entropy=2.0, success=0.0)
    c.update(0, reward=0.0, entropy=1.0, success=0.0)  # smoothing 1: the values are now (0, 1), the ranges wider
    again = DynamicCurriculum(2)
    again.load_state_dict(c.state_dict())
    assert again.ranges.tolist() == [[-1.0, 0.0], [1.0, 2.0]]


def test_ranges_rebuilt_from_an_old_checkpoint_use_the_visited_subgoals_only():
    c = DynamicCurriculum(3)
    c.update(0, -1.0, 0.5, 0.0)
    c.update(1, -0.5, 1.5, 1.0)  # sub-goal 2 never visited: its zeros are not values
    old = {k: v for k, v in c.state_dict().items() if k != "ranges"}
    rebuilt = DynamicCurriculum(3)
    rebuilt.load_state_dict(old)
    assert rebuilt.ranges.tolist() == [[-1.0, -0.5], [0.5, 1.5]]
    none = {k: v for k, v in DynamicCurriculum(2).state_dict().items() if k != "ranges"}
    empty = DynamicCurriculum(2)
    empty.load_state_dict(none)  # nothing visited: the empty range
    assert empty.ranges.tolist() == [[np.inf, -np.inf], [np.inf, -np.inf]]


# ------------------------------------------------------------------------- the goal sampler
def test_goal_sampler_wires_config_and_seeds_and_returns_float64_goals():
    cfg = CurriculumConfig(variant="reverse")
    s = CurriculumGoalSampler([lambda r: [1, 2], lambda r: np.float32([3.0, 4.0])], (2,), cfg, seed=5)
    assert s.curriculum.config is cfg and s.curriculum.n == 2
    assert s.curriculum.rng.bit_generator.state == np.random.default_rng(5).bit_generator.state
    assert s.rng.bit_generator.state == np.random.default_rng(6).bit_generator.state
    d = CurriculumGoalSampler([lambda r: r.uniform(size=2)], (2,))  # default seed 0
    assert d.curriculum.rng.bit_generator.state == np.random.default_rng(0).bit_generator.state
    assert d.rng.bit_generator.state == np.random.default_rng(1).bit_generator.state
    for _ in range(4):
        g = s.next_goal()
        assert g.dtype == np.float64 and g.shape == (2,)
        assert g.tolist() == ([1.0, 2.0] if s.current == 0 else [3.0, 4.0])


def test_goal_sampler_reports_to_the_active_region_only():
    s = CurriculumGoalSampler([lambda r: np.zeros(1), lambda r: np.ones(1)], (1,), seed=0)
    with pytest.raises(RuntimeError, match=full("report() before next_goal(): no region is active")):
        s.report(0.0, 0.0, 1.0)
    s.next_goal()
    i = s.current
    s.report(-2.0, 0.5, 1.0)
    c = s.curriculum
    assert c.counts.tolist() == [1 if j == i else 0 for j in range(2)]
    assert (c.reward[i], c.entropy[i], c.success[i]) == (-2.0, 0.5, 1.0)


def test_goal_sampler_errors():
    with pytest.raises(ValueError, match=full("the set of goal regions is empty; give at least one region sampler")):
        CurriculumGoalSampler([], (2,))
    s = CurriculumGoalSampler([lambda r: np.zeros(3)], (2,))
    with pytest.raises(ValueError, match=full("region 0 returned a goal of shape (3,); expected (2,)")):
        s.next_goal()
