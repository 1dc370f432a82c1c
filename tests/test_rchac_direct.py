"""hrl_edu.rchac's pieces on hand-set inputs: the config's messages, the latent subgoal space, the offsets and their
hindsight actions, the potential after an attempt, the active choice's radius, the novelty table, the state store,
the batch hook's dense reward and the checkpoint fields.

Each test pins one behaviour that tests/test_rchac.py leaves open (mutation testing found them: see
data/benchmarks/mutation.md). Expected values are written out by hand; phi is replaced by a fixed linear map where
a value depends on it, and HAC's episode by a script where only the bookkeeping around it is read.
"""

import math

import numpy as np
import pytest
import torch
from messages import full
from test_rchac import _agent

from hrl_edu.rchac import HACRegConfig


# ------------------------------------------------------------------------- the config's checks
@pytest.mark.parametrize("kwargs, message", [
    ({"low_reward": "exp"}, "low_reward 'exp' unknown; allowed: sparse, dense"),
    ({"low_reward": "dense", "recompute_rewards": False},
     "low_reward='dense' is computed on sampled batches: it needs recompute_rewards=True"),
    ({"offsets": "unit"}, "offsets 'unit' unknown; allowed: box, measured, margin"),
    ({"offsets": "measured", "relative_subgoals": False},
     "offsets='measured' scales offsets: it needs relative_subgoals=True"),
    ({"offsets": "margin", "relative_subgoals": False},
     "offsets='margin' scales offsets: it needs relative_subgoals=True"),
    ({"dense_scale": 0.0}, "dense_scale must be > 0; got 0.0"),
    ({"dense_scale": math.nan}, "dense_scale must be > 0; got nan"),
    ({"reach_multiple": -1.0}, "reach_multiple must be > 0; got -1.0"),
    ({"ranking": "value"}, "ranking 'value' unknown; allowed: loss, critic"),
    ({"novelty": "rnd"}, "novelty 'rnd' unknown; allowed: future, visits"),
    ({"potential": "none"}, "potential 'none' unknown; allowed: hess, start_all"),
    ({"radius": 0.0}, "radius must be None or > 0; got 0.0"),
    ({"radius": math.nan}, "radius must be None or > 0; got nan"),
    ({"subgoal_bound": 0.0}, "subgoal_bound must be > 0; got 0.0"),
    ({"threshold": 0.0}, "threshold must be > 0; got 0.0"),
    ({"latent_scale": math.nan}, "latent_scale must be > 0; got nan"),
    ({"threshold": 1.0, "subgoal_bound": 1.0},
     "threshold=1.0 must be below subgoal_bound=1.0: otherwise every subgoal counts as reached at once"),
    ({"store_size": 0}, "store_size must be >= 1; got 0"),
    ({"candidates": 0}, "candidates must be >= 1; got 0"),
    ({"success_window": 0}, "success_window must be >= 1; got 0"),
    ({"future_every": 0}, "future_every must be >= 1; got 0"),
])
def test_config_refuses_each_bad_field_with_its_message(kwargs, message):
    with pytest.raises(ValueError, match=full(message)):
        HACRegConfig(**kwargs)


def test_config_accepts_the_edges():
    # the smallest counts, a radius, the dense reward with recomputation, scaled offsets with relative subgoals
    HACRegConfig(store_size=1, candidates=1, success_window=1, future_every=1, radius=0.5, threshold=0.99,
                 low_reward="dense", offsets="margin", dense_scale=1e-3, reach_multiple=1e-3)
    HACRegConfig(offsets="box", relative_subgoals=False)


# ------------------------------------------------------------------------- the latent subgoal space
def _linear(agent, scale=(1.0, 2.0)):
    """phi(s) = (scale_0 s_0, scale_1 s_1): a fixed map, so latent values can be written out."""
    agent.rep = lambda s: np.asarray(s, np.float64)[:, :2] * np.asarray(scale)
    return agent


def test_subgoal_space_is_the_box_b_with_threshold_epsilon_in_phi_bar():
    agent, env = _agent(subgoal_bound=0.5, threshold=0.2)
    env.close()
    low, high, thr, project = agent._subgoal_space(None)
    np.testing.assert_array_equal(low, [-0.5, -0.5])
    np.testing.assert_array_equal(high, [0.5, 0.5])
    np.testing.assert_array_equal(thr, [0.2, 0.2])
    assert low.dtype == high.dtype == np.float32
    assert project == agent.phi_bar


def test_phi_bar_divides_by_kappa_for_one_state_and_for_a_batch():
    agent, env = _agent(latent_scale=4.0)
    env.close()
    _linear(agent)
    np.testing.assert_allclose(agent.phi_bar(np.array([8.0, 4.0, 0.0, 0.0])), [2.0, 2.0])
    np.testing.assert_allclose(agent.phi_bar(np.array([[8.0, 4.0, 0, 0], [4.0, 0.0, 0, 0]])), [[2.0, 2.0], [1.0, 0.0]])


def test_margin_reach_is_the_root_of_the_margin_over_kappa_and_sets_rho():
    agent, env = _agent(latent_scale=4.0)
    env.close()
    agent.rep.config.margin = 9.0
    assert agent.margin_reach() == pytest.approx(0.75)
    margin, env = _agent(offsets="margin", latent_scale=4.0, reach_multiple=2.0, subgoal_bound=0.5)
    env.close()
    # rho = m R / b with R = sqrt(1) / 4 (the default margin 1)
    assert margin.offset_scale == pytest.approx(2.0 * 0.25 / 0.5)


def test_lower_goal_is_start_plus_rho_times_the_action_and_the_top_level_remembers_it():
    agent, env = _agent()
    env.close()
    agent.offset_scale = 0.5
    agent._training, agent._state = True, np.arange(4, dtype=np.float64)
    goal = agent._lower_goal(1, np.array([1.0, -1.0]), np.array([0.25, 0.25], np.float32))
    np.testing.assert_allclose(goal, [0.75, -0.25])
    assert goal.dtype == np.float32
    np.testing.assert_array_equal(agent._attempt_goal, goal)
    (ep, state), = agent._boundary
    assert ep == agent.train_episodes and state.dtype == np.float32
    np.testing.assert_array_equal(state, [0, 1, 2, 3])
    # not training: the goal is remembered, no decision state stored
    agent._training = False
    agent._lower_goal(1, np.zeros(2), np.zeros(2, np.float32))
    assert len(agent._boundary) == 1
    absolute, env = _agent(relative_subgoals=False)
    env.close()
    absolute._training = False
    np.testing.assert_array_equal(absolute._lower_goal(1, np.array([0.3, 0.4]), np.ones(2)), [0.3, 0.4])



def test_lower_goal_scales_an_action_that_is_not_plus_or_minus_one_by_rho():
    # |action| != 1, so rho * action and rho / action differ
    agent, env = _agent()
    env.close()
    agent.offset_scale, agent._training = 0.5, False
    goal = agent._lower_goal(0, np.array([2.0, -0.5]), np.array([0.25, 0.25], np.float32))
    np.testing.assert_allclose(goal, [0.25 + 0.5 * 2.0, 0.25 - 0.5 * 0.5])

def test_achieved_action_is_the_offset_over_rho_clipped_to_the_box_unless_offsets_are_the_box():
    agent, env = _agent(offsets="measured", subgoal_bound=0.5)
    env.close()
    agent.offset_scale = 0.5
    agent._sub = np.array([1.0, 0.1])
    # (sub - start) / rho = (2, 0.2) -> clipped to b = 0.5 on the first dimension
    np.testing.assert_allclose(agent._achieved_action(1, np.zeros(2)), [0.5, 0.2])
    agent._sub = np.array([-1.0, 0.1])
    np.testing.assert_allclose(agent._achieved_action(1, np.zeros(2)), [-0.5, 0.2])
    box, env = _agent(subgoal_bound=0.5)
    env.close()
    box._sub = np.array([1.0, 0.1])
    np.testing.assert_allclose(box._achieved_action(1, np.array([0.0, 0.1])), [1.0, 0.0])
    absolute, env = _agent(relative_subgoals=False)
    env.close()
    absolute._sub = np.array([0.3, 0.4])
    np.testing.assert_array_equal(absolute._achieved_action(1, np.zeros(2)), [0.3, 0.4])


def test_attempt_over_adds_the_raw_latent_miss_at_the_goal_hess_or_the_start_start_all():
    agent, env = _agent(latent_scale=2.0)
    env.close()
    agent._sub, agent._attempt_goal = np.array([0.0, 0.0]), np.array([1.5, 2.0])
    agent._attempt_active = False
    agent._attempt_over(np.zeros(2))
    assert not agent.potential.total  # hess: a policy subgoal adds nothing
    agent._attempt_active = True
    agent._attempt_over(np.zeros(2))
    # the miss |(0 - (1.5, 2)) * 2| = 5, in the cell of the goal's raw point (3, 4): cell 3 -> (1, 1)
    assert dict(agent.potential.total) == {(1, 1): pytest.approx(5.0)}
    assert agent._attempt_active is False
    start_all, env = _agent(latent_scale=2.0, potential="start_all")
    env.close()
    start_all._sub, start_all._attempt_goal, start_all._attempt_active = np.zeros(2), np.array([1.5, 2.0]), False
    start_all._attempt_over(np.array([-1.0, 2.0]))  # raw (-2, 4): cell (-1, 1)
    assert dict(start_all.potential.total) == {(-1, 1): pytest.approx(5.0)}


def test_search_radius_given_or_the_box_less_the_push():
    agent, env = _agent(radius=7.0)
    env.close()
    assert agent.search_radius() == 7.0
    box, env = _agent(subgoal_bound=1.0, latent_scale=10.0)
    env.close()
    box.hr.push = 5.0
    assert box.search_radius() == pytest.approx(5.0)  # 1 * 1 * 10 - 5
    box.hr.push = 20.0
    assert box.search_radius() == pytest.approx(1e-6)
    scaled, env = _agent(offsets="measured", subgoal_bound=1.0, latent_scale=10.0)
    env.close()
    scaled.offset_scale = 0.5  # box half-width 5 raw units
    scaled.hr.push = 1.0
    assert scaled.search_radius() == pytest.approx(4.0)
    scaled.hr.push = 4.0
    assert scaled.search_radius() == pytest.approx(2.5)  # half the box


def test_novelty_is_the_visit_count_or_the_future_table_with_visits_where_it_has_no_cell():
    agent, env = _agent()
    env.close()
    z = np.array([[0.5, 0.5], [4.0, 0.5], [7.0, 0.5]])  # cells (0, 0), (1, 0), (2, 0)
    agent.novelty.add(z[:1])
    agent.novelty.add(z[:2])
    np.testing.assert_array_equal(agent.novelty_of(z), [2, 1, 0])  # no table yet: visits
    agent.future_table = {(1, 0): 9.5}
    np.testing.assert_array_equal(agent.novelty_of(z), [2, 9.5, 0])
    agent.hr.novelty = "visits"
    np.testing.assert_array_equal(agent.novelty_of(z), [2, 1, 0])


def test_future_table_splits_the_decision_states_by_episode():
    agent, env = _agent()
    env.close()
    _linear(agent, (1.0, 1.0))
    agent.future_table = {(9, 9): 1.0}
    agent.update_future_table()
    assert agent.future_table == {}  # no decision state: empty
    s = lambda x: np.array([x, 0.5, 0, 0], np.float32)  # noqa: E731
    agent.novelty.add(np.array([[0.5, 0.5], [0.5, 0.5], [4.0, 0.5]]))  # cell (0, 0) twice, (1, 0) once
    agent._boundary.extend([(0, s(0.5)), (0, s(4.0)), (1, s(0.5))])
    agent.update_future_table()
    # episode 0: N = (2 + 0.99 * 1, 1); episode 1: N = (2,); cell (0, 0) the mean of 2.99 and 2
    assert agent.future_table == {(0, 0): pytest.approx((2.99 + 2) / 2), (1, 0): pytest.approx(1.0)}


def test_p_active_is_hess_probability_of_the_recent_success_and_one_over_one_plus_e_inverse_at_none():
    agent, env = _agent()
    env.close()
    assert agent.p_active() == pytest.approx(1 / (1 + math.exp(-1)))  # no episode yet: rate 0
    agent._recent.extend([1.0, 0.0, 0.0, 0.0])
    assert agent.p_active() == pytest.approx(1 / (1 + math.exp(2 * 2.5 - 1)))


# ------------------------------------------------------------------------- the state store
def test_store_lists_its_states_oldest_first_once_the_ring_wraps():
    agent, env = _agent(store_size=3)
    env.close()
    for i in range(2):
        agent._store_s[i], agent._store_ep[i] = i, 10 + i
    agent._store_n, agent._store_pos = 2, 2
    s, _, ep, order = agent._stored()
    np.testing.assert_array_equal(order, [0, 1])
    np.testing.assert_array_equal(ep, [10, 11])
    agent._store_s[:] = np.arange(3)[:, None]
    agent._store_n, agent._store_pos = 3, 1  # slot 1 is the oldest, slot 0 the newest
    s, _, _, order = agent._stored()
    np.testing.assert_array_equal(order, [1, 2, 0])
    np.testing.assert_array_equal(s[:, 0], [1, 2, 0])


def test_step_env_stores_each_training_state_with_its_goal_episode_and_top_priority():
    agent, env = _agent(store_size=7)
    agent.rep.config.first_update = 10**6  # no phi update: the priorities stay as stored
    agent._store_p[:] = 0.5
    steps = agent.run_episode(env, train=True, seed=0)["steps"]
    assert steps > 7
    assert agent._store_n == 7 and agent._store_pos == steps % 7
    np.testing.assert_array_equal(agent._store_ep, np.zeros(7))
    np.testing.assert_array_equal(agent._store_p, np.ones(7))
    # the newest slot holds the last state, with the task goal it was played for
    last = (agent._store_pos - 1) % 7
    np.testing.assert_array_equal(agent._store_s[last], agent._state.astype(np.float32))
    np.testing.assert_array_equal(agent._store_g[last], np.float32(agent._goals[-1]))
    agent.run_episode(env, train=False, seed=1)  # evaluation stores nothing
    assert agent._store_pos == steps % 7
    env.close()


# ------------------------------------------------------------------------- level 0's batches
def test_dense_low_reward_is_minus_scale_times_the_raw_latent_distance_and_terminated_the_hit_test():
    agent, env = _agent(low_reward="dense", dense_scale=0.5, latent_scale=2.0, threshold=0.1)
    env.close()
    _linear(agent, (1.0, 1.0))
    nxt = np.array([[0.0, 0.0, 0, 0], [2.0, 2.0, 0, 0], [0.0, 0.0, 0, 0]], np.float32)  # phi_bar (0, 0), (1, 1)
    goal = np.array([[1.5, 2.0], [1.0, 1.05], [1.5, 2.0]], np.float32)
    batch = {"next_obs": nxt, "goal": goal, "reward": np.full(3, -1.0, np.float32),
             "terminated": np.zeros(3, np.float32)}
    info = agent._recompute_hook(0, batch)
    # raw distances |(0, 0) - (3, 4)| = 5 and |(2, 2) - (2, 2.1)| = 0.1
    np.testing.assert_allclose(batch["reward"], [-2.5, -0.05, -2.5], rtol=1e-5)
    np.testing.assert_array_equal(batch["terminated"], [0.0, 1.0, 0.0])
    assert batch["terminated"].dtype == np.float32
    # only the second row's stored -1 is no longer the hit test's value (0)
    assert info == {"stale_reward_share": pytest.approx(1 / 3)}


def test_no_recomputation_leaves_level_zero_alone():
    agent, env = _agent(recompute_rewards=False)
    env.close()
    assert agent._recompute_hook(0, {"reward": np.zeros(1)}) is None


# ------------------------------------------------------------------------- checkpoints and resumes
def _played(algo="hac-reg", **hr):
    agent, env = _agent(algo, **hr)
    for ep in range(2):
        agent.run_episode(env, train=True, seed=ep)
    agent._boundary.append((7, np.ones(4, np.float32)))
    agent.future_table = {(1, 2): 3.5}
    agent.offset_scale = 0.25
    return agent, env


def test_checkpoint_carries_phi_and_rho_and_a_fresh_agent_reads_them():
    agent, env = _played()
    fresh, _ = _agent()
    fresh.load_state_dict(agent.state_dict())
    s = np.random.default_rng(0).normal(size=(5, 4)).astype(np.float32)
    np.testing.assert_array_equal(fresh.rep(s), agent.rep(s))
    assert fresh.offset_scale == 0.25
    state = agent.state_dict()
    del state["offset_scale"]  # saved before the field existed: offsets were the box
    fresh.load_state_dict(state)
    assert fresh.offset_scale == 1.0 and isinstance(fresh.offset_scale, float)
    msg = ("this checkpoint has no subgoal representation phi: it was saved by plain HAC/CHAC, not hac-reg or rchac")
    with pytest.raises(ValueError, match=full(msg)):
        fresh.load_state_dict({k: v for k, v in state.items() if k != "representation"})
    env.close()


def test_rchac_checkpoint_carries_the_forward_models_and_refuses_one_without():
    agent, env = _played("rchac")
    env.close()
    fresh, _ = _agent("rchac")
    fresh.load_state_dict(agent.state_dict())
    for a, b in zip(agent.curiosity, fresh.curiosity, strict=True):
        for k, v in a.model.state_dict().items():
            assert torch.equal(b.model.state_dict()[k], v), k
        assert b.rng.bit_generator.state == a.rng.bit_generator.state
    assert len(agent.state_dict()["curiosity"]) == 2
    msg = "this checkpoint has no forward models: it was saved by hac-reg, not rchac"
    with pytest.raises(ValueError, match=full(msg)):
        fresh.load_state_dict({k: v for k, v in agent.state_dict().items() if k != "curiosity"})


def test_resume_state_round_trips_the_store_counts_potential_generator_boundary_and_table():
    agent, env = _played(store_size=1000)
    env.close()
    state = agent.resume_state()
    fresh, _ = _agent(store_size=1000)
    fresh.load_resume_state(state)
    n = agent._store_n
    assert fresh._store_n == n and fresh._store_pos == n % 1000
    for name in ("_store_s", "_store_g", "_store_ep", "_store_p"):
        np.testing.assert_array_equal(getattr(fresh, name)[:n], getattr(agent, name)[:n])
    assert dict(fresh.novelty.counts) == dict(agent.novelty.counts)
    assert dict(fresh.potential.total) == dict(agent.potential.total)
    assert list(fresh._recent) == list(agent._recent)
    assert fresh.act_rng.random() == agent.act_rng.random()
    assert len(fresh._boundary) == len(agent._boundary)
    assert all(e1 == e2 and np.array_equal(s1, s2)
               for (e1, s1), (e2, s2) in zip(fresh._boundary, agent._boundary, strict=True))
    assert fresh.future_table == {(1, 2): 3.5}
    # a resume saved before the boundary and the table existed: both start empty
    fresh._boundary.append((0, np.zeros(4)))
    fresh.load_resume_state({k: v for k, v in state.items() if k not in ("boundary", "future_table")})
    assert not fresh._boundary and fresh.future_table == {}


# ------------------------------------------------------------------------- the hit tallies
def test_run_level_tallies_the_top_levels_subgoals_by_who_chose_them(monkeypatch):
    """Level 0's attempt replaced by one that ends at goal + (0.3, 0.4): the raw miss is 10 * 0.5 = 5."""
    from hrl_edu import hac

    def attempt(self, i, goal, testing):
        self._sub = np.asarray(goal) + np.array([0.3, 0.4])
        self._status[i] = self._reach
        return False

    monkeypatch.setattr(hac.HAC, "_run_level", attempt)
    agent, env = _agent(latent_scale=10.0, potential="start_all")
    env.close()
    agent._split, agent._status, agent._training, agent._attempt_goal = {}, np.zeros(2, bool), False, None
    agent._reach, agent._attempt_active = True, True
    agent._run_level(0, np.zeros(2), False)
    agent._reach, agent._attempt_active = True, False
    agent._run_level(0, np.zeros(2), False)
    agent._run_level(0, np.ones(2), False)
    agent._reach = False
    agent._run_level(0, np.ones(2), False)
    agent._run_level(1, np.ones(2), False)  # the top level's own run is no attempt at a subgoal
    assert agent._split == {"active": [1.0, 1.0, pytest.approx(5.0)], "policy": [2.0, 3.0, pytest.approx(15.0)]}
    assert not agent.potential.total  # not training: no potential
    agent._training, agent._attempt_goal, agent._start_of_attempt = True, np.ones(2), np.zeros(2)
    agent._run_level(0, np.ones(2), False)
    assert dict(agent.potential.total) == {(0, 0): pytest.approx(5.0)}  # start_all: at the start's cell


def test_episode_stats_and_evaluation_diagnostics_are_hits_over_attempts(monkeypatch):
    from hrl_edu import hac

    agent, env = _agent(active=False)
    stats = agent.run_episode(env, train=True, seed=0)
    hit, n, dist = agent._split["policy"]
    assert n == agent._proposed[1] and hit == agent._hit[1]
    assert stats["l1_hit_policy"] == hit / n == stats["l1_subgoal_success"]
    assert stats["l1_miss_dist_policy"] == pytest.approx(dist / n)
    assert "p_active" in stats and not agent._eval_split  # training tallies stay out of the evaluation's
    hits = attempts = dists = 0.0
    for seed in (1, 2):
        agent.run_episode(env, train=False, seed=seed)
        hits, attempts, dists = hits + agent._hit[1], attempts + agent._proposed[1], dists + agent._split["policy"][2]
    out = agent.diagnostics()
    assert out["eval_l1_hit_policy"] == pytest.approx(hits / attempts)
    assert out["eval_l1_miss_dist_policy"] == pytest.approx(dists / attempts)
    assert "eval_l1_hit_policy" not in agent.diagnostics()  # read once, then reset
    seen = []
    monkeypatch.setattr(hac.HAC, "diagnostics", lambda self, n: seen.append(n) or {})
    agent.diagnostics()
    agent.diagnostics(n=5)
    assert seen == [1024, 5]  # HAC's instruments on 1024 rows by default
    agent._eval_split = {"active": [0.0, 0.0, 0.0]}
    assert not any(k.startswith("eval_l1") for k in agent.diagnostics())  # no attempt: no rate
    env.close()


# ------------------------------------------------------------------------- phi's update round
class _FakeRep:
    """phi(s) = (s_0, s_1) and an update that returns fixed losses, to read update_representation's bookkeeping."""

    def __init__(self, config, stability):
        self.config, self.updates, self.stability, self.seen = config, 3, stability, None

    def __call__(self, s):
        return np.asarray(s, np.float64)[:, :2]

    def due(self, episode):
        return False

    def update(self, states, eps, priorities, rank=None, episode=None):
        self.seen = (states.copy(), eps.copy(), priorities.copy(), rank, episode)
        return {"slowness_loss": list(range(60)), "stability_loss": self.stability, "drift": 0.7,
                "stable_weight": 0.2, "priorities": np.arange(len(states), dtype=np.float64) + 5}


@pytest.mark.parametrize("offsets", ["measured", "box"])
def test_update_representation_reports_the_round_and_measures_one_attempts_reach(offsets):
    agent, env = _agent(offsets=offsets, latent_scale=10.0, reach_multiple=2.0, subgoal_bound=0.5)
    env.close()
    agent.levels[1].H = 4  # only level 0's attempts count
    stability = [float(x) for x in range(100, 160)] if offsets == "box" else []
    agent.rep = _FakeRep(agent.rep.config, stability)
    # one episode of 12 states s_t = (t, 0, ...): phi_bar moves 0.1 per step, 1.0 per attempt of H_0 = 10 steps
    agent._store_s[:12, 0] = np.arange(12)
    agent._store_g[:12] = 0.5
    agent._store_n = agent._store_pos = 12
    agent.train_episodes = 4
    out = agent.update_representation()
    states, eps, priorities, rank, episode = agent.rep.seen
    assert rank is None and episode == 4 and len(states) == 12
    np.testing.assert_array_equal(priorities, np.ones(12))
    np.testing.assert_array_equal(agent._store_p[:12], np.arange(12) + 5)  # the new priorities, stored
    # pairs (0, 10), (1, 11) move (1, 0) in phi_bar: RMS over pairs and dimensions sqrt(1/2)
    reach = math.sqrt(0.5)
    expected = {"phi_slowness_loss": 34.5, "phi_updates": 3, "phi_drift": 0.7, "phi_stable_weight": 0.2,
                "phi_attempt_reach": pytest.approx(reach)}
    if offsets == "measured":
        expected["offset_scale"] = pytest.approx(reach * 2.0 / 0.5)
    else:
        expected.update(offset_scale=1.0, phi_stability_loss=134.5)  # the mean of the last 50, 110..159
    assert out == expected
    assert agent.offset_scale == pytest.approx(expected["offset_scale"])


def test_update_representation_keeps_rho_when_no_attempt_can_be_measured():
    agent, env = _agent(offsets="measured")
    env.close()
    agent.rep = _FakeRep(agent.rep.config, [])
    agent._store_n = agent._store_pos = 5  # shorter than one attempt: reach 0
    agent.offset_scale = 0.3
    assert agent.update_representation()["offset_scale"] == 0.3


# ------------------------------------------------------------------------- the active choice
def test_propose_counts_active_choices_and_clips_them_to_the_box(monkeypatch):
    agent, env = _agent()
    env.close()
    agent._state, agent._sub, agent._training = np.zeros(4, np.float32), np.array([0.1, 0.2]), True
    agent.rep.updates, agent._store_n = 1, 1  # the least that allows a choice
    monkeypatch.setattr(agent, "p_active", lambda: 1.0)
    top, low = agent.levels[1], agent.levels[0]
    picks = iter([np.array([3.0, 0.5]), np.array([0.5, -0.5]), np.array([-2.0, 0.0])])
    monkeypatch.setattr(agent, "_active_choice", lambda: next(picks))
    a = agent._propose(top, np.zeros(2, np.float32), True)
    np.testing.assert_array_equal(a, [1.0, 0.5])
    assert a.dtype == np.float32 and agent._attempt_active
    np.testing.assert_allclose(agent._start_of_attempt, [0.1, 0.2], rtol=1e-6)
    assert agent._start_of_attempt.dtype == np.float32  # a float32 copy, whatever phi_bar returned
    a = agent._propose(top, np.zeros(2, np.float32), True)
    np.testing.assert_array_equal(a, [0.5, -0.5])
    np.testing.assert_array_equal(agent._propose(top, np.zeros(2, np.float32), True), [-1.0, 0.0])
    assert agent.reg_stats == {"active_choices": 3, "active_clipped": 2}
    # greedy, below the top, or no choice found: the actor's action, and the attempt is the policy's
    monkeypatch.setattr(agent, "_active_choice", lambda: None)
    agent._propose(top, np.zeros(2, np.float32), True)
    assert agent._attempt_active is False
    agent._attempt_active = True
    a = agent._propose(low, np.zeros(2, np.float32), True)
    assert a.shape == (2,) and agent._attempt_active  # level 0 leaves the top level's attempt alone
    assert agent.reg_stats == {"active_choices": 3, "active_clipped": 2}


def test_propose_makes_no_active_choice_when_greedy_before_phi_or_with_an_empty_store(monkeypatch):
    agent, env = _agent()
    env.close()
    agent._state, agent._sub = np.zeros(4, np.float32), np.zeros(2, np.float32)
    monkeypatch.setattr(agent, "p_active", lambda: 1.0)

    def forbidden():
        raise AssertionError("an active choice was made")

    monkeypatch.setattr(agent, "_active_choice", forbidden)
    top = agent.levels[1]
    agent.rep.updates, agent._store_n = 1, 5
    agent._propose(top, np.zeros(2, np.float32), False)  # greedy
    agent.rep.updates = 0
    agent._propose(top, np.zeros(2, np.float32), True)  # phi not learned yet
    agent.rep.updates, agent._store_n = 1, 0
    agent._propose(top, np.zeros(2, np.float32), True)  # nothing stored
    agent._store_n, agent.hr.active = 5, False
    agent._propose(top, np.zeros(2, np.float32), True)  # switched off
    monkeypatch.setattr(agent, "p_active", lambda: 0.0)
    agent.hr.active = True
    agent._propose(top, np.zeros(2, np.float32), True)  # the draw says no


def test_active_choice_passes_scaled_terms_and_returns_the_offset_over_rho(monkeypatch):
    from hrl_edu import rchac

    agent, env = _agent(candidates=3, latent_scale=10.0, radius=7.0)
    env.close()
    _linear(agent, (1.0, 1.0))
    agent._store_n, agent._sub, agent.offset_scale = 5, np.array([0.5, 0.5]), 0.5
    agent._store_s[:5, 0] = np.arange(5)
    monkeypatch.setattr(agent, "novelty_of", lambda z: z[:, 0] * 0.1 + 0.05)  # below 1: scaled up to a max of 1
    monkeypatch.setattr(agent.potential, "value", lambda z: np.zeros(len(z)))
    seen = {}

    def choose(z_now, cand, nov, pot, radius, weight, push):
        seen.update(z_now=z_now, cand=cand, nov=nov, pot=pot, radius=radius, weight=weight, push=push)
        return np.array([10.0, 20.0])

    monkeypatch.setattr(rchac.reg, "choose_subgoal", choose)
    np.testing.assert_allclose(agent._active_choice(), [1.0, 3.0])  # ((1, 2) - (0.5, 0.5)) / 0.5
    assert len(seen["cand"]) == 3  # `candidates` of the 5 stored states
    np.testing.assert_allclose(seen["z_now"], [5.0, 5.0])
    nov = seen["cand"][:, 0] * 0.1 + 0.05
    np.testing.assert_allclose(seen["nov"], nov / nov.max())
    np.testing.assert_array_equal(seen["pot"], [0.0, 0.0, 0.0])  # all zero: left as they are
    assert (seen["radius"], seen["weight"], seen["push"]) == (7.0, agent.hr.potential_weight, agent.hr.push)
    agent.hr.relative_subgoals = False
    np.testing.assert_allclose(agent._active_choice(), [1.0, 2.0])  # the absolute point in phi_bar
    agent._store_n = 1  # one stored state: it is the candidate
    agent._active_choice()
    np.testing.assert_array_equal(seen["cand"], [[0.0, 0.0]])
    monkeypatch.setattr(rchac.reg, "choose_subgoal", lambda *a: None)
    assert agent._active_choice() is None


# ------------------------------------------------------------------------- the critic's ranking values
class _TopActor:
    """A tuple (action, log-probability), as a stochastic actor returns: a = 2 s_:2 + g."""

    def __call__(self, s, g):
        return 2 * s[:, :2] + g, torch.full((len(s),), -7.0)


class _TopCritic:
    """A tuple of twin values in the critic's signature; the first weighs each input differently, so a call with two
    inputs swapped gives another value."""

    def __call__(self, obs, action, goal):
        q = obs.sum(1) + 2 * action.sum(1) + 3 * goal.sum(1)
        return q, q - 100


def test_top_values_read_the_top_levels_first_action_and_first_value_in_chunks():
    from hrl_edu import train

    env = train.make_env("PointFourRooms-v0")
    sections = train._algo("hac-reg").defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(), {"levels": "3", "time_scales": "4,4,4", "ddpg.hidden": "8"})
    agent = train._algo("hac-reg").build(env, sections, 0)
    env.close()
    agent.levels[-1].learner.actor, agent.levels[-1].learner.critic = _TopActor(), _TopCritic()
    rng = np.random.default_rng(0)
    states = rng.normal(size=(8200, 4)).astype(np.float32)  # more than one chunk of 8192
    goals = rng.normal(size=(8200, 2)).astype(np.float32)
    q = agent.top_values(states, goals)
    # s.sum + 2 a.sum + 3 g.sum with a = 2 s_:2 + g
    expected = states.sum(1) + 2 * (2 * states[:, :2] + goals).sum(1) + 3 * goals.sum(1)
    assert q.shape == (8200,)
    np.testing.assert_allclose(q, expected, rtol=1e-5, atol=1e-5)
    assert agent.top_values(np.zeros((0, 4), np.float32), np.zeros((0, 2), np.float32)).shape == (0,)


# ------------------------------------------------------------------------- RCHAC's parts
def _rchac(seed=0, hidden=(16,), **kw):
    from hrl_edu import hac, rchac, train
    from hrl_edu.curiosity import CuriosityConfig
    from hrl_edu.ddpg import DDPGConfig
    from hrl_edu.regularisation import RegularisationConfig

    env = train.make_env("PointFourRooms-v0")
    args = (env, hac.HACConfig(levels=2, time_scales=(5, 5)), DDPGConfig(hidden=(8,)), RegularisationConfig(),
            rchac.HACRegConfig(ranking="critic"), CuriosityConfig(hidden=hidden))
    return (rchac.RCHAC(*args, seed=seed, **kw) if seed is not None else rchac.RCHAC(*args, **kw)), args


def test_rchac_builds_on_its_configs_and_seed_and_attaches_curiosity_after_the_recomputation():
    from hrl_edu import rchac

    agent, args = _rchac(seed=3, hidden=(12,))
    args[0].close()
    assert agent.curiosity_config is args[5]
    assert agent.levels[0].learner.actor.net[0].out_features == 8  # the learner config given, not a default
    assert [c.model.net[0].out_features for c in agent.curiosity] == [12, 12]
    assert agent.batch_hooks[-2] == agent._recompute_hook and len(agent.batch_hooks) >= 2
    s = np.random.default_rng(0).normal(size=(3, 4)).astype(np.float32)
    plain = rchac.HACReg(*args[:5], seed=3)
    np.testing.assert_array_equal(agent.rep(s), plain.rep(s))  # phi seeded as hac-reg's with the same seed
    other, _ = _rchac(seed=0, hidden=(12,))
    # the forward models are seeded by the agent's seed
    assert not torch.equal(agent.curiosity[0].model.net[0].weight, other.curiosity[0].model.net[0].weight)
    default, _ = _rchac(seed=None, hidden=(12,))
    np.testing.assert_array_equal(default.rep(s), other.rep(s))  # the default seed is 0
    assert torch.equal(default.curiosity[0].model.net[0].weight, other.curiosity[0].model.net[0].weight)


def test_rchac_refuses_a_checkpoint_with_another_number_of_forward_models():
    agent, args = _rchac()
    args[0].close()
    state = agent.state_dict()
    state["curiosity"] = state["curiosity"][:1]
    with pytest.raises(ValueError, match="zip"):
        agent.load_state_dict(state)


def test_a_tested_subgoal_is_pursued_greedily_by_level_zero(monkeypatch):
    agent, env = _agent(active=False)
    agent.config.subgoal_test_prob = 1.0  # every subgoal tested
    seen = []
    real = agent._propose

    def spy(lvl, goal, explore):
        seen.append((lvl.index, explore))
        return real(lvl, goal, explore)

    monkeypatch.setattr(agent, "_propose", spy)
    agent.run_episode(env, train=True, seed=0)
    env.close()
    assert {e for i, e in seen if i == 0} == {False} and {e for i, e in seen if i == 1} == {True}


def test_the_store_keeps_the_task_goal_and_one_row_per_step_with_three_levels():
    from hrl_edu import train

    env = train.make_env("PointFourRooms-v0")
    sections = train._algo("hac-reg").defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(), {"levels": "3", "time_scales": "3,3,3", "ddpg.hidden": "8",
                                                          "learning_starts_episodes": "5"})
    agent = train._algo("hac-reg").build(env, sections, 0)
    agent.rep.config.first_update = 10**6
    goal = env.reset(seed=0)[0]["desired_goal"]
    steps = agent.run_episode(env, train=True, seed=0)["steps"]
    env.close()
    assert agent._store_n == agent._store_pos == steps
    np.testing.assert_array_equal(agent._store_g[:steps], np.tile(np.float32(goal), (steps, 1)))


def test_run_episode_passes_on_step_and_update_through_and_updates_by_default():
    agent, env = _agent(active=False)
    agent.config.learning_starts_episodes = 0
    calls = []
    steps = agent.run_episode(env, train=True, seed=0, on_step=calls.append, update=False)["steps"]
    assert len(calls) == steps + 1  # before every step and once at the end
    assert agent.n_updates == 0
    agent.run_episode(env, train=True, seed=1)
    assert agent.n_updates > 0  # update=True by default
    env.close()


# ------------------------------------------------------------------------- the episode's bookkeeping
def _scripted_episodes(monkeypatch, splits=(), successes=(), states=()):
    """HAC's episode replaced by a script: each call stores the next entry of ``states`` (a list of states, as
    _step_env would), leaves the next split of hit tallies and reports the next success; phi never updates."""
    from hrl_edu import hac

    splits, successes, states = iter(splits), iter(successes), iter(states)

    def episode(self, env, train, seed=None, on_step=None, *, update=True):
        played = next(states, [])
        for s in played:
            p = self._store_pos
            self._store_s[p] = s
            self._store_pos = (p + 1) % self.hr.store_size
            self._store_n = min(self._store_n + 1, self.hr.store_size)
        self._split = next(splits, {})
        if train:
            self.train_episodes += 1
        return {"steps": len(played), "is_success": next(successes, 0.0)}

    monkeypatch.setattr(hac.HAC, "run_episode", episode)


def test_evaluation_episodes_add_up_hits_attempts_and_distances_per_kind(monkeypatch):
    agent, env = _agent()
    env.close()
    _scripted_episodes(monkeypatch, splits=[{"policy": [1.0, 3.0, 0.5]},
                                            {"policy": [2.0, 4.0, 1.5], "active": [0.0, 1.0, 2.0]}])
    agent.run_episode(None, train=False)
    agent.run_episode(None, train=False)
    assert agent._eval_split == {"policy": [3.0, 7.0, 2.0], "active": [0.0, 1.0, 2.0]}
    assert agent.train_episodes == 0 and not agent._recent  # evaluation leaves the training tallies alone


def test_a_training_episode_counts_the_novelty_of_the_states_it_stored_across_the_ring(monkeypatch):
    agent, env = _agent(store_size=4)
    env.close()
    agent.rep = _FakeRep(agent.rep.config, [])  # phi(s) = (s_0, s_1); cells of side 3
    a, b, c = ([x, 0.5, 0, 0] for x in (0.5, 4.0, 7.0))  # cells (0, 0), (1, 0), (2, 0)
    agent._store_s[2] = c  # an older state, in the slot before the episode's first
    agent._store_n, agent._store_pos = 3, 3
    _scripted_episodes(monkeypatch, states=[[a, b]])  # stored in slots 3 and 0
    agent.run_episode(None, train=True)
    np.testing.assert_array_equal(agent.novelty.count(np.array([a, b, c])[:, :2]), [1, 1, 0])


@pytest.mark.parametrize("novelty, recomputed_at", [("future", [2, 4]), ("visits", [])])
def test_the_future_table_is_recomputed_every_future_every_training_episodes(monkeypatch, novelty, recomputed_at):
    agent, env = _agent(novelty=novelty, future_every=2)
    env.close()
    agent.rep = _FakeRep(agent.rep.config, [])
    _scripted_episodes(monkeypatch)
    seen = []
    agent.update_future_table = lambda: seen.append(agent.train_episodes)
    for _ in range(5):
        agent.run_episode(None, train=True)
    assert seen == recomputed_at


def test_a_training_episode_reports_p_active_of_the_recent_success_rate(monkeypatch):
    agent, env = _agent()
    env.close()
    agent.rep = _FakeRep(agent.rep.config, [])
    _scripted_episodes(monkeypatch, successes=[1.0, 0.0])
    agent.run_episode(None, train=True)
    stats = agent.run_episode(None, train=True)
    assert stats["p_active"] == pytest.approx(1 / (1 + math.exp(2 * 10 * 0.5 - 1)))  # rate 0.5: x = 5


def test_phi_is_seeded_by_the_agents_seed_plus_2000_and_the_default_seed_is_0():
    # phi draws from its own stream, apart from the learners' (seeded by the agent's seed itself)
    from hrl_edu import rchac
    from hrl_edu.regularisation import Representation

    _, args = _rchac()
    args[0].close()
    reg_config = args[3]
    s = np.random.default_rng(0).normal(size=(3, 4)).astype(np.float32)
    for seed in (0, 3):
        agent = rchac.HACReg(*args[:5], seed=seed)
        np.testing.assert_array_equal(agent.rep(s), Representation(4, reg_config, seed=seed + 2000)(s))
    default = rchac.HACReg(*args[:5])
    np.testing.assert_array_equal(default.rep(s), Representation(4, reg_config, seed=2000)(s))


def test_the_agents_seed_fixes_the_learners_and_the_active_choices_stream():
    from hrl_edu import rchac

    _, args = _rchac()
    args[0].close()
    a, b, c = (rchac.HACReg(*args[:5], seed=s) for s in (3, 3, 0))
    w = [x.levels[0].learner.actor.net[0].weight for x in (a, b, c)]
    assert torch.equal(w[0], w[1]) and not torch.equal(w[0], w[2])
    # the active choices draw from a stream of their own, (seed, 2001)
    np.testing.assert_array_equal(a.act_rng.random(3), np.random.default_rng([3, 2001]).random(3))


def test_p_active_reads_only_the_last_success_window_episodes(monkeypatch):
    agent, env = _agent(success_window=2)
    env.close()
    agent.rep = _FakeRep(agent.rep.config, [])
    _scripted_episodes(monkeypatch, successes=[1.0, 1.0, 0.0])
    for _ in range(3):
        stats = agent.run_episode(None, train=True)
    assert list(agent._recent) == [1.0, 0.0]
    assert stats["p_active"] == pytest.approx(1 / (1 + math.exp(2 * 10 * 0.5 - 1)))  # rate 1/2, not 2/3


def test_the_top_levels_decision_states_kept_are_the_last_store_size_ones():
    agent, env = _agent(store_size=2)
    env.close()
    agent._training = True
    for t in range(3):
        agent._state, agent.train_episodes = np.full(4, float(t)), t
        agent._lower_goal(1, np.zeros(2), np.zeros(2, np.float32))
    assert [e for e, _ in agent._boundary] == [1, 2]


def test_a_fresh_agent_resumes_with_an_empty_future_table_and_no_decision_states():
    agent, env = _agent()
    env.close()
    state = agent.resume_state()
    assert state["future_table"] == {} and state["boundary"] == []


def test_margin_offsets_set_rho_at_construction_when_it_is_not_one():
    agent, env = _agent(offsets="margin", latent_scale=4.0, reach_multiple=3.0, subgoal_bound=0.5)
    env.close()
    # R = sqrt(1) / 4 (the default margin 1); rho = m R / b = 3 * 0.25 / 0.5, not the box's 1
    assert agent.offset_scale == pytest.approx(1.5)
