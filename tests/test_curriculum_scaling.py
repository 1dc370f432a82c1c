"""HSAC-DCL's difficulty: a small difference between sub-goals stays small; unvisited sub-goals stay out of it."""

import numpy as np
import pytest

from hrl_edu.curriculum import CurriculumConfig, DynamicCurriculum, difficulty


def _two_subgoals(scaling):
    """Two sub-goals equal in reward and success whose entropies differ by 0.01 nats after a wider history."""
    c = DynamicCurriculum(2, CurriculumConfig(scaling=scaling, smoothing=1.0, slow_smoothing=0.5))
    c.update(0, reward=-1.0, entropy=-2.0, success=0.0)  # early: a wide range of both statistics
    c.update(1, reward=0.0, entropy=1.0, success=0.0)
    c.update(0, reward=-0.5, entropy=0.50, success=0.5)
    c.update(1, reward=-0.5, entropy=0.51, success=0.5)
    return c.difficulty()


def test_entropy_noise_moves_difficulty_by_a_little_with_the_running_range():
    d = _two_subgoals("running")
    assert abs(d[0] - d[1]) == pytest.approx(0.01 / 3.0)  # 0.01 of a running entropy range of 3
    d_across = _two_subgoals("across")
    assert abs(d_across[0] - d_across[1]) == pytest.approx(1.0)  # min-max across two sub-goals: a full unit


def test_unvisited_subgoals_do_not_enter_the_scaling():
    c = DynamicCurriculum(3, CurriculumConfig(scaling="across"))
    c.update(0, reward=-1.0, entropy=0.0, success=0.0)
    c.update(1, reward=-0.5, entropy=1.0, success=1.0)
    d = c.difficulty()
    np.testing.assert_allclose(d[:2], difficulty([-1.0, -0.5], [0.0, 1.0], [0.0, 1.0]))  # as if sub-goal 2 absent
    assert d[2] == pytest.approx(d[:2].mean())
    assert np.allclose(DynamicCurriculum(3).probabilities(), 1 / 3)  # none visited: uniform
    lp = DynamicCurriculum(3, CurriculumConfig(variant="learning_progress"))
    lp.update(0, 0.0, 0.0, 1.0)
    assert lp.learning_progress()[2] == pytest.approx(lp.learning_progress()[0])


def test_running_ranges_survive_a_checkpoint():
    c = DynamicCurriculum(2)
    c.update(0, -1.0, 0.5, 0.0)
    c.update(1, 0.0, 1.5, 1.0)
    again = DynamicCurriculum(2)
    again.load_state_dict(c.state_dict())
    np.testing.assert_array_equal(again.difficulty(), c.difficulty())
    old = {k: v for k, v in c.state_dict().items() if k != "ranges"}  # saved before the running ranges
    rebuilt = DynamicCurriculum(2)
    rebuilt.load_state_dict(old)
    np.testing.assert_array_equal(rebuilt.ranges, [[-1.0, 0.0], [0.5, 1.5]])
    with pytest.raises(ValueError, match="scaling"):
        CurriculumConfig(scaling="zscore")
