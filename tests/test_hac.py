"""HAC: transition invariants on scripted episodes, checkpoints, configs, the train/CLI path, one learning check.

The scripted tests use a tiny pure-numpy goal env (a point that moves by its action, clamped to a
box, so subgoals outside the box are missed on purpose) and scripted "learners" (fixed subgoal lists
and a move-straight-to-the-goal level 0), so every stored transition can be predicted exactly.
"""

from __future__ import annotations

import io
import math
import time

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium import spaces

from hrl_edu import baselines, hac, render
from hrl_edu import train as train_mod
from hrl_edu.ddpg import DDPGConfig
from hrl_edu.envs.base import success_reward
from hrl_edu.hac import HAC, HACConfig, episode_transitions

FOUR_ROOMS = "hrl_edu/PointFourRooms-v0"


# ------------------------------------------------------------------------------------ fixtures
class PlaneEnv(gym.Env):
    """A point in the plane: ``pos <- clip(pos + action, -bound, bound)``. Goal and subgoal = position.

    Subgoals may lie outside ``[-bound, bound]`` (the subgoal space is larger), so a subgoal such as
    ``(2.5, 0)`` is missed whatever level 0 does.
    """

    metadata = {"render_modes": []}

    def __init__(self, start=(0.0, 0.0), goal=(1.5, 1.5), bound=2.0, subgoal_bound=3.0, threshold=0.1):
        b = np.full(2, bound)
        box = spaces.Box(-b, b, dtype=np.float64)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.start, self.goal, self.bound = np.asarray(start, float), np.asarray(goal, float), bound
        self.goal_threshold = np.full(2, threshold)
        self.subgoal_low, self.subgoal_high = np.full(2, -subgoal_bound), np.full(2, subgoal_bound)
        self.subgoal_threshold = np.full(2, threshold)
        self.pos = self.start.copy()

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        return success_reward(achieved_goal, desired_goal, self.goal_threshold)

    def project_to_subgoal(self, state):
        return np.asarray(state)[..., :2].copy()

    def _obs(self):
        return {
            "observation": self.pos.copy(),
            "achieved_goal": self.pos.copy(),
            "desired_goal": self.goal.copy(),
        }

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.pos = self.start.copy()
        return self._obs(), {"is_success": 0.0}

    def step(self, action):
        self.pos = np.clip(self.pos + np.asarray(action, float), -self.bound, self.bound)
        obs = self._obs()
        reward = float(self.compute_reward(obs["achieved_goal"], self.goal))
        return obs, reward, False, False, {"is_success": float(reward == 0.0)}


class Scripted:
    """A stand-in learner: a fixed list of actions (cycled), or ``fn(obs, goal)``; never learns."""

    def __init__(self, actions=None, fn=None):
        self.actions, self.fn, self.k = actions, fn, 0
        self.calls = []  # (explore,) per call

    def act(self, obs, goal, explore):
        self.calls.append(explore)
        if self.fn is not None:
            return np.asarray(self.fn(obs, goal), np.float32)
        a = self.actions[self.k % len(self.actions)]
        self.k += 1
        return np.asarray(a, np.float32)

    def update(self, batch):
        return {}


def straight_to_goal(obs, goal):
    return np.clip(np.asarray(goal) - np.asarray(obs), -1.0, 1.0)


#: level 1's subgoals: reached in 1 step, missed (outside the box; level 0 uses all 3 actions),
#: reached, and the task goal itself (reached: level 1 stops on its goal before its 5 attempts).
SUBGOALS = [(1.0, 0.0), (2.5, 0.0), (2.0, 1.0), (1.5, 1.5)]


def scripted_agent(env, subgoal_test_prob, **kw):
    cfg = HACConfig(
        levels=2,
        time_scales=(3, 5),
        subgoal_test_prob=subgoal_test_prob,
        hindsight_goal="final",
        n_sampled_goal=1,
        learning_starts_episodes=0,
        updates_per_episode=0,
        **kw,
    )
    agent = HAC(env, cfg, DDPGConfig(hidden=(8,), use_target_networks=False), seed=0)
    agent.levels[0].learner = Scripted(fn=straight_to_goal)
    agent.levels[1].learner = Scripted(actions=SUBGOALS)
    return agent


def small_config(**kw) -> HACConfig:
    base = dict(learning_starts_episodes=0, updates_per_episode=2, batch_size=64, min_buffer_size=0)
    return HACConfig(**{**base, **kw})


def small_ddpg(**kw) -> DDPGConfig:
    return DDPGConfig(hidden=(32, 32), use_target_networks=False, **kw)


# ------------------------------------------------------------------------------------ pure helpers
def test_pure_helpers():
    assert hac.goal_reward(True) == (0.0, 1.0) and hac.goal_reward(False) == (-1.0, 0.0)
    np.testing.assert_array_equal(
        hac.hindsight_action(0, [0.3, -1.0], False, [9.0, 9.0]), np.float32([0.3, -1.0])
    )
    np.testing.assert_array_equal(hac.hindsight_action(1, [1.0, 1.0], True, [0.9, 0.95]), [1.0, 1.0])
    np.testing.assert_array_equal(
        hac.hindsight_action(1, [1.0, 1.0], False, [0.2, 0.5]), np.float32([0.2, 0.5])
    )
    assert hac.subgoal_penalty(True, True, 25) == (-25.0, 1.0)
    assert hac.subgoal_penalty(True, False, 25) is None
    assert hac.subgoal_penalty(False, True, 25) is None


def reward_fn(a, d, info=None):
    return success_reward(a, d, np.full(2, 0.1))


def test_hindsight_goal_transitions_future_and_hac():
    rng = np.random.default_rng(0)
    T = 6
    ag = np.stack([np.arange(T), np.zeros(T)], 1).astype(np.float32)  # 1 unit apart: only t' = t succeeds
    out = hac.hindsight_goal_transitions(ag, reward_fn, rng, "future", n_sampled_goal=4)
    assert out["row"].shape == (T * 4,) and out["goal"].shape == (T * 4, 2)
    t_goal = out["goal"][:, 0].astype(int)
    assert np.all(t_goal >= out["row"])  # future: a goal reached at or after the transition
    np.testing.assert_array_equal(out["reward"], np.where(t_goal == out["row"], 0.0, -1.0))
    np.testing.assert_array_equal(out["terminated"], (out["reward"] == 0).astype(np.float32))

    out = hac.hindsight_goal_transitions(ag, reward_fn, rng, "hac", n_hindsight_goals=2)
    assert out["row"].shape == (2 * T,)
    np.testing.assert_array_equal(out["row"], np.tile(np.arange(T), 2))  # every transition, per goal
    assert np.all(out["goal"][T:] == ag[-1])  # the last goal is the final achieved goal
    np.testing.assert_array_equal(out["reward"][T:], np.r_[-np.ones(T - 1), 0.0])

    empty = hac.hindsight_goal_transitions(ag, reward_fn, rng, "future", n_sampled_goal=0)
    assert empty["row"].size == 0


def test_buffer_capacity_rule():
    cfg = HACConfig()  # H = (20, 25), future with k = 4, lambda = 0.3, 500 episodes
    assert hac.buffer_capacity(1, cfg) == (25 * 5 + math.ceil(0.3 * 25)) * 500
    assert hac.buffer_capacity(0, cfg) == 1_000_000  # 20 * 5 * 25 * 500 = 1.25e6, capped
    tiny = HACConfig(max_buffer_size=1)
    assert hac.buffer_capacity(0, tiny) == 20 * 6  # never below one worst-case attempt


# ------------------------------------------------------------------------------------ scripted episode
def test_scripted_two_level_episode_transitions():
    env = PlaneEnv()
    agent = scripted_agent(env, subgoal_test_prob=1.0)
    levels = episode_transitions(agent, env, seed=0)
    stats = levels[0]["stats"]
    assert stats["steps"] == 1 + 3 + 1 + 1 and stats["is_success"] == 1.0
    assert stats["l1_subgoal_success"] == pytest.approx(3 / 4)
    assert stats["l1_penalty_share"] == pytest.approx(1 / 4)  # 4 tested, 1 missed
    l0, l1 = levels

    # Counts per kind: level 0 made 4 attempts of 1, 3, 1, 1 actions; level 1 one attempt of 4.
    assert list(l0["kind"]).count("hindsight_action") == 6 and list(l0["kind"]).count("hindsight_goal") == 6
    assert "subgoal_test" not in set(l0["kind"])
    assert {k: list(l1["kind"]).count(k) for k in hac.KINDS} == {
        "hindsight_action": 4,
        "hindsight_goal": 4,
        "subgoal_test": 1,
    }
    np.testing.assert_array_equal(np.unique(l0["attempt"]), [0, 1, 2, 3])

    # Level 1, hindsight actions: the subgoal where reached, else where level 0 got to (2, 0).
    ha = l1["kind"] == "hindsight_action"
    np.testing.assert_allclose(l1["action"][ha], [(1, 0), (2, 0), (2, 1), (1.5, 1.5)])
    np.testing.assert_allclose(l1["action"][ha][1], env.project_to_subgoal(l1["next_obs"][ha][1]))
    np.testing.assert_array_equal(l1["reward"][ha], [-1, -1, -1, 0])
    np.testing.assert_array_equal(l1["terminated"][ha], [0, 0, 0, 1])
    assert np.all(l1["goal"][ha] == env.goal.astype(np.float32))

    # Level 1, the penalty: only the missed subgoal, original action, -H_1 = -5, no bootstrap.
    pen = l1["kind"] == "subgoal_test"
    np.testing.assert_allclose(l1["action"][pen], [(2.5, 0.0)])
    np.testing.assert_array_equal(l1["reward"][pen], [-5.0])
    np.testing.assert_array_equal(l1["terminated"][pen], [1.0])
    np.testing.assert_allclose(l1["obs"][pen], [(1, 0)])
    np.testing.assert_allclose(l1["next_obs"][pen], [(2, 0)])

    # Level 0: executed actions kept; the goal is level 1's subgoal; reward 0 on reaching it.
    ha0 = l0["kind"] == "hindsight_action"
    np.testing.assert_allclose(l0["action"][ha0], [(1, 0), (1, 0), (0.5, 0), (0.5, 0), (0, 1), (-0.5, 0.5)])
    np.testing.assert_allclose(l0["goal"][ha0], [SUBGOALS[0], *[SUBGOALS[1]] * 3, SUBGOALS[2], SUBGOALS[3]])
    np.testing.assert_array_equal(l0["reward"][ha0], [0, -1, -1, -1, 0, 0])
    np.testing.assert_array_equal(l0["terminated"][ha0], [1, 0, 0, 0, 1, 1])

    # Hindsight goals ("final"): the attempt's last achieved state, rewards recomputed for it.
    hg0 = l0["kind"] == "hindsight_goal"
    np.testing.assert_allclose(l0["goal"][hg0], [(1, 0), (2, 0), (2, 0), (2, 0), (2, 1), (1.5, 1.5)])
    np.testing.assert_array_equal(l0["reward"][hg0], 0.0)  # stuck at (2, 0): every transition reached it

    # The buffers hold exactly what was recorded.
    assert len(agent.levels[0].buffer) == 12 and len(agent.levels[1].buffer) == 9


def test_penalty_only_for_tested_subgoals():
    env = PlaneEnv()
    agent = scripted_agent(env, subgoal_test_prob=0.0)
    l0, l1 = episode_transitions(agent, env, seed=0)
    assert "subgoal_test" not in set(l1["kind"]) and "l1_penalty_share" not in l0["stats"]
    assert len(l1["kind"]) == 8
    # the missed subgoal still gets its hindsight action
    np.testing.assert_allclose(l1["action"][l1["kind"] == "hindsight_action"][1], (2, 0))


def test_subgoal_testing_makes_lower_levels_greedy():
    env = PlaneEnv()
    agent = scripted_agent(env, subgoal_test_prob=1.0)
    agent.run_episode(env, train=True, seed=0)
    assert agent.levels[1].learner.calls == [True] * 4  # the top explores (it is not under test)
    assert agent.levels[0].learner.calls == [False] * 6  # every subgoal tested: level 0 greedy
    agent = scripted_agent(env, subgoal_test_prob=0.0)
    agent.run_episode(env, train=True, seed=0)
    assert agent.levels[0].learner.calls == [True] * 6
    agent.run_episode(env, train=False, seed=0)  # evaluation: greedy everywhere, nothing stored
    assert agent.levels[0].learner.calls[6:] == [False] * 6
    assert len(agent.levels[1].buffer) == 8


def test_time_limit_truncation_is_never_terminal_and_never_penalised():
    # Truncated after 2 steps, inside the attempt at the unreachable subgoal: no penalty (level 0
    # was cut short, not out of attempts), nothing terminal except reached goals, every level stops.
    env = gym.wrappers.TimeLimit(PlaneEnv(), max_episode_steps=2)
    agent = scripted_agent(env, subgoal_test_prob=1.0)
    l0, l1 = episode_transitions(agent, env, seed=0)
    assert l0["stats"]["steps"] == 2
    assert "subgoal_test" not in set(l1["kind"])
    ha0, ha1 = l0["kind"] == "hindsight_action", l1["kind"] == "hindsight_action"
    np.testing.assert_array_equal(l0["terminated"][ha0], [1, 0])  # reached (1,0); then truncated
    np.testing.assert_array_equal(l1["terminated"][ha1], [0, 0])
    np.testing.assert_allclose(l1["action"][ha1], [(1, 0), (2, 0)])  # cut-short subgoal: where we got


def test_transition_invariants_on_four_rooms():
    """An untrained 2- and 3-level agent: every stored row obeys the reward/terminal rules of its kind."""
    env = gym.make(FOUR_ROOMS)
    u = env.unwrapped
    for levels in (2, 3):
        agent = HAC(env, small_config(levels=levels, subgoal_test_prob=0.5), small_ddpg(), seed=1)
        recs = episode_transitions(agent, env, seed=3)
        assert recs[0]["stats"]["steps"] == 500
        for i, rec in enumerate(recs):
            kind = rec["kind"]
            top = i == levels - 1
            phi = rec["next_obs"][:, :2] if top else u.project_to_subgoal(rec["next_obs"])
            thr = u.goal_threshold if top else u.subgoal_threshold
            H = agent.levels[i].H
            pen = kind == "subgoal_test"
            np.testing.assert_array_equal(rec["reward"][pen], -H)
            np.testing.assert_array_equal(rec["terminated"][pen], 1.0)
            other = ~pen
            expected = success_reward(phi[other], rec["goal"][other], thr)
            np.testing.assert_array_equal(rec["reward"][other], expected)  # r = r(phi(s'), g)
            np.testing.assert_array_equal(rec["terminated"][other], (expected == 0).astype(np.float32))
            if i > 0:
                # hindsight action = a subgoal that was reached from s, so it matches phi(s') (within thr)
                ha = kind == "hindsight_action"
                proj = u.project_to_subgoal(rec["next_obs"][ha])
                assert np.all(np.abs(rec["action"][ha] - proj) < u.subgoal_threshold)
                assert pen.sum() > 0  # lambda = 0.5 with an untrained level 0: some tests missed
            else:
                assert pen.sum() == 0
    env.close()


def test_each_level_regresses_onto_targets_clipped_to_minus_H_and_zero():
    """Level i's critic is bounded by its own H_i, and its TD target is clipped to [-H_i, 0]: a batch of rewards
    far below -H_i (or above 0) gives L_Q = mean (Q - (-H_i))^2 (or mean Q^2), computed here before the step."""
    env = gym.make(FOUR_ROOMS)
    agent = HAC(env, small_config(time_scales=(7, 11), updates_per_episode=5), small_ddpg(), seed=0)
    for _ in range(2):
        agent.run_episode(env, train=True)
    gen = torch.Generator().manual_seed(0)
    n = 256
    for lvl in agent.levels:
        assert lvl.learner.config.q_bound == lvl.H and lvl.learner.critic.q_bound == lvl.H
        for reward, clipped in ((-10.0 * lvl.H, -lvl.H), (5.0, 0.0)):
            b = {"obs": torch.randn(n, agent.obs_dim, generator=gen), "goal": torch.randn(n, lvl.goal_dim, generator=gen),
                 "action": torch.rand(n, lvl.act_dim, generator=gen) * 2 - 1, "reward": torch.full((n,), reward),
                 "next_obs": torch.randn(n, agent.obs_dim, generator=gen), "terminated": torch.zeros(n)}
            with torch.no_grad():
                want = ((lvl.learner.critic(b["obs"], b["action"], b["goal"]) - clipped) ** 2).mean().item()
            assert lvl.learner.update(b)["critic_loss"] == pytest.approx(want, rel=1e-5), (lvl.index, reward)
    env.close()


# ------------------------------------------------------------------------------------ markers, levels
@pytest.mark.parametrize("levels", [1, 2, 3])
def test_one_two_three_levels_run_an_episode(levels):
    env = gym.make(FOUR_ROOMS)
    agent = HAC(env, small_config(levels=levels), small_ddpg(), seed=0)
    assert [lvl.H for lvl in agent.levels] == list(hac.default_time_scales(levels))
    stats = agent.run_episode(env, train=True, seed=0)
    assert 1 <= stats["steps"] <= 500
    assert "l0_critic_loss" in stats and f"l{levels - 1}_critic_loss" in stats
    # its value is checked against an independent count of the attempts in tests/test_trace.py
    assert all(f"l{j}_subgoal_success" in stats for j in range(1, levels))
    calls = []
    greedy = agent.run_episode(env, train=False, seed=0, on_step=calls.append)
    assert len(calls) == greedy["steps"] + 1  # before each primitive action, and once at the end
    for markers in calls:
        assert len(markers) == levels - 1
        for j, (point, rgba) in enumerate(markers, start=1):
            assert point.shape == (2,) and rgba == render.level_rgba(j)
    env.close()


def test_sac_learner_at_every_level():
    from hrl_edu.sac import SACConfig

    env = gym.make(FOUR_ROOMS)
    agent = HAC(env, small_config(learner="sac"), SACConfig(hidden=(32, 32)), seed=0)
    assert all(lvl.learner.config.q_bound == lvl.H for lvl in agent.levels)
    stats = agent.run_episode(env, train=True, seed=0)
    assert "l0_critic_loss" in stats and "l1_critic_loss" in stats
    with pytest.raises(ValueError, match="SACConfig"):
        HAC(env, small_config(learner="sac"), small_ddpg())
    env.close()


def test_batch_hook_sees_kinds_and_replaces_rewards():
    env = gym.make(FOUR_ROOMS)
    agent = HAC(env, small_config(subgoal_test_prob=1.0, updates_per_episode=3), small_ddpg(), seed=0)
    seen = []

    def hook(level, batch):
        assert batch["kind"].dtype == np.int8 and batch["reward"].shape == (64,)
        seen.append((level, set(np.unique(batch["kind"]).tolist())))
        batch["reward"] = np.zeros(64, np.float32)  # e.g. a curiosity-mixed reward
        return {"hook_mean": 1.0}

    agent.batch_hooks.append(hook)
    stats = agent.run_episode(env, train=True, seed=0)
    assert [lvl for lvl, _ in seen] == [0, 0, 0, 1, 1, 1]
    assert stats["l0_hook_mean"] == 1.0 and stats["l1_hook_mean"] == 1.0
    assert any(hac.SUBGOAL_TEST in kinds for lvl, kinds in seen if lvl == 1)
    env.close()


# ------------------------------------------------------------------------------------ checkpoints
def test_checkpoint_round_trip_gives_identical_greedy_actions():
    env = gym.make(FOUR_ROOMS)
    agent = HAC(env, small_config(), small_ddpg(), seed=0)
    for _ in range(2):
        agent.run_episode(env, train=True)
    f = io.BytesIO()
    torch.save(agent.state_dict(), f)
    f.seek(0)
    other = HAC(env, small_config(), small_ddpg(), seed=123)
    other.load_state_dict(torch.load(f, weights_only=True))
    rng = np.random.default_rng(0)
    for lvl, lvl2 in zip(agent.levels, other.levels, strict=True):
        obs = rng.normal(size=(32, agent.obs_dim))
        goal = rng.normal(size=(32, lvl.goal_dim))
        np.testing.assert_array_equal(lvl.learner.act(obs, goal, False), lvl2.learner.act(obs, goal, False))
    marks_a, marks_b = [], []
    a = agent.run_episode(env, train=False, seed=7, on_step=marks_a.append)
    b = other.run_episode(env, train=False, seed=7, on_step=marks_b.append)
    assert a == b
    assert all(np.array_equal(x[0][0], y[0][0]) for x, y in zip(marks_a, marks_b, strict=True))
    with pytest.raises(ValueError, match="levels"):
        HAC(env, small_config(levels=3), small_ddpg(), seed=0).load_state_dict(agent.state_dict())
    env.close()


def test_resume_state_continues_exactly():
    env = gym.make(FOUR_ROOMS)
    agent = HAC(env, small_config(), small_ddpg(), seed=0)
    agent.run_episode(env, train=True, seed=1)
    ckpt, res = agent.state_dict(), agent.resume_state()
    assert res["buffers"][0]["data"]["obs"].shape[0] == agent.levels[0].buffer.pos  # unwritten tail dropped
    f = io.BytesIO()
    torch.save({"c": ckpt, "r": res}, f)
    f.seek(0)
    saved = torch.load(f, weights_only=False)
    other = HAC(env, small_config(), small_ddpg(), seed=99)
    other.load_state_dict(saved["c"])
    other.load_resume_state(saved["r"])
    for lvl, lvl2 in zip(agent.levels, other.levels, strict=True):
        assert len(lvl.buffer) == len(lvl2.buffer)
        lvl2.buffer.check_invariants()
    s1 = agent.run_episode(env, train=True, seed=2)
    s2 = other.run_episode(env, train=True, seed=2)
    assert s1 == s2  # same actions, tests, relabelling, batches and losses
    env.close()


# ------------------------------------------------------------------------------------ configs, bad input
def test_config_validation_errors():
    with pytest.raises(ValueError, match="levels must be an int >= 1"):
        HACConfig(levels=0)
    with pytest.raises(ValueError, match="time_scales"):
        HACConfig(time_scales=(20, 0))
    with pytest.raises(ValueError, match="hindsight_goal"):
        HACConfig(hindsight_goal="nearest")
    with pytest.raises(ValueError, match="learner"):
        HACConfig(learner="td3")
    with pytest.raises(ValueError, match="subgoal_test_prob"):
        HACConfig(subgoal_test_prob=1.5)
    env = gym.make(FOUR_ROOMS)
    with pytest.raises(ValueError, match=r"time_scales=\(10, 10\) has 2 entries but levels=3"):
        HAC(env, HACConfig(levels=3, time_scales=(10, 10)))
    with pytest.raises(ValueError, match="ddpg.q_bound"):
        HAC(env, HACConfig(), DDPGConfig(q_bound=5.0))
    with pytest.raises(ValueError, match="hac.gamma"):
        HAC(env, HACConfig(), DDPGConfig(gamma=0.9))
    env.close()


def test_levels_follow_default_time_scales_and_override_order():
    assert HACConfig(levels=3).time_scales == (8, 8, 8)
    assert HACConfig(levels=1).time_scales == (500,)
    for overrides in ({"levels": "3", "time_scales": "10,10,10"}, {"time_scales": "10,10,10", "levels": "3"}):
        sections = hac._defaults(None, None)
        train_mod.apply_overrides(sections, train_mod.TrainConfig(), overrides)
        assert sections["hac"].levels == 3 and sections["hac"].time_scales == (10, 10, 10)
        sections["hac"].check_lengths()
    sections = hac._defaults(None, None)
    train_mod.apply_overrides(sections, train_mod.TrainConfig(), {"levels": "3", "time_scales": "27,27"})
    with pytest.raises(ValueError, match="one H per level"):
        sections["hac"].check_lengths()


def test_presets():
    assert hac._defaults(None, "chac")["hac"].clip_target is False
    assert hac._defaults(None, "levy")["hac"].hindsight_goal == "hac"
    with pytest.raises(ValueError, match="unknown preset 'ant'.*allowed: chac, levy"):
        hac._defaults(None, "ant")


def test_env_without_subgoal_space():
    env = PlaneEnv()
    del env.subgoal_low
    with pytest.raises(ValueError, match=r"lacks \['subgoal_low'\]"):
        HAC(env, HACConfig(levels=2))
    HAC(env, HACConfig(levels=1), small_ddpg())  # a flat agent needs no subgoal space
    env = PlaneEnv()
    env.subgoal_high = np.ones(3)
    with pytest.raises(ValueError, match="same shape"):
        HAC(env, HACConfig(levels=2))
    env = PlaneEnv()
    env.project_to_subgoal = lambda s: np.asarray(s)[..., :1]
    with pytest.raises(ValueError, match="project_to_subgoal"):
        HAC(env, HACConfig(levels=2))
    env = PlaneEnv()
    env.subgoal_low = np.array([1.0, -1.0])
    env.subgoal_high = np.array([1.0, 1.0])
    with pytest.raises(ValueError, match="low < high"):
        HAC(env, HACConfig(levels=2))


# ------------------------------------------------------------------------------------ train.py / CLI
def test_cli_train_writes_per_level_metrics(tmp_path):
    from hrl_edu import cli

    out = tmp_path / "run"
    argv = [
        "train",
        "hac",
        "PointFourRooms-v0",
        "--levels",
        "2",
        "--steps",
        "1000",
        "--out",
        str(out),
        "--quiet",
    ]
    for kv in (
        "learning_starts_episodes=0",
        "updates_per_episode=2",
        "batch_size=64",
        "min_buffer_size=0",
        "eval_episodes=2",
        "eval_every=500",
    ):
        argv += ["--set", kv]
    assert cli.main(argv) == 0
    rows = train_mod.read_metrics(out)
    assert len(rows) == 2 and rows[-1]["env_steps"] >= 1000
    for col in (
        "eval_success_rate",
        "l0_critic_loss",
        "l1_critic_loss",
        "l1_subgoal_success",
        "l1_penalty_share",
    ):
        assert col in rows[-1] and not math.isnan(rows[-1][col]), col
    run = train_mod.load_run(out)
    assert isinstance(run.agent, HAC) and run.sections["hac"].levels == 2
    # `--resume` from the CLI: a run stopped at 500 steps and resumed writes the uninterrupted run's rows
    part = tmp_path / "part"
    assert cli.main([*argv[:argv.index("--steps")], "--steps", "500", "--out", str(part), "--quiet", *argv[argv.index("--set"):]]) == 0
    assert cli.main(["train", "hac", "PointFourRooms-v0", "--steps", "1000", "--out", str(part), "--resume", "--quiet"]) == 0
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]  # noqa: E731
    assert str(strip(train_mod.read_metrics(part))) == str(strip(rows))  # str: NaN cells compare equal


# ------------------------------------------------------------------------------------ learning check
@pytest.mark.slow
def test_two_level_hac_learns_four_rooms():
    """2-level HAC learns PointFourRooms-v0: greedy success >= 0.5 after 40k env steps (seed 3), evaluated once.

    Greedy success on 30 fixed eval episodes (seeds 10000-10029), against doing nothing and random actions on the
    same episodes (both 0.0: the goal lies in another room). Stated result, this code: 0.63 at 40k steps. Config: the
    HACConfig defaults (H = 20, 25; future k=4; lambda 0.3; 40 updates x 1024 per level per episode) with target
    networks in the levels' DDPG (``use_target_networks=True``, tau 0.05; without them, the papers' choice, 3 of 5
    seeds reached 0.8 within 80k steps and one collapsed with its level-0 critic stuck at Q = 0). The longer claim is
    the shipped curves over 5 seeds, data/runs/hac2_FourRooms_s{0..4}: 0.55-0.8 at 40k, >= 0.8 by 60k in 4 of the 5
    (re-evaluated by tests/test_data.py).
    """
    torch.set_num_threads(1)
    seed, budget = 3, 40_000
    env, eval_env = gym.make(FOUR_ROOMS), gym.make(FOUR_ROOMS)
    agent = HAC(env, HACConfig(), DDPGConfig(use_target_networks=True), seed=seed)
    start, steps, first = time.perf_counter(), 0, seed
    while steps < budget:
        steps += agent.run_episode(env, train=True, seed=first)["steps"]
        first = None
    rate = train_mod.evaluate(agent, eval_env, 30, 10_000)["eval_success_rate"]
    base = baselines.scores(eval_env, 30, 10_000)
    print(f"HAC four rooms: {rate:.2f} at {steps} steps in {time.perf_counter() - start:.0f} s; baselines {base}")
    assert rate >= 0.5, f"greedy success {rate} at {steps} env steps"
    assert rate >= max(b["eval_success_rate"] for b in base.values()) + 0.5


def test_task_presets_reproduce_the_papers_setups():
    from hrl_edu import train as _train

    spec = _train.ALGORITHMS["hac"]
    env = _train.make_env("AntFourRooms-v0")
    levy = spec.defaults(env, "levy")
    assert levy["hac"].time_scales == (27, 27) and levy["hac"].learning_starts_episodes == 30
    assert levy["hac"].clip_target and not levy["ddpg"].use_target_networks
    ur5 = spec.defaults(_train.make_env("UR5Reacher-v0"), "levy")["hac"]
    assert (ur5.time_scales, ur5.atomic_noise, ur5.subgoal_noise, ur5.random_action_prob) == ((25, 25), 0.1, 0.03, 0.2)
    chac = spec.defaults(_train.make_env("CausalDependency-v0"), "chac")["hac"]
    assert chac.time_scales == (27, 27) and not chac.clip_target
    with pytest.raises(ValueError, match="unknown preset 'hiro'"):
        spec.defaults(env, "hiro")
