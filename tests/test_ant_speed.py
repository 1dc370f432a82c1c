"""The ant pipeline's speed switches: the fast physics (a switch, default off), the fast actor forward and
the torch thread count (both on by default, so both must leave a seeded run's results bit for bit)."""

import dataclasses
import os

import gymnasium as gym
import mujoco
import numpy as np
import pytest
import torch

import hrl_edu  # noqa: F401  (registers the envs)
from hrl_edu import train
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.hac import HAC, HACConfig


def _ant(**kw):
    return gym.make("hrl_edu/AntReacher-v0", body="heavy", subgoal="xy", **kw)


# ------------------------------------------------------------------------------------ physics switch
def test_default_physics_is_hacs_rk4_and_fast_is_euler_at_the_same_steps():
    hac, fast = _ant().unwrapped, _ant(physics="fast").unwrapped
    assert hac.physics == "hac" and hac.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert fast.model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    # the task's timing is the same: 0.02 s steps, 15 per action
    assert hac.model.opt.timestep == fast.model.opt.timestep == 0.02
    assert hac.frame_skip == fast.frame_skip == 15
    assert hac.metadata["render_fps"] == fast.metadata["render_fps"]


def test_fast_physics_moves_the_ant_differently_and_the_default_is_unchanged():
    def torso(**kw):
        env = _ant(**kw)
        env.reset(seed=0)
        rng = np.random.default_rng(0)
        for _ in range(20):
            obs, *_ = env.step(rng.uniform(-1, 1, 8).astype(np.float32))
        return obs["observation"][:3]

    default, explicit, fast = torso(), torso(physics="hac"), torso(physics="fast")
    np.testing.assert_array_equal(default, explicit)
    assert not np.array_equal(default, fast)
    assert np.all(np.isfinite(fast)) and 0.2 < fast[2] < 0.8  # standing, not blown up


def test_unknown_physics_is_named():
    with pytest.raises(ValueError, match=r"physics='rk2' unknown; allowed: 'hac', 'fast'"):
        _ant(physics="rk2")


# ------------------------------------------------------------------------------------ fast actor forward
def _ddpg(fast_act: bool) -> DDPG:
    cfg = DDPGConfig(normalise_inputs=True, q_bound=25.0, fast_act=fast_act)
    return DDPG(29, 2, -np.ones(8), np.ones(8), cfg, seed=3)


def test_fast_act_gives_the_actor_modules_actions_bit_for_bit():
    fast, readable = _ddpg(True), _ddpg(False)
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(16, 29)).astype(np.float32) * 3
    goal = rng.normal(size=(16, 2)).astype(np.float32) * 3
    for lrn in (fast, readable):  # the normaliser away from identity, so the test sees it
        lrn.norm.update(torch.from_numpy(obs[:8] + 1.0), torch.from_numpy(goal[:8] - 2.0))
    for i in range(16):
        for explore in (False, True):
            np.testing.assert_array_equal(fast.act(obs[i], goal[i], explore), readable.act(obs[i], goal[i], explore))
    np.testing.assert_array_equal(fast.act(obs, goal, False), readable.act(obs, goal, False))


def _short_hac_run(fast_act: bool):
    env = _ant(max_episode_steps=40)
    cfg = HACConfig(levels=2, time_scales=(8, 5), updates_per_episode=3, batch_size=32,
                    learning_starts_episodes=1, subgoal_radius=2.0, l0_goal_horizon=10)
    learner = DDPGConfig(use_target_networks=False, normalise_inputs=True, fast_act=fast_act)
    torch.manual_seed(0)
    agent = HAC(env, cfg, learner_config=learner, seed=5)
    stats = [agent.run_episode(env, train=True, seed=7 if i == 0 else None) for i in range(3)]
    stats.append(agent.run_episode(env, train=False, seed=11))
    params = [p.detach().clone() for lvl in agent.levels for p in lvl.learner.actor.parameters()]
    env.close()
    return stats, params


def test_a_seeded_hac_run_is_the_same_with_and_without_fast_act():
    (s_fast, p_fast), (s_read, p_read) = _short_hac_run(True), _short_hac_run(False)
    assert s_fast == s_read
    assert any("critic_loss" in k for k in s_fast[-2]), "no update ran: the test compares nothing"
    for a, b in zip(p_fast, p_read, strict=True):
        assert torch.equal(a, b)


# ------------------------------------------------------------------------------------ torch threads
def test_torch_threads_default_is_the_cores_given(monkeypatch):
    assert train.TrainConfig().torch_threads is None
    monkeypatch.setenv("OMP_NUM_THREADS", "1")  # what a sweep worker is given
    assert train.default_torch_threads() == 1
    monkeypatch.delenv("OMP_NUM_THREADS")
    assert train.default_torch_threads() >= 1
    with pytest.raises(ValueError, match="torch_threads must be an integer >= 1"):
        train.TrainConfig(torch_threads=0)


def _ddpg_updates(threads: int) -> torch.Tensor:
    """Ten DDPG updates at HAC's batch of 1024 on the ant's sizes; the parameters after them."""
    before = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        lrn = _ddpg(True)
        rng = np.random.default_rng(1)
        for _ in range(10):
            b = {"obs": rng.normal(size=(1024, 29)), "goal": rng.normal(size=(1024, 2)),
                 "action": rng.uniform(-1, 1, size=(1024, 8)), "reward": -rng.integers(0, 2, 1024),
                 "next_obs": rng.normal(size=(1024, 29)), "terminated": rng.integers(0, 2, 1024)}
            lrn.update({k: np.asarray(v, np.float32) for k, v in b.items()})
        return torch.cat([p.detach().flatten() for p in [*lrn.actor.parameters(), *lrn.critic.parameters()]])
    finally:
        torch.set_num_threads(before)


def test_two_threads_give_the_same_updates_and_run_as_one(tmp_path):
    # the CPUs this process may use, not OMP_NUM_THREADS (`make test` sets 1 for its workers; the test sets its own)
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if cpus < 2:
        pytest.skip("one core: nothing to compare")
    assert torch.equal(_ddpg_updates(1), _ddpg_updates(2))
    before = torch.get_num_threads()
    rows = []
    try:
        for n in (1, 2):
            out = tmp_path / f"t{n}"
            train.train("sac-her", "hrl_edu/PointReach-v0", steps=400, seed=2, out=out, progress=False,
                        overrides={"torch_threads": str(n), "eval_every": "200", "eval_episodes": "2",
                                   "learning_starts": "100"})
            rows.append([{k: v for k, v in r.items() if "time" not in k and "wall" not in k and "per_s" not in k}
                         for r in train.read_metrics(out)])
    finally:
        torch.set_num_threads(before)
    assert rows[0] and rows[0] == rows[1]
    assert any("loss" in k for k in rows[0][-1]), "no update ran: the test compares nothing"


def test_config_fields_are_switches():
    assert DDPGConfig().fast_act is True
    assert dataclasses.replace(DDPGConfig(), fast_act=False).fast_act is False
