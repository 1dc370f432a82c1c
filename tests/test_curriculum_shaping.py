"""Curriculum probabilities and potential-based shaping: invariants on tiny inputs."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrl_edu.curriculum import CurriculumConfig, CurriculumGoalSampler, DynamicCurriculum, difficulty, softmax
from hrl_edu.shaping import negative_distance, ng_shaping, paper_shaping, shaped_reward


@given(st.lists(st.floats(-50, 50), min_size=1, max_size=8), st.floats(0.01, 100))
def test_softmax_is_a_distribution_and_exact(d, tau):
    p = softmax(-np.array(d), tau)
    assert np.isclose(p.sum(), 1.0) and (p >= 0).all()
    # the reference, in exact rational arithmetic on exp of the shifted scores (no overflow at any tau)
    from fractions import Fraction
    from math import exp

    z = [exp((min(d) - x) / tau) for x in d]  # in (0, 1]: never overflows; underflow to 0 is the exact limit
    total = sum(Fraction(v) for v in z)
    want = np.array([float(Fraction(v) / total) for v in z])
    np.testing.assert_allclose(p, want, rtol=1e-9, atol=1e-12)


def test_temperature_limits():
    d = np.array([0.2, 1.0, 3.0])
    np.testing.assert_allclose(softmax(-d, 1e6), np.full(3, 1 / 3), atol=1e-5)
    np.testing.assert_allclose(softmax(-d, 1e-3), [1.0, 0.0, 0.0], atol=1e-9)  # the argmin of D


def test_difficulty_rises_when_success_falls():
    c = DynamicCurriculum(2, CurriculumConfig(smoothing=0.5))
    for _ in range(5):
        c.update(0, reward=-10, entropy=1.0, success=1.0)
        c.update(1, reward=-10, entropy=1.0, success=1.0)
    before = c.difficulty()[1]
    for _ in range(5):
        c.update(1, reward=-10, entropy=1.0, success=0.0)
    assert c.difficulty()[1] > before
    assert c.probabilities()[1] < 0.5  # the paper's form now favours the easy sub-goal 0 ...
    c.config.variant = "reverse"
    assert c.probabilities()[1] > 0.5  # ... the reverse form the hard one


def test_low_reward_entropy_success_each_raise_difficulty():
    base = difficulty([0.0, 0.0], [0.0, 0.0], [0.5, 0.5])
    assert base[0] == base[1]
    assert difficulty([-1.0, 0.0], [0.0, 0.0], [0.5, 0.5])[0] > base[0]
    assert difficulty([0.0, 0.0], [-1.0, 0.0], [0.5, 0.5])[0] > base[0]
    assert difficulty([0.0, 0.0], [0.0, 0.0], [0.1, 0.5])[0] > base[0]


def test_learning_progress_favours_the_changing_subgoal():
    c = DynamicCurriculum(2, CurriculumConfig(variant="learning_progress", tau=0.05))
    c.update(0, 0, 0, 0.0)
    c.update(1, 0, 0, 0.0)
    for _ in range(10):
        c.update(0, 0, 0, 0.0)  # stuck at 0: no progress
        c.update(1, 0, 0, 1.0)  # now succeeding: the fast average runs ahead of the slow one
    assert c.learning_progress()[0] == 0 and c.learning_progress()[1] > 0.3
    assert c.probabilities()[1] > 0.99


def test_sampling_follows_the_probabilities():
    c = DynamicCurriculum(3, CurriculumConfig(tau=1.0), seed=0)
    for i, s in enumerate([1.0, 0.5, 0.0]):
        c.update(i, 0.0, 0.0, s)
    p = c.probabilities()
    draws = np.bincount([c.sample() for _ in range(4000)], minlength=3) / 4000
    np.testing.assert_allclose(draws, p, atol=0.03)


def test_goal_sampler_checks_shapes():
    s = CurriculumGoalSampler([lambda r: r.uniform(-1, 1, 2), lambda r: r.uniform(-1, 1, 3)], (2,), seed=0)
    for _ in range(20):
        try:
            g = s.next_goal()
        except ValueError as e:
            assert "region 1 returned a goal of shape (3,)" in str(e)
            break
        assert g.shape == (2,)
        s.report(0.0, 0.0, 1.0)
    else:
        pytest.fail("region 1 was never drawn")


def test_bad_input():
    with pytest.raises(ValueError, match="tau must be > 0"):
        CurriculumConfig(tau=0)
    with pytest.raises(ValueError, match="weights must be 3"):
        CurriculumConfig(weights=(1, 2))
    with pytest.raises(ValueError, match="variant 'easy' unknown"):
        CurriculumConfig(variant="easy")
    with pytest.raises(ValueError, match="at least one sub-goal"):
        DynamicCurriculum(0)
    with pytest.raises(ValueError, match="empty"):
        CurriculumGoalSampler([], (2,))
    with pytest.raises(ValueError, match="shaping form"):
        shaped_reward("potential", 0, 0, 0, 0, 0.9)


@settings(max_examples=50)
@given(st.integers(1, 30), st.floats(0.5, 1.0), st.integers(0, 2**31 - 1))
def test_ng_shaping_telescopes(T, gamma, seed):
    rng = np.random.default_rng(seed)
    states = rng.normal(size=(T + 1, 2))
    goal = rng.normal(size=2)
    phi = negative_distance(states, goal)
    f = ng_shaping(phi[:-1], phi[1:], gamma)
    discounted = np.sum(gamma ** np.arange(T) * f)
    assert np.isclose(discounted, gamma**T * phi[-1] - phi[0])


def test_ng_shaping_zero_potential_after_terminal():
    assert ng_shaping(-2.0, -1.0, 0.9, terminated=1.0) == 2.0


def test_paper_shaping_does_not_telescope_and_rewards_lingering():
    goal = np.zeros(2)
    start = np.array([1.0, 0.0])
    phi0 = negative_distance(start, goal)
    # two trajectories that end at the goal; one lingers near it for 10 more steps
    direct = np.array([start, [0.5, 0], [0.0, 0]])
    linger = np.concatenate([direct, np.zeros((10, 2))])
    tot = {name: paper_shaping(negative_distance(tr[1:], goal), phi0).sum() for name, tr in (("d", direct), ("l", linger))}
    assert tot["l"] > tot["d"]  # the bonus is paid again at every step near the goal


def test_flat_agent_adds_ng_shaping_against_each_rows_goal(monkeypatch):
    """sac-her with ``shaping=ng``: every sampled reward gets gamma * Phi(s') - Phi(s) for the row's (relabelled) goal."""
    import numpy as np

    from hrl_edu import her, shaping, train
    from hrl_edu.sac import SAC, SACConfig

    env = train.make_env("hrl_edu/PointReach-v0")
    loop = train.OffPolicyConfig(batch_size=64, learning_starts=0, shaping="ng", potential_scale=0.05)
    agent = train.FlatAgent(env, SAC, SACConfig(hidden=(16, 16), gamma=0.9), loop, seed=0)
    rng = np.random.default_rng(0)
    for ep in range(3):  # a few random episodes into the buffer, no updates
        obs, _ = env.reset(seed=ep)
        done = False
        while not done:
            a = rng.uniform(-1, 1, 2).astype(np.float32)
            nxt, r, term, trunc, _ = env.step(a)
            agent.buffer.add({"obs": obs["observation"], "achieved_goal": obs["achieved_goal"],
                              "desired_goal": obs["desired_goal"], "action": a, "reward": r,
                              "next_obs": nxt["observation"], "next_achieved_goal": nxt["achieved_goal"],
                              "terminated": float(term)})
            obs, done = nxt, term or trunc
        agent.buffer.end_episode()
    sampled, seen = {}, {}
    real = her.sample_her_batch

    def spy(*args, **kwargs):
        out = real(*args, **kwargs)
        sampled.update({k: np.array(v, copy=True) for k, v in out.items()})
        return out

    monkeypatch.setattr(her, "sample_her_batch", spy)
    monkeypatch.setattr(agent.learner, "update", lambda batch: seen.update(batch) or {})
    agent.update()
    assert sampled["her_mask"].any() and (~sampled["her_mask"]).any()
    phi = shaping.negative_distance(sampled["achieved_goal"], sampled["goal"], 0.05)
    phi_next = shaping.negative_distance(sampled["next_achieved_goal"], sampled["goal"], 0.05)
    want = sampled["reward"] + 0.9 * (1 - sampled["terminated"]) * phi_next - phi  # the learner's gamma
    np.testing.assert_allclose(seen["reward"], want, rtol=1e-5, atol=1e-5)
    assert not np.allclose(seen["reward"], sampled["reward"])  # the term is there
    assert "achieved_goal" not in seen and "next_achieved_goal" not in seen  # the learner gets its usual batch
    env.close()


def test_shaped_reward_by_default_bootstraps_and_is_float64():
    """Killing mutmut's survivors: the default is not terminal, F = gamma Phi(s') - Phi(s), written out here; the
    reward comes back as float64 whatever it came in as (``none`` included)."""
    r, phi, phi_next, phi0 = np.float32([-1.0, 0.0]), np.array([-0.5, -0.2]), np.array([-0.25, -0.1]), np.array([-0.9, -0.9])
    np.testing.assert_allclose(shaped_reward("ng", r, phi, phi_next, phi0, 0.9), r + 0.9 * phi_next - phi)
    np.testing.assert_allclose(shaped_reward("paper", r, phi, phi_next, phi0, 0.9), r + phi_next - phi0)
    for form in ("none", "ng", "paper"):
        assert shaped_reward(form, r, phi, phi_next, phi0, 0.9).dtype == np.float64, form
    d = np.array([1.0, 0.0])  # passed on to the ng term: no Phi(s') after a terminal
    np.testing.assert_allclose(shaped_reward("ng", r, phi, phi_next, phi0, 0.9, d), r + 0.9 * (1 - d) * phi_next - phi)
    with pytest.raises(ValueError, match="allowed: " + ", ".join(shaping_forms())):
        shaped_reward("nope", r, phi, phi_next, phi0, 0.9)


def shaping_forms():
    from hrl_edu.shaping import FORMS

    return FORMS
