"""hac-reg and rchac: HAC in a learned subgoal space, with and without curiosity."""

import numpy as np
import pytest
import torch

from hrl_edu import hac, rchac, train
from hrl_edu.curiosity import CuriosityConfig
from hrl_edu.regularisation import RegularisationConfig

SMALL = {"levels": "2", "time_scales": "10,10", "hac.batch_size": "64", "updates_per_episode": "5",
         "learning_starts_episodes": "1", "min_buffer_size": "10", "ddpg.hidden": "32,32",
         "regularisation.first_update": "1", "regularisation.interval": "1", "regularisation.steps_per_update": "20",
         "regularisation.c": "5", "eval_every": "400", "eval_episodes": "2"}


def _agent(algo="hac-reg", seed=0, **hr):
    env = train.make_env("PointFourRooms-v0")
    sections = train._algo(algo).defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(), {k: v for k, v in SMALL.items() if not k.startswith("eval")})
    for k, v in hr.items():
        setattr(sections["hac_reg"], k, v)
    if algo == "rchac":
        sections["curiosity"] = CuriosityConfig(hidden=(16,))
    return train._algo(algo).build(env, sections, seed), env


def _run(tmp_path, algo, name, steps=800, **extra):
    small = {k: v for k, v in SMALL.items() if algo != "hac" or not k.startswith("regularisation.")}
    out = train.train(algo, "PointFourRooms-v0", steps=steps, seed=0, out=tmp_path / name,
                      overrides={**small, **extra}, progress=False)
    return train.read_metrics(out)


def test_the_env_subgoal_space_is_never_read(monkeypatch):
    agent, env = _agent()

    def forbidden(state):
        raise AssertionError("hac-reg read the hand-designed project_to_subgoal")

    monkeypatch.setattr(type(env.unwrapped), "project_to_subgoal", forbidden)
    for ep in range(3):
        agent.run_episode(env, train=True, seed=ep)
    assert agent.rep.updates >= 1  # phi was learned meanwhile
    np.testing.assert_allclose(agent.project(np.zeros(4, np.float32)), agent.rep(np.zeros((1, 4)))[0] / 10.0,
                               rtol=1e-6)


def test_relative_subgoals_and_hindsight_actions_are_offsets_in_phi():
    agent, env = _agent(active=False)
    agent.run_episode(env, train=True, seed=0)  # one update of phi, so it is not the initial network
    agent.rep.config.interval = 10_000  # and none after the next episode: phi below is the one it played with
    levels = hac.episode_transitions(agent, env, seed=1)
    top = levels[1]
    rows = top["kind"] == "hindsight_action"
    achieved = agent.phi_bar(top["next_obs"][rows]) - agent.phi_bar(top["obs"][rows])
    # a reached subgoal keeps Delta (within epsilon of what was achieved), a missed one is what was achieved
    gap = np.abs(top["action"][rows] - achieved).max(axis=1)
    assert np.all(gap < agent.hr.threshold + 1e-5)
    assert np.any(gap < 1e-6)  # some were missed and relabelled exactly
    # level 0 pursued phi_bar(s0) + Delta: its goals are latent points, its rewards from phi_bar(s')
    low = levels[0]
    r = (np.abs(agent.phi_bar(low["next_obs"]) - low["goal"]) < agent.hr.threshold).all(1).astype(np.float32) - 1
    np.testing.assert_array_equal(low["reward"][low["kind"] == "hindsight_action"],
                                  r[low["kind"] == "hindsight_action"])


def test_level0_rewards_are_recomputed_with_the_current_phi():
    agent, env = _agent()
    rng = np.random.default_rng(0)
    nxt = rng.normal(size=(6, 4)).astype(np.float32)
    z = agent.phi_bar(nxt)
    goal = np.where(np.arange(6)[:, None] < 3, z, z + 1.0).astype(np.float32)  # 3 reached, 3 far
    batch = {"obs": nxt, "next_obs": nxt, "goal": goal, "action": np.zeros((6, 2), np.float32),
             "reward": np.full(6, -1.0, np.float32), "terminated": np.zeros(6, np.float32),
             "kind": np.zeros(6, np.int8)}
    info = agent._recompute_hook(0, batch)
    np.testing.assert_array_equal(batch["reward"], [0, 0, 0, -1, -1, -1])
    np.testing.assert_array_equal(batch["terminated"], [1, 1, 1, 0, 0, 0])
    assert info["stale_reward_share"] == pytest.approx(0.5)
    before = {k: v.copy() for k, v in batch.items()}
    assert agent._recompute_hook(1, batch) is None  # the top level is rewarded by the env: untouched
    assert all(np.array_equal(before[k], batch[k]) for k in batch)


def test_critic_ranking_anchors_the_highest_valued_states(monkeypatch):
    agent, env = _agent("rchac")
    assert agent.hr.ranking == "critic"
    for ep in range(2):
        agent.run_episode(env, train=True, seed=ep)
    seen = {}
    real = agent.rep.update

    def spy(states, eps, priorities, rank=None, episode=None):
        seen["rank"], seen["states"] = rank, states
        return real(states, eps, priorities, rank=rank, episode=episode)

    monkeypatch.setattr(agent.rep, "update", spy)
    agent.update_representation()
    states, goals, _, _ = agent._stored()
    np.testing.assert_allclose(seen["rank"], -agent.top_values(states, goals))
    learner = agent.levels[-1].learner
    with torch.no_grad():
        s, g = torch.as_tensor(states[:5]), torch.as_tensor(goals[:5])
        pi = learner.actor(s, g)
        q = learner.critic.forward(obs=s, action=pi, goal=g).reshape(-1).numpy()
        swapped = learner.critic.forward(obs=s, action=g, goal=pi).reshape(-1).numpy()
    assert not np.allclose(q, swapped, rtol=1e-3)   # goal and action are both 2-D here: only the order tells them apart
    np.testing.assert_allclose(agent.top_values(states[:5], goals[:5]), q, rtol=1e-5)


def test_novelty_and_potential_grow_and_active_choices_happen():
    agent, env = _agent()
    total = 0
    for ep in range(3):
        total += agent.run_episode(env, train=True, seed=ep)["steps"]
    assert sum(agent.novelty.counts.values()) == total  # every visited state counted once
    assert agent.potential.total  # top-level attempts recorded how close they got
    # HESS: p = e^(1 - x) / (e^(1 - x) + e^x), x = 10 * the recent success rate
    x = 10 * np.mean(agent._recent) if agent._recent else 0.0
    assert agent.p_active() == pytest.approx(np.exp(1 - x) / (np.exp(1 - x) + np.exp(x)))
    chosen = agent._active_choice()
    # the default radius keeps a chosen and pushed point inside the top level's action box
    assert chosen is not None and chosen.shape == (2,)
    assert np.all(np.abs(chosen) <= agent.hr.subgoal_bound + 1e-6), chosen


def test_checkpoint_round_trip_and_plain_hac_refused(tmp_path):
    _run(tmp_path, "hac-reg", "r")
    run = train.load_run(tmp_path / "r")
    states = np.random.default_rng(0).normal(size=(8, 4)).astype(np.float32)
    again = train.load_run(tmp_path / "r")
    np.testing.assert_array_equal(run.agent.rep(states), again.agent.rep(states))
    assert run.agent.rep.updates >= 1
    env = run.make_env()
    assert run.agent.run_episode(env, train=False, seed=3) == again.agent.run_episode(env, train=False, seed=3)
    _run(tmp_path, "hac", "h")
    state = torch.load(tmp_path / "h" / "checkpoint.pt", weights_only=False)
    with pytest.raises(ValueError, match="no subgoal representation"):
        run.agent.load_state_dict(state["agent"])


def test_resume_is_exact(tmp_path):
    extra = {"curiosity.hidden": "16"}
    straight = _run(tmp_path, "rchac", "a", steps=1200, **extra)
    _run(tmp_path, "rchac", "b", steps=800, **extra)
    train.train("rchac", "PointFourRooms-v0", steps=1200, out=tmp_path / "b", resume=True, progress=False)
    resumed = train.read_metrics(tmp_path / "b")
    keys = [k for k in straight[0] if k != "wall_s"]
    assert [[r[k] for k in keys] for r in straight] == [[r.get(k) for k in keys] for r in resumed]


def test_eta_one_rchac_is_hac_reg(tmp_path):
    a = _run(tmp_path, "hac-reg", "a", **{"hac_reg.ranking": "critic"})
    b = _run(tmp_path, "rchac", "b", eta="1.0", **{"curiosity.hidden": "16"})
    keys = [k for k in a[0] if k != "wall_s"]
    assert [[r[k] for k in keys] for r in a] == [[r[k] for k in keys] for r in b]


def test_bad_input():
    env = train.make_env("PointFourRooms-v0")
    with pytest.raises(ValueError, match="levels >= 2"):
        rchac.HACReg(env, hac.HACConfig(levels=1, time_scales=(500,)), None, RegularisationConfig(),
                     rchac.HACRegConfig())
    with pytest.raises(ValueError, match="threshold"):
        rchac.HACRegConfig(threshold=1.0, subgoal_bound=1.0)
    with pytest.raises(ValueError, match="ranking"):
        rchac.HACRegConfig(ranking="value")
    with pytest.raises(ValueError, match="latent_scale"):
        rchac.HACRegConfig(latent_scale=0)
    with pytest.raises(ValueError, match="signal"):
        CuriosityConfig(signal="noise")


@pytest.mark.slow
def test_rchac_trains_end_to_end_on_the_point_mass(tmp_path):
    """Seeded: 12k steps of RCHAC (the experiment's Point setting, phi learned every 10 episodes): every logged value
    finite, phi learned twice (the second round with the stability term) and saved with the agent, curiosity mixed in
    at both levels.

    Not asserted here: that level 0 gets better at reaching the top level's latent subgoals. With phi held fixed after
    episode 10 (``regularisation.interval=1000000``), seed 0's level-0 hit rate over 20k steps was 0.12, 0.03, 0.005,
    0.075, 0.045 per 4k-step window: no rise at a test's budget. The shipped runs (data/rchac/runs/point_rchac/Point_rchac_s{0,1,2},
    40k steps) rise from 0.01-0.04 at 10k to 0.41-0.48 at 40k, under a phi relearned every 20 episodes.
    """
    out = train.train("rchac", "PointFourRooms-v0", steps=12_000, seed=0, out=tmp_path / "r", progress=False,
                      overrides={"regularisation.interval": "10", "eval_every": "6000", "eval_episodes": "5"})
    rows = train.read_metrics(out)
    assert [r["env_steps"] >= 6000 * (i + 1) for i, r in enumerate(rows)] == [True, True]
    for row in rows:
        bad = [k for k, v in row.items() if isinstance(v, float) and np.isinf(v)]
        assert not bad, f"infinite values in {bad}"
    last = rows[-1]
    for k in ("l0_critic_loss", "l1_critic_loss", "l0_fw_loss", "l1_fw_loss", "l0_curiosity_mean", "l1_curiosity_mean",
              "phi_slowness_loss", "l0_stale_reward_share"):
        assert np.isfinite(last[k]), f"{k} is {last[k]} at {last['env_steps']} steps"
    agent = train.load_run(out).agent
    assert agent.rep.updates == 2 and agent.rep.phi_old is not None  # learned after episodes 10 and 20
