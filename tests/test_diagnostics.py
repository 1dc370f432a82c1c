"""The run instruments (hrl_edu.diagnostics) and the fixes they motivated, on tiny deterministic inputs."""

import json
from pathlib import Path

import numpy as np
import pytest
import torch

import hrl_edu  # noqa: F401  (registers the envs)
from hrl_edu import diagnostics as diag
from hrl_edu import hac, nets, train
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.sac import SAC, SACConfig


# ---------------------------------------------------------------------------------- pure instruments
def test_saturation_counts_components_beyond_three():
    assert diag.saturation(np.array([[0.0, 3.5], [-3.01, 2.99]])) == 0.5
    assert diag.saturation(np.zeros((4, 2))) == 0.0


def test_reward_zero_share_per_kind_and_position_only():
    reward = np.array([0.0, -1.0, 0.0, 0.0, -1.0])
    kind = np.array([0, 0, 1, 1, 2])
    assert diag.reward_zero_share(reward, kind) == {"r0_ha": 0.5, "r0_hg": 1.0, "r0_test": 0.0}
    # position dims only: x within 0.5, velocity far off -> reached in position
    achieved = np.array([[0.0, 0.0, 9.0], [2.0, 0.0, 0.0]])
    goal = np.array([[0.2, -0.2, 0.0], [0.0, 0.0, 0.0]])
    out = diag.position_zero_share(achieved, goal, np.array([0.5, 0.5, 0.5]), (0, 1), np.array([1, 1]))
    assert out == {"r0pos_hg": 0.5}


def test_logit_summary():
    out = diag.logit_summary(np.array([-7.0, 6.5, 0.0, 1.0]))
    assert out["logit_out6"] == 0.5 and out["logit_mean"] == pytest.approx(0.125)


def test_level_instruments_see_a_saturated_actor_and_a_blind_critic():
    rng = np.random.default_rng(0)
    learner = DDPG(3, 2, -np.ones(2), np.ones(2), DDPGConfig(q_bound=10.0), seed=0)
    batch = {"obs": rng.normal(size=(256, 3)), "goal": rng.normal(size=(256, 2)),
             "reward": np.zeros(256), "kind": np.zeros(256, np.int8)}
    fresh = diag.level_instruments(learner, batch, np.random.default_rng(1))
    assert fresh["sat"] == 0.0 and abs(fresh["q_sens"]) < 1e-2  # fresh nets: centred actor, flat critic
    with torch.no_grad():  # force the actor onto its bounds and make the critic prefer +a
        learner.actor.net[-1].bias.fill_(20.0)
        learner.critic.net[0].weight[:, 3:5].fill_(0.0)
        learner.critic.net[-1].weight.fill_(0.0)
    sat = diag.level_instruments(learner, batch, np.random.default_rng(1))
    assert sat["sat"] == 1.0
    assert abs(sat["q_sens"]) < 1e-6  # the critic no longer sees the action: Q(pi) = Q(random)
    assert sat["r0_ha"] == 1.0


def test_readings_name_the_symptoms():
    row = {"l0_sat": 0.94, "l0_q_sens": 0.0001, "l0_logit_out6": 0.7, "l0_r0_hg": 0.96, "l0_r0pos_hg": 0.96,
           "l1_sat": 0.1, "l1_q_sens": 2.0, "l1_subgoal_success": 0.01}
    lines = diag.readings(row)
    assert lines[0].startswith("level 0: saturated: 94% of actions at the bound")
    assert "ignores the action" in lines[0] and "already reached" in lines[0] and "reaches 1%" in lines[0]
    assert lines[1].startswith("level 1: no symptom")


# ---------------------------------------------------------------------------------- the fixes
def test_input_norm_matches_numpy_statistics_over_merged_batches():
    rng = np.random.default_rng(0)
    x = rng.normal(3.0, 2.0, size=(500, 4)).astype(np.float32)
    g = rng.normal(-1.0, 0.5, size=(500, 2)).astype(np.float32)
    norm = nets.InputNorm(4, 2, clip=100.0, eps=0.0)
    for chunk in range(5):
        norm.update(torch.from_numpy(x[chunk * 100:(chunk + 1) * 100]), torch.from_numpy(g[chunk * 100:(chunk + 1) * 100]))
    xo, go = norm(torch.from_numpy(x), torch.from_numpy(g))
    np.testing.assert_allclose(xo.numpy(), (x - x.mean(0)) / x.std(0), atol=1e-4)
    np.testing.assert_allclose(go.numpy(), (g - g.mean(0)) / g.std(0), atol=1e-4)
    clipped = nets.InputNorm(4, 2, clip=1.0)
    clipped.update(torch.from_numpy(x), torch.from_numpy(g))
    assert clipped(torch.from_numpy(x), torch.from_numpy(g))[0].abs().max() <= 1.0


@pytest.mark.parametrize("learner", ["ddpg", "sac"])
def test_normalised_learner_updates_its_statistics_and_checkpoints_them(learner):
    rng = np.random.default_rng(0)
    if learner == "ddpg":
        make = lambda: DDPG(3, 2, -np.ones(2), np.ones(2), DDPGConfig(normalise_inputs=True), seed=0)  # noqa: E731
    else:
        make = lambda: SAC(3, 2, -np.ones(2), np.ones(2), SACConfig(hidden=(16,), normalise_inputs=True), seed=0)  # noqa: E731
    agent = make()
    batch = {"obs": rng.normal(5.0, 1.0, (64, 3)), "goal": rng.normal(size=(64, 2)), "action": rng.uniform(-1, 1, (64, 2)),
             "reward": -np.ones(64), "next_obs": rng.normal(5.0, 1.0, (64, 3)), "terminated": np.zeros(64)}
    agent.update(batch)
    assert agent.norm.count.item() == 64
    np.testing.assert_allclose(agent.norm.obs_shift.numpy(), batch["obs"].mean(0), rtol=1e-5)
    other = make()
    assert other.norm.count.item() == 0
    other.load_state_dict(agent.state_dict())
    assert other.norm.count.item() == 64
    obs = rng.normal(5.0, 1.0, (4, 3))
    np.testing.assert_allclose(other.act(obs, np.zeros((4, 2)), False), agent.act(obs, np.zeros((4, 2)), False))


def test_polyak_update_copies_buffers():
    a, b = nets.InputNorm(2, 1), nets.InputNorm(2, 1)
    a.update(torch.ones(3, 2), torch.ones(3, 1))
    nets.polyak_update(b, a, 0.01)
    assert b.count.item() == 3


def test_critic_slack_reaches_both_ends_at_finite_logits():
    c = nets.Critic(2, 1, 1, (8,), q_bound=10.0, q_init=-0.067, q_slack=0.1)
    x = torch.zeros(1, 2), torch.zeros(1, 1), torch.zeros(1, 1)
    assert c(*x).item() == pytest.approx(-0.067, abs=5e-3)  # the same optimistic start
    # logit at which Q = 0 and Q = -H: finite, inside +-3 for a 10% slack
    s, H = 0.1, 10.0
    for q in (0.0, -H):
        p = (s * H - q) / ((1 + 2 * s) * H)
        assert abs(np.log(p / (1 - p))) < 3
    with pytest.raises(ValueError, match="q_slack"):
        nets.Critic(2, 1, 1, (8,), q_bound=10.0, q_slack=-0.1)


def test_preactivation_penalty_pulls_a_saturated_actor_back_the_action_penalty_does_not():
    rng = np.random.default_rng(0)
    batch = {"obs": rng.normal(size=(128, 3)), "goal": rng.normal(size=(128, 2)), "action": rng.uniform(-1, 1, (128, 2)),
             "reward": -np.ones(128), "next_obs": rng.normal(size=(128, 3)), "terminated": np.zeros(128)}
    moved = {}
    for penalty in ("action", "preactivation"):
        agent = DDPG(3, 2, -np.ones(2), np.ones(2), DDPGConfig(action_l2=1.0, action_penalty=penalty, q_bound=5.0), seed=0)
        with torch.no_grad():
            agent.actor.net[-1].bias.fill_(12.0)  # saturated: tanh(12) = 1 - 8e-11
        before = agent.actor.net[-1].bias.clone()
        for _ in range(20):
            agent.update(batch)
        moved[penalty] = float((before - agent.actor.net[-1].bias).mean())
    assert moved["preactivation"] > 100 * max(abs(moved["action"]), 1e-6)
    with pytest.raises(ValueError, match="action_penalty"):
        DDPGConfig(action_penalty="both")


def test_window_goal_indices_stay_in_the_window():
    rng = np.random.default_rng(0)
    rows = np.repeat(np.arange(100), 20)
    idx = hac.window_goal_indices(rows, 100, 30, rng)
    assert np.all(idx >= rows) and np.all(idx <= np.minimum(rows + 30, 99))
    assert idx[rows == 0].max() > 20  # reaches across the window, not only the next steps


def test_l0_goal_horizon_relabels_across_attempts():
    env = train.make_env("hrl_edu/PointFourRooms-v0")
    cfg = hac.HACConfig(levels=2, time_scales=(5, 10), l0_goal_horizon=40, n_sampled_goal=4)
    agent = hac.HAC(env, cfg, DDPGConfig(), seed=0)
    levels = hac.episode_transitions(agent, env, seed=0)
    l0 = levels[0]
    hg = l0["kind"] == "hindsight_goal"
    n_ha = int(np.sum(l0["kind"] == "hindsight_action"))
    assert hg.sum() == 4 * n_ha
    # some hindsight goal lies further ahead than one attempt (5 steps) could reach
    assert max(_goal_gaps(env, l0)) >= 5  # some hindsight goal lies beyond one attempt (5 steps)
    # off (HAC): every hindsight goal comes from the same attempt, at most 4 steps ahead
    agent0 = hac.HAC(env, hac.HACConfig(levels=2, time_scales=(5, 10)), DDPGConfig(), seed=0)
    gaps0 = _goal_gaps(env, hac.episode_transitions(agent0, env, seed=0)[0])
    assert gaps0 and max(gaps0) <= 4


def _goal_gaps(env, l0):
    """Steps from each level-0 hindsight-goal row's state to the step whose next state achieved its goal."""
    ha = l0["kind"] == "hindsight_action"
    ha_next = env.unwrapped.project_to_subgoal(l0["next_obs"][ha])
    gaps = []
    for o, g in zip(l0["obs"][l0["kind"] == "hindsight_goal"], l0["goal"][l0["kind"] == "hindsight_goal"], strict=True):
        src = np.flatnonzero(np.all(np.isclose(l0["obs"][ha], o), axis=1))[0]
        hit = np.flatnonzero(np.all(np.isclose(ha_next, g), axis=1))
        hit = hit[hit >= src]
        if len(hit):
            gaps.append(int(hit[0] - src))
    return gaps


def test_hac_diagnostics_do_not_change_the_run_and_reach_metrics(tmp_path):
    env = train.make_env("hrl_edu/PointFourRooms-v0")
    make = lambda: hac.HAC(env, hac.HACConfig(levels=2, time_scales=(5, 10), learning_starts_episodes=0,  # noqa: E731
                                               updates_per_episode=2, batch_size=32, min_buffer_size=0), DDPGConfig(), seed=0)
    a, b = make(), make()
    for ep in range(2):
        a.run_episode(env, train=True, seed=ep)
        d = a.diagnostics(n=64)
        b.run_episode(env, train=True, seed=ep)
    assert {"l0_sat", "l0_q_sens", "l0_logit_out6", "l0_r0_ha", "l0_r0_hg", "l1_sat", "l1_q_sens"} <= set(d)
    for p, q in zip(a.levels[0].learner.actor.parameters(), b.levels[0].learner.actor.parameters(), strict=True):
        assert torch.equal(p, q)
    out = train.train("hac", "hrl_edu/PointFourRooms-v0", steps=600, out=tmp_path / "run", progress=False,
                      overrides={"time_scales": "5,10", "eval_every": "300", "eval_episodes": "2",
                                 "learning_starts_episodes": "0", "updates_per_episode": "2", "batch_size": "32"})
    row = train.read_metrics(out)[-1]
    assert "l0_sat" in row and "l0_q_sens" in row
    text = diag.diagnose(out)
    assert "reading (last evaluation):" in text and "level 0:" in text


def test_diagnose_errors_name_the_directory(tmp_path):
    with pytest.raises(FileNotFoundError, match="no metrics.csv"):
        diag.diagnose(tmp_path)
    (tmp_path / "metrics.csv").write_text("env_steps,eval_success_rate\n100,0.0\n")
    with pytest.raises(ValueError, match="no instruments"):
        diag.diagnose(tmp_path)


def test_ant_variants():
    from hrl_edu import envs

    hacb = envs.make("hrl_edu/AntReacher-v0").unwrapped
    heavy = envs.make("hrl_edu/AntReacher-v0", body="heavy").unwrapped
    assert heavy.model.body_mass.sum() == pytest.approx(10 * hacb.model.body_mass.sum(), rel=1e-6)
    assert hacb.model.dof_armature[6:].tolist() == [1.0] * 8
    assert hacb.model.geom("torso").margin == pytest.approx(0.01)
    xy = envs.make("hrl_edu/AntReacher-v0", subgoal="xy").unwrapped
    s = np.arange(29.0)[None].repeat(3, 0)
    np.testing.assert_array_equal(xy.project_to_subgoal(s), s[:, :2])
    assert xy.subgoal_low.shape == (2,) and xy.subgoal_position_dims == (0, 1)
    assert hacb.subgoal_position_dims == (0, 1, 2)
    hacb.reset(seed=0)
    assert hacb.upright() == pytest.approx(1.0)
    hacb.data.qpos[3:7] = [0.0, 1.0, 0.0, 0.0]  # rotated 180 degrees about x: on its back
    assert hacb.upright() == pytest.approx(-1.0)
    near = envs.make("hrl_edu/AntReacher-v0", goal_distance=(1.0, 2.0))
    for seed in range(10):
        obs, _ = near.reset(seed=seed)
        d = np.linalg.norm(obs["desired_goal"][:2] - obs["achieved_goal"][:2])
        assert 1.0 - 1e-9 <= d <= 2.0 + 1e-9
    obs, _ = near.reset(seed=0, options={"goal": [5.0, 5.0, 0.5]})  # a given goal is not moved
    np.testing.assert_allclose(obs["desired_goal"], [5.0, 5.0, 0.5])
    with pytest.raises(ValueError, match="body"):
        envs.make("hrl_edu/AntReacher-v0", body="light")
    with pytest.raises(ValueError, match="subgoal"):
        envs.make("hrl_edu/AntReacher-v0", subgoal="v")


def test_l0_updates_per_episode_sets_level_zero_alone():
    env = train.make_env("hrl_edu/PointFourRooms-v0")
    cfg = hac.HACConfig(levels=2, time_scales=(5, 10), learning_starts_episodes=0, updates_per_episode=2,
                        l0_updates_per_episode=7, batch_size=16, min_buffer_size=0)
    agent = hac.HAC(env, cfg, DDPGConfig(), seed=0)
    calls = {0: 0, 1: 0}
    for lvl in agent.levels:
        original = lvl.learner.update

        def counted(batch, _i=lvl.index, _f=original):
            calls[_i] += 1
            return _f(batch)
        lvl.learner.update = counted
    agent.run_episode(env, train=True, seed=0)
    assert calls == {0: 7, 1: 2}
    with pytest.raises(ValueError, match="l0_updates_per_episode"):
        hac.HACConfig(l0_updates_per_episode=-1)


def test_subgoal_radius_makes_subgoals_relative_offsets_on_the_position_dims():
    env = train.make_env("hrl_edu/AntReacher-v0", body="heavy", subgoal="xyz_v")
    cfg = hac.HACConfig(levels=2, time_scales=(2, 40), subgoal_radius=1.5)
    agent = hac.HAC(env, cfg, DDPGConfig(), seed=0)
    top = agent.levels[1].learner
    np.testing.assert_allclose(top.low, [-1.5, -1.5, -1.5, -3.0, -3.0])  # x, y, z offsets; velocities absolute
    seen = []
    original = agent._lower_goal

    def spy(level, action, start):
        goal = original(level, action, start)
        seen.append((np.array(action), np.array(start), goal))
        return goal
    agent._lower_goal = spy
    levels = hac.episode_transitions(agent, env, seed=0)
    for action, start, goal in seen:
        np.testing.assert_allclose(goal[:3], np.clip(start[:3] + action[:3], env.unwrapped.subgoal_low[:3],
                                                     env.unwrapped.subgoal_high[:3]), atol=1e-5)
        np.testing.assert_allclose(goal[3:], action[3:])
    # hindsight actions at level 1 are offsets too: inside [-R, R] on the position dims
    ha = levels[1]["action"][levels[1]["kind"] == "hindsight_action"]
    assert np.all(np.abs(ha[:, :3]) <= 1.5 + 1e-6)
    with pytest.raises(ValueError, match="subgoal_radius"):
        hac.HACConfig(subgoal_radius=0)


def test_warm_resume_continues_a_run_that_lost_its_replay_buffers(tmp_path):
    from hrl_edu import sweep

    kw = dict(overrides={"time_scales": "5,10", "eval_every": "300", "eval_episodes": "2",
                         "learning_starts_episodes": "0", "updates_per_episode": "2", "batch_size": "32"},
              progress=False)
    out = train.train("hac", "hrl_edu/PointFourRooms-v0", steps=600, out=tmp_path / "run", **kw)
    (out / "resume.pt").unlink()  # what a clone has: no replay buffers
    assert sweep.run_state(out, 1200)[0] == "warm"
    with pytest.raises(FileNotFoundError, match="resume.pt"):
        train.train("hac", "hrl_edu/PointFourRooms-v0", steps=1200, out=out, resume=True, progress=False)
    before = train.load_run(out).agent.levels[0].learner.actor.net[0].weight.clone()
    at = int(train.read_metrics(out)[-1]["env_steps"])
    train.train("hac", "hrl_edu/PointFourRooms-v0", steps=1200, out=out, resume="warm", progress=False)
    rows = train.read_metrics(out)
    assert rows[0]["env_steps"] <= 600 < rows[-1]["env_steps"] >= 1200
    cfg = json.loads((out / "config.json").read_text())
    assert [w["env_steps"] for w in cfg["warm_restarts"]] == [at]
    after = train.load_run(out).agent.levels[0].learner.actor.net[0].weight
    assert not torch.equal(before, after)  # it went on learning from the loaded weights


def test_subgoal_alignment_sees_a_top_level_that_points_at_the_goal():
    env = train.make_env("hrl_edu/PointFourRooms-v0")
    agent = hac.HAC(env, hac.HACConfig(levels=2, time_scales=(5, 4), subgoal_radius=0.3), DDPGConfig(), seed=0)
    top = agent.levels[1].learner

    def towards(obs, goal, explore):  # a perfect top level: the offset straight at the goal
        d = np.asarray(goal)[:2] - np.asarray(obs)[:2]
        return (0.3 * d / (np.linalg.norm(d) + 1e-9)).astype(np.float32)
    top.act = towards
    good = diag.subgoal_alignment(agent, env, episodes=2)
    top.act = lambda obs, goal, explore: -towards(obs, goal, explore)
    bad = diag.subgoal_alignment(agent, env, episodes=2)
    assert good["cos_to_goal"] > 0.99 and bad["cos_to_goal"] < -0.99


def test_readings_say_a_level_works_when_it_does_its_job():
    row = {"l0_sat": 0.9, "l0_q_sens": 0.5, "l1_subgoal_success": 0.97, "l1_sat": 0.1, "eval_success_rate": 0.9}
    lines = diag.readings(row)
    assert lines[0].startswith("level 0: works (97% of level 1's subgoals") and lines[1].startswith("level 1: works (90% greedy")


# ---------------------------------------------------------------------------------- input scale
def test_input_scale_finds_the_inputs_that_drown_the_others():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(500, 10))
    x[:, 3] = 8.0 + rng.normal(size=500)        # an absolute position far from 0
    x[:, 7] = 0.25                               # a constant input
    out = diag.input_scale(x)
    assert out["in_big"] == pytest.approx(0.1) and out["in_rms_max_dim"] == 3 and out["in_const"] == pytest.approx(0.1)
    assert out["in_big_energy"] == pytest.approx(65 / (65 + 8 + 0.0625), rel=0.05)
    assert diag.input_scale(rng.normal(size=(500, 10)))["in_big"] == 0.0
    with pytest.raises(ValueError, match=r"\(batch, inputs\) array"):
        diag.input_scale(np.zeros(5))


def test_level_instruments_read_the_inputs_through_the_normaliser():
    rng = np.random.default_rng(0)
    obs = np.hstack([rng.normal(size=(256, 2)) * 6 + 5, rng.normal(size=(256, 4))])
    batch = {"obs": obs, "goal": rng.normal(size=(256, 2)) * 6}
    raw = DDPG(6, 2, -np.ones(2), np.ones(2), DDPGConfig(), seed=0)
    normed = DDPG(6, 2, -np.ones(2), np.ones(2), DDPGConfig(normalise_inputs=True), seed=0)
    normed.norm.update(torch.as_tensor(obs), torch.as_tensor(batch["goal"]))
    a = diag.level_instruments(raw, batch, np.random.default_rng(1))
    b = diag.level_instruments(normed, batch, np.random.default_rng(1))
    assert a["in_big"] == pytest.approx(0.5) and a["in_big_energy"] > 0.9
    assert b["in_big"] == 0.0 and b["in_rms_max"] < 1.1


def test_readings_name_out_of_scale_inputs():
    row = {"l0_sat": 0.55, "l0_q_sens": 0.15, "l0_in_big": 0.12, "l0_in_big_energy": 0.86, "l0_in_rms_max": 7.3,
           "l0_in_rms_max_dim": 0, "eval_success_rate": 0.0}
    assert "inputs out of scale: 12% of its inputs" in diag.readings(row)[0]
    assert "no symptom" in diag.readings(row | {"l0_in_big_energy": 0.2})[0]


def test_diagnose_names_the_cause_of_the_shipped_raw_input_run():
    """Tutorial 09's failing run (ant level 0, raw inputs) was recorded without the input-scale instruments:
    diagnose probes its env and names the input scale; the same run with normalised inputs shows no such symptom."""
    root = Path(__file__).resolve().parent.parent / "data" / "seed_tasks" / "ant_level0"
    raw = diag.diagnose(root / "ddpg.normalise_inputs=false_s0")
    normed = diag.diagnose(root / "ddpg.normalise_inputs=true_s0")
    reading = raw.split("reading (last evaluation):")[1]
    assert "inputs out of scale" in reading and "normalise them" in reading, raw
    assert "inputs out of scale" not in normed.split("reading (last evaluation):")[1], normed
