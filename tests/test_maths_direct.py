"""Direct checks of the maths, each against a closed form or code written here, never against the library's
other path: the fast update is tested equal to the readable one elsewhere, so a bug written into both passes
that test and must fail one of these.
"""

from __future__ import annotations

import copy
import math

import gymnasium as gym
import mujoco
import numpy as np
import pytest
import torch

from hrl_edu import diagnostics, envs, train
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.hac import HAC, HACConfig
from hrl_edu.sac import SAC, SACConfig

OBS, GOAL = 3, 2
LOW, HIGH = np.array([-1.0, 0.0], np.float32), np.array([1.0, 2.0], np.float32)


def _batch(n=16, seed=0, reward=None, terminated=None):
    rng = np.random.default_rng(seed)
    return {
        "obs": rng.normal(size=(n, OBS)).astype(np.float32),
        "goal": rng.normal(size=(n, GOAL)).astype(np.float32),
        "action": rng.uniform(LOW, HIGH, size=(n, 2)).astype(np.float32),
        "reward": (-rng.integers(0, 2, n) if reward is None else np.full(n, reward)).astype(np.float32),
        "next_obs": rng.normal(size=(n, OBS)).astype(np.float32),
        "terminated": (rng.integers(0, 2, n) if terminated is None else np.full(n, terminated)).astype(np.float32),
    }


def _params(module):
    return [p.detach().clone() for p in module.parameters()]


# ------------------------------------------------------------------------------------ Polyak targets
@pytest.mark.parametrize("fast", [True, False])
@pytest.mark.parametrize("algo", ["ddpg", "sac"])
def test_targets_move_by_exactly_tau_per_update(algo, fast):
    tau = 0.3
    if algo == "ddpg":
        lrn = DDPG(OBS, GOAL, LOW, HIGH, DDPGConfig(hidden=(8,), tau=tau, fast_update=fast), seed=0)
        pairs = [(lrn.critic_target, lrn.critic), (lrn.actor_target, lrn.actor)]
    else:
        lrn = SAC(OBS, GOAL, LOW, HIGH, SACConfig(hidden=(8,), tau=tau, fast_update=fast), seed=0)
        pairs = [(lrn.critics_target, lrn.critics)]
    for step in range(3):
        before = [_params(target) for target, _ in pairs]
        lrn.update(_batch(seed=step))
        for old, (target, online) in zip(before, pairs, strict=True):
            for o, t, p in zip(old, target.parameters(), online.parameters(), strict=True):
                want = (1 - tau) * o + tau * p.detach()  # theta_targ <- (1 - tau) theta_targ + tau theta
                torch.testing.assert_close(t.detach(), want, rtol=1e-6, atol=1e-7)
                assert not torch.equal(t, o) or torch.equal(o, p)  # it moved, unless already equal to online


# ------------------------------------------------------------------------------------ SAC losses and gradients
def _adam_first_step(before, after, grads, lr):
    """Adam's first step is -lr * g / (|g| + eps): the sign of each gradient entry, at the learning rate."""
    for b, a, g in zip(before, after, grads, strict=True):
        big = g.abs() > 1e-4
        torch.testing.assert_close((a - b)[big], -lr * torch.sign(g[big]), rtol=2e-3, atol=1e-7)
        assert torch.all((a - b)[~big].abs() <= lr * 1.0001)


def _log_prob(u, mean, log_std, half_range):
    """log pi(a|s) of a = tanh(u) * half_range + mid, in normalised units, u ~ N(mean, std), written out here."""
    normal = torch.distributions.Normal(mean, log_std.exp()).log_prob(u).sum(-1)
    return normal - torch.log(1 - torch.tanh(u) ** 2 + 1e-12).sum(-1)


@pytest.mark.parametrize("fast", [True, False])
def test_sac_losses_and_gradients_against_closed_forms(fast):
    cfg = SACConfig(hidden=(4,), lr=1e-3, gamma=0.9, tau=0.1, alpha_init=0.7, fast_update=fast, final_init=None)
    lrn = SAC(OBS, GOAL, LOW, HIGH, cfg, seed=3)
    ref = copy.deepcopy(lrn)  # the nets, log_alpha and random generator as they were before the update
    b = {k: torch.as_tensor(v) for k, v in _batch(seed=1).items()}
    out = lrn.update({k: v.numpy() for k, v in b.items()})
    alpha, actor, H_target = math.exp(math.log(0.7)), ref.actor, -2.0  # target entropy -|A|
    half_range = torch.as_tensor((HIGH - LOW) / 2)
    mid = torch.as_tensor((HIGH + LOW) / 2)
    gen = ref.torch_rng

    def sample(obs, goal):  # the reparameterised sample, drawn from the same stream in the same order
        mean, log_std = actor.preactivation(obs, goal)
        log_std = log_std.clamp(cfg.log_std_min, cfg.log_std_max)
        u = mean + log_std.exp() * torch.randn(mean.shape, generator=gen)
        return torch.tanh(u) * half_range + mid, _log_prob(u, mean, log_std, half_range)

    # critic: y = r + gamma (1 - d) (min_j Q_targ_j(s', a') - alpha log pi(a'|s')),  L = sum_j mean (Q_j - y)^2
    with torch.no_grad():
        a2, logp2 = sample(b["next_obs"], b["goal"])
        q_next = torch.min(ref.q1_target(b["next_obs"], a2, b["goal"]), ref.q2_target(b["next_obs"], a2, b["goal"]))
        y = b["reward"] + 0.9 * (1 - b["terminated"]) * (q_next - alpha * logp2)
    q1, q2 = ref.q1(b["obs"], b["action"], b["goal"]), ref.q2(b["obs"], b["action"], b["goal"])
    critic_loss = ((q1 - y) ** 2).mean() + ((q2 - y) ** 2).mean()
    assert out["critic_loss"] == pytest.approx(critic_loss.item(), rel=1e-5)
    grads = torch.autograd.grad(critic_loss, list(ref.critics.parameters()))
    _adam_first_step(_params(ref.critics), _params(lrn.critics), grads, cfg.lr)

    # actor: L = mean (alpha log pi(a~|s) - min_j Q_j(s, a~)), with the critics after their step
    a_new, logp = sample(b["obs"], b["goal"])
    q_pi = torch.min(lrn.q1(b["obs"], a_new, b["goal"]), lrn.q2(b["obs"], a_new, b["goal"]))
    actor_loss = (alpha * logp - q_pi).mean()
    assert out["actor_loss"] == pytest.approx(actor_loss.item(), rel=1e-4, abs=1e-6)
    grads = torch.autograd.grad(actor_loss, list(actor.parameters()))
    _adam_first_step(_params(actor), _params(lrn.actor), grads, cfg.lr)

    # temperature: L = -log_alpha * mean (log pi + target entropy); dL/dlog_alpha = -mean(log pi + target)
    alpha_loss = -math.log(0.7) * (logp.detach() + H_target).mean()
    assert out["alpha_loss"] == pytest.approx(alpha_loss.item(), rel=1e-4)
    assert out["entropy"] == pytest.approx(-logp.mean().item(), rel=1e-4)
    want = math.log(0.7) - cfg.lr * math.copysign(1.0, -(logp.detach() + H_target).mean().item())
    assert lrn.log_alpha.item() == pytest.approx(want, rel=1e-5)


# ------------------------------------------------------------------------------------ HAC's TD-target clip
@pytest.mark.parametrize("reward, clipped_to", [(-50.0, -5.0), (3.0, 0.0)])
@pytest.mark.parametrize("learner", ["ddpg", "sac"])
def test_hac_levels_clip_the_td_target_to_minus_H_and_zero(learner, reward, clipped_to):
    """A reward far outside [-H, 0] gives the target -H (or 0) exactly: L_Q = mean (Q - clip(y))^2."""
    env = gym.make("hrl_edu/PointFourRooms-v0")
    template = DDPGConfig(hidden=(8,), use_target_networks=False) if learner == "ddpg" else SACConfig(hidden=(8,))
    agent = HAC(env, HACConfig(levels=2, time_scales=(5, 5), learner=learner), template, seed=0)
    env.close()
    lvl = agent.levels[0]
    assert lvl.H == 5
    lrn = lvl.learner
    rng = np.random.default_rng(0)
    n = 32
    batch = {"obs": rng.normal(size=(n, agent.obs_dim)), "goal": rng.normal(size=(n, lvl.goal_dim)),
             "action": rng.uniform(-1, 1, (n, lvl.act_dim)), "reward": np.full(n, reward),
             "next_obs": rng.normal(size=(n, agent.obs_dim)), "terminated": np.zeros(n)}
    batch = {k: v.astype(np.float32) for k, v in batch.items()}
    t = {k: torch.as_tensor(v) for k, v in batch.items()}
    with torch.no_grad():
        critics = [lrn.critic] if learner == "ddpg" else [lrn.q1, lrn.q2]
        want = sum(((c(t["obs"], t["action"], t["goal"]) - clipped_to) ** 2).mean() for c in critics).item()
    assert lrn.update(batch)["critic_loss"] == pytest.approx(want, rel=1e-5)


# ------------------------------------------------------------------------------------ the flat agent's terminals
@pytest.mark.parametrize("algo", ["sac-her", "ddpg-her"])
def test_flat_agent_never_stores_a_time_limit_as_terminal(algo):
    env = train.make_env("PointReach-v0", max_episode_steps=7)  # every episode ends by truncation
    sections = train._algo(algo).defaults(env, None)
    sections["loop"].learning_starts = 3
    agent = train._algo(algo).build(env, sections, 0)
    for ep in range(2):
        stats = agent.run_episode(env, train=True, seed=ep)
        assert stats["steps"] == 7
    stored = agent.buffer.data["terminated"][: len(agent.buffer)]
    assert len(stored) == 14 and not stored.any(), stored
    env.close()


# ------------------------------------------------------------------------------------ greedy evaluation
class _Recorder:
    def __init__(self, learner):
        self.learner, self.explore = learner, []

    def __getattr__(self, name):
        return getattr(self.learner, name)

    def act(self, obs, goal, explore):
        self.explore.append(bool(explore))
        return self.learner.act(obs, goal, explore)


def test_greedy_evaluation_takes_no_exploring_action():
    env = train.make_env("PointReach-v0", max_episode_steps=10)
    flat = train._algo("sac-her").build(env, train._algo("sac-her").defaults(env, None), 0)
    flat.learner = rec = _Recorder(flat.learner)
    flat.run_episode(env, train=True, seed=0)  # the warm-up draws random actions, not the learner's
    flat.env_steps = 10**6  # past learning_starts: training now asks the learner to explore
    flat.run_episode(env, train=True, seed=1)
    assert rec.explore and all(rec.explore)  # the recorder sees exploration when there is some
    rec.explore.clear()
    train.evaluate(flat, env, episodes=2, seed=5)
    assert len(rec.explore) == 20 and not any(rec.explore)
    env.close()

    env = gym.make("hrl_edu/PointFourRooms-v0", max_episode_steps=30)
    agent = HAC(env, HACConfig(levels=2, time_scales=(5, 6), learning_starts_episodes=0),
                DDPGConfig(hidden=(8,), use_target_networks=False), seed=0)
    recs = []
    for lvl in agent.levels:
        lvl.learner = _Recorder(lvl.learner)
        recs.append(lvl.learner)
    agent.run_episode(env, train=True, seed=0, update=False)
    assert all(any(r.explore) for r in recs)
    for r in recs:
        r.explore.clear()
    train.evaluate(agent, env, episodes=2, seed=5)
    assert all(r.explore and not any(r.explore) for r in recs)
    env.close()


# ------------------------------------------------------------------------------------ q_sens's sign
class _Actor:
    half_range, mid = torch.ones(2), torch.zeros(2)

    def preactivation(self, obs, goal):
        return torch.full((len(obs), 2), 3.0)  # tanh(3) ~ 0.995: the greedy action sits near the corner

    def squash(self, u):
        return torch.tanh(u)


class _Critic:
    q_bound = None

    def __call__(self, obs, action, goal):
        return -(action**2).sum(-1)  # the best action is 0: the corner is worse than a uniform draw


def test_q_sens_is_negative_when_the_greedy_action_is_worse_than_random():
    lrn = type("L", (), {"actor": _Actor(), "critic": _Critic(), "low": -np.ones(2), "high": np.ones(2)})()
    batch = {"obs": np.zeros((500, 3)), "goal": np.zeros((500, 2))}
    out = diagnostics.level_instruments(lrn, batch, np.random.default_rng(0))
    uniform = np.random.default_rng(0).uniform(-1, 1, size=(500, 2)).astype(np.float32)
    want = -2 * np.tanh(np.float32(3.0)) ** 2 + (uniform**2).sum(-1).mean()  # mean Q(pi) - Q(a_unif)
    assert out["q_sens"] == pytest.approx(want, rel=1e-5) and out["q_sens"] < -1.0


# ------------------------------------------------------------------------------------ every env's stepped reward
#: each task's success threshold per goal dimension, as it is defined (docs/reference.md and the env docstrings);
#: written out here, so a threshold changed in the library does not move the test with it
THRESHOLDS = {
    "PointReach-v0": [0.05] * 2, "PointFourRooms-v0": [0.1] * 2,
    "AntReacher-v0": [0.5, 0.5, 0.2], "AntFourRooms-v0": [0.4, 0.4, 0.2],
    "UR5Reacher-v0": [math.radians(10)] * 3,
    "CausalDependency-v0": [0.041] * 2, "CausalDependency2-v0": [0.041] * 2, "CausalDependency3-v0": [0.041] * 2,
    "ArmReach7DoF-v0": [0.05] * 3, "ArmPush7DoF-v0": [0.05] * 2,
    "GoalPendulum-v0": [math.radians(9.5), 0.6],
}


def test_the_threshold_table_covers_every_env():
    assert sorted(f"hrl_edu/{k}" for k in THRESHOLDS) == sorted(envs.env_ids())


@pytest.mark.parametrize("name", sorted(THRESHOLDS))
def test_stepped_reward_on_both_sides_of_the_threshold(name):
    """From one saved state, the same step ends at the same achieved goal ag; the goal is placed by hand at
    ag + 0.5 thr (every dimension: reward 0, success) and at ag + 1.5 thr on one dimension (reward -1)."""
    env = gym.make(f"hrl_edu/{name}")
    u = env.unwrapped
    thr = np.asarray(THRESHOLDS[name])
    env.reset(seed=3)
    d = u.data
    saved = (d.qpos.copy(), d.qvel.copy(), d.act.copy(), d.time)
    action = np.zeros(env.action_space.shape, env.action_space.dtype)
    ag = env.step(action)[0]["achieved_goal"].copy()

    def step_with_goal(goal):
        d.qpos[:], d.qvel[:], d.act[:], d.time = saved
        mujoco.mj_forward(u.model, d)
        u._goal = goal
        obs, reward, terminated, _, info = env.step(action)
        np.testing.assert_allclose(obs["achieved_goal"], ag, atol=0.05 * thr.min())  # a 7-DoF arm settles slightly differently
        return reward, info["is_success"]

    for sign in (1, -1):
        assert step_with_goal(ag + sign * 0.5 * thr) == (0.0, 1.0)
    for j in range(len(thr)):
        for sign in (1, -1):
            assert step_with_goal(ag + sign * 1.5 * thr * np.eye(len(thr))[j]) == (-1.0, 0.0), (j, sign)
    env.close()


# ------------------------------------------------------------------------------------ the active subgoal choice
def test_active_choice_takes_the_least_novel_and_least_potential_candidate_each_in_its_role(monkeypatch):
    """score = novelty + w * potential (HESS), lowest wins. Two candidates, A = (10, 0) and B = (0, 10), each best
    on one term: with w = 10 the potential decides; with w = 0.01 the novelty does."""
    from test_rchac import _agent

    agent, env = _agent()
    env.close()
    A, B = np.array([10.0, 0.0]), np.array([0.0, 10.0])
    n = 40
    agent._store_s[:n] = 0.0
    agent._store_s[:n, 0] = np.arange(n) % 2  # even rows are A, odd rows B
    agent._store_n = n
    agent._sub = np.zeros(2, np.float32)
    monkeypatch.setattr(agent, "rep", lambda s: np.where(np.asarray(s)[:, :1] == 0, A, B))
    monkeypatch.setattr(agent, "search_radius", lambda: 1e9)
    # A is rarely visited (novelty 1 for B, 0 for A: the lower the better), B is where attempts got close
    monkeypatch.setattr(agent, "novelty_of", lambda z: np.where(z[:, 0] > 0, 0.0, 5.0))
    monkeypatch.setattr(agent.potential, "value", lambda z: np.where(z[:, 0] > 0, 3.0, 0.0))
    push, scale = agent.hr.push, agent.hr.latent_scale

    def chosen(weight):
        agent.hr.potential_weight = weight
        return agent._active_choice() * scale  # raw latent units, relative to z_now = 0

    # w = 10: A scores 0 + 10 * 1, B scores 1 + 0: B, pushed on along its direction
    np.testing.assert_allclose(chosen(10.0), B + push * B / 10.0, rtol=1e-6)
    # w = 0.01: A scores 0 + 0.01, B scores 1: A
    np.testing.assert_allclose(chosen(0.01), A + push * A / 10.0, rtol=1e-6)
