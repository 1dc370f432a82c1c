"""HESS's choices in hac-reg, each a named switch: a tiny deterministic input per switch, failing when it is flipped."""

import numpy as np
import pytest
import torch

from hrl_edu import rchac, train
from hrl_edu import regularisation as reg

SMALL = {"levels": "2", "time_scales": "10,10", "hac.batch_size": "64", "updates_per_episode": "5",
         "learning_starts_episodes": "1", "min_buffer_size": "10", "ddpg.hidden": "32,32",
         "regularisation.first_update": "1", "regularisation.interval": "1", "regularisation.steps_per_update": "20",
         "regularisation.c": "5"}


def _agent(**hr):
    env = train.make_env("PointFourRooms-v0")
    sections = train._algo("hac-reg").defaults(env, None)
    train.apply_overrides(sections, train.TrainConfig(), SMALL)
    for k, v in hr.items():
        setattr(sections["hac_reg"], k, v)
    return train._algo("hac-reg").build(env, sections, 0), env


def test_lambda_follows_hess_schedule():
    assert reg.stability_weight(500, 0.1) == pytest.approx(0.001)  # HESS: 0.001 up to episode 500
    assert reg.stability_weight(501, 0.1) == pytest.approx(0.1)  # then 0.1
    assert reg.stability_weight(3, 0.1, switch=0) == pytest.approx(0.1)  # switch 0: constant lambda
    assert reg.stability_weight(10, 0.0) == 0.0


def _two_rounds(**cfg):
    rng = np.random.default_rng(0)
    states = rng.normal(size=(60, 3)).astype(np.float32)
    eps = np.repeat(np.arange(3), 20)
    rep = reg.Representation(3, reg.RegularisationConfig(c=5, steps_per_update=5, batch_size=8, **cfg), seed=0)
    rep.update(states, eps, episode=10)
    return rep.update(states, eps, episode=20)


def test_the_second_round_uses_the_early_lambda_before_the_switch():
    out = _two_rounds()
    assert out["stable_weight"] == pytest.approx(0.001) and out["stability_loss"]
    assert _two_rounds(stable_switch=10)["stable_weight"] == pytest.approx(0.1)


def test_stable_coeff_zero_switches_the_term_off_and_drift_is_how_far_phi_moved():
    rng = np.random.default_rng(0)
    states = rng.normal(size=(60, 3)).astype(np.float32)
    eps = np.repeat(np.arange(3), 20)
    rep = reg.Representation(3, reg.RegularisationConfig(c=5, steps_per_update=5, batch_size=8, stable_coeff=0.0), seed=0)
    rep.update(states, eps, episode=10)
    with torch.no_grad():
        z_before = rep.phi(torch.as_tensor(states)).numpy()
    out = rep.update(states, eps, episode=20)
    assert out["stability_loss"] == [] and out["stable_weight"] == 0.0
    with torch.no_grad():
        z_after = rep.phi(torch.as_tensor(states)).numpy()
    # drift: the mean Euclidean distance each state's latent moved over the round
    assert out["drift"] == pytest.approx(np.sqrt(((z_after - z_before) ** 2).sum(-1)).mean(), rel=1e-5)
    assert out["drift"] > 0


def test_stability_term_averages_over_latent_dimensions():
    z, z_old = torch.ones(4, 2), torch.zeros(4, 2)
    assert float(reg.stability_loss(z, z_old, 1.0)) == pytest.approx(1.0)  # HESS: mean over d
    assert float(reg.stability_loss(z, z_old, 1.0, "sum")) == pytest.approx(2.0)
    assert reg.RegularisationConfig().stable_reduce == "mean"


def test_future_counts_give_each_cell_the_mean_count_of_what_follows():
    counts = reg.LatentCounts(cell=1.0)
    counts.add(np.array([[0.5, 0.5], [1.5, 0.5], [1.5, 0.5]]))  # cell (0,0) once, cell (1,0) twice
    table = reg.cell_future_counts([np.array([[0.5, 0.5], [1.5, 0.5]])], counts, gamma=0.5)
    assert table == {(0, 0): pytest.approx(1 + 0.5 * 2), (1, 0): pytest.approx(2.0)}


def test_novelty_reads_the_future_table_unless_switched_to_visits():
    agent, _ = _agent()
    agent.novelty.add(np.array([[0.5, 0.5]]))
    agent.future_table = {(0, 0): 7.0}
    z = np.array([[0.5, 0.5], [10.0, 10.0]])
    np.testing.assert_allclose(agent.novelty_of(z), [7.0, 0.0])  # an unseen cell falls back to its visits
    visits, _ = _agent(novelty="visits")
    visits.novelty.add(np.array([[0.5, 0.5]]))
    visits.future_table = {(0, 0): 7.0}
    np.testing.assert_allclose(visits.novelty_of(z), [1.0, 0.0])


def test_future_table_is_built_along_decision_states_in_training():
    agent, env = _agent()
    for ep in range(2):
        agent.run_episode(env, train=True, seed=ep)
    assert agent._boundary and {e for e, _ in agent._boundary} == {0, 1}
    agent.update_future_table()
    assert agent.future_table and all(v >= 1.0 for v in agent.future_table.values())


def _attempt(agent, active, start, goal, end):
    agent._attempt_active, agent._attempt_goal, agent._sub = active, np.asarray(goal), np.asarray(end)
    agent._attempt_over(np.asarray(start))


def test_potential_keys_on_the_chosen_subgoal_for_active_choices_only():
    agent, _ = _agent()
    start, goal, end = [0.0, 0.0], [0.5, 0.5], [0.2, 0.1]  # phi_bar units; kappa = 10
    _attempt(agent, False, start, goal, end)
    assert not agent.potential.total  # the actor's own subgoal: not counted
    _attempt(agent, True, start, goal, end)
    miss = np.linalg.norm((np.array(end) - goal) * 10)
    assert dict(agent.potential.total) == {(1, 1): pytest.approx(miss)}  # the goal's cell (5, 5)/3
    old, _ = _agent(potential="start_all")
    _attempt(old, False, start, goal, end)
    assert dict(old.potential.total) == {(0, 0): pytest.approx(miss)}


def test_the_hindsight_getter_changes_nothing():
    agent, env = _agent()
    agent.run_episode(env, train=True, seed=0)
    before = dict(agent.potential.total)
    agent._attempt_goal, agent._sub = np.array([0.3, 0.3], np.float32), np.array([0.1, 0.2], np.float32)
    for _ in range(3):
        agent._achieved_action(1, np.zeros(2, np.float32))
    assert dict(agent.potential.total) == before


def test_the_default_search_radius_keeps_active_choices_inside_the_action_box():
    agent, _ = _agent()
    b, kappa, push = agent.hr.subgoal_bound, agent.hr.latent_scale, agent.hr.push
    assert agent.search_radius() == pytest.approx(b * kappa - push)
    z_now = np.zeros(2)
    far = np.array([[7.0, 0.0]])  # raw latent: outside radius 5
    assert reg.choose_subgoal(z_now, far, [0.0], [0.0], agent.search_radius(), delta=push) is None
    near = np.array([[4.0, 3.0]])  # |.| = 5 - a hair: chosen, pushed to length 10 = b * kappa
    z = reg.choose_subgoal(z_now, near * 0.999, [0.0], [0.0], agent.search_radius(), delta=push)
    assert np.abs(z / kappa).max() <= b
    hess, _ = _agent(radius=20.0)  # HESS's radius with our box: the far candidate is chosen, then clipped
    z = reg.choose_subgoal(z_now, far, [0.0], [0.0], hess.search_radius(), delta=push)
    assert np.abs(z / kappa).max() > b


def test_the_algorithm_table_is_read_only_and_names_each_module_spec():
    assert train.ALGORITHMS["hac-reg"] is rchac.ALGORITHM_SPECS["hac-reg"]
    with pytest.raises(TypeError):
        train.ALGORITHMS["hac-reg"] = train.AlgoSpec(rchac.ALGORITHM_SPECS["hac-reg"].defaults, lambda *a: None)
    with pytest.raises(ValueError, match="unknown algorithm 'hac-rg'; allowed: .*hac-reg"):
        train.lookup("hac-rg")
    import pickle

    from hrl_edu.curiosity import CHAC

    assert pickle.loads(pickle.dumps(CHAC)) is CHAC
