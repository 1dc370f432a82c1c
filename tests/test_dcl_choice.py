"""DCL with something to choose: three graded sub-goals on the push, and each curriculum variant's probabilities
on a hand-made history (each test fails with its variant's sign or score swapped)."""

import numpy as np
import pytest

from hrl_edu import hsac, train
from hrl_edu.curriculum import CurriculumConfig, DynamicCurriculum
from hrl_edu.hsac import HSAC, HSACConfig
from hrl_edu.sac import DiscreteSACConfig, SACConfig

PUSH = "hrl_edu/ArmPush7DoF-v0"


def _history(variant, tau=0.5):
    """Three sub-goals, two updates each, constant reward and entropy: easy (0), learning (1), failing (2)."""
    c = DynamicCurriculum(3, CurriculumConfig(variant=variant, tau=tau))
    r, h = [0.0, -5.0, -10.0], [1.0, 0.5, 0.0]
    for i, succ in enumerate([(1.0, 1.0), (0.0, 1.0), (0.0, 0.0)]):
        for s in succ:
            c.update(i, r[i], h[i], s)
    return c


def _softmax(x, tau):
    e = np.exp(np.asarray(x) / tau)
    return e / e.sum()


def test_each_variant_gives_the_softmax_of_its_score_on_a_hand_made_history():
    # by hand: reward and entropy scaled by their running ranges to (1, .5, 0); fast success (1, .1, 0) after
    # a second visit with step 0.1, slow (1, .02, 0) with step 0.02
    d = np.array([0 + 0 + 0, 0.5 + 0.5 + 0.9, 1 + 1 + 1])
    lp = np.array([0.0, 0.1 - 0.02, 0.0])
    np.testing.assert_allclose(_history("paper").probabilities(), _softmax(-d, 0.5))  # favours the easy one
    np.testing.assert_allclose(_history("reverse").probabilities(), _softmax(d, 0.5))  # the failing one
    np.testing.assert_allclose(_history("learning_progress").probabilities(), _softmax(lp, 0.5))  # the changing
    assert np.argmax(_history("paper").probabilities()) == 0
    assert np.argmax(_history("reverse").probabilities()) == 2
    assert np.argmax(_history("learning_progress").probabilities()) == 1


def test_nudge_target_is_a_short_push_towards_the_goal():
    np.testing.assert_allclose(hsac.nudge_target([0.5, 0.0], [0.3, 0.0]), [0.5 - hsac.NUDGE, 0.0])
    np.testing.assert_allclose(hsac.nudge_target([0.5, 0.0], [0.45, 0.0]), [0.45, 0.0])  # nearer: the goal


def test_graded_push_has_three_subgoals_none_reached_at_the_start():
    e = train.make_env(PUSH)
    names = [s.name for s in hsac.subgoals_for(e, "graded")]
    assert names == ["behind", "nudge", "push"]
    assert [s.name for s in hsac.subgoals_for(e)] == ["behind", "push"]  # today's default set
    for seed in range(20):
        obs, _ = e.reset(seed=seed)
        sgs = hsac.check_subgoals(hsac.graded_push_subgoals(), obs)
        for sg in sgs[1:]:  # the block must move for nudge and push
            assert not sg.success(sg.achieved_of(obs), sg.target_of(obs, obs["desired_goal"])), (seed, sg.name)
        nudge, push = sgs[1], sgs[2]
        move = [np.linalg.norm(sg.target_of(obs, obs["desired_goal"]) - sg.achieved_of(obs)) for sg in (nudge, push)]
        assert move[0] < move[1]  # nudge asks for a shorter push than the task
    e.close()


def test_hsac_dcl_practises_three_options_with_curriculum_prob_one():
    e = train.make_env(PUSH)
    cfg = HSACConfig(subgoals="graded", curriculum_prob=1.0, learning_starts=10**9, batch_size=32,
                     meta_batch_size=8, buffer_size=5_000)
    agent = HSAC(e, cfg, SACConfig(hidden=(32, 32)), DiscreteSACConfig(hidden=(32, 32)), CurriculumConfig(), seed=0)
    assert agent.n == 3 and agent.curriculum.n == 3
    stats = agent.run_episode(e, train=True, seed=0)
    assert stats["chosen_curriculum"] == 1.0  # every training option from the curriculum
    assert {"p_behind", "p_nudge", "p_push"} <= set(stats)
    e.close()


def test_bad_subgoal_set_is_refused():
    with pytest.raises(ValueError, match="subgoals 'hard' unknown; allowed: default, graded"):
        HSACConfig(subgoals="hard")
    e = train.make_env("hrl_edu/ArmReach7DoF-v0")
    with pytest.raises(ValueError, match="no sub-goal set 'graded' for 'ArmReach7DoF-v0'"):
        hsac.subgoals_for(e, "graded")
    e.close()
