"""hrl_edu.diagnostics' instruments on hand-made inputs: each share at its threshold, the input-scale numbers written
out, a level's instruments from a learner whose actor and critic are closed forms, and each reading line in full.

The mutation run of diagnostics is made against this file (see data/benchmarks/mutation.md). Expected values are
written out by hand.
"""

import math
import warnings

import numpy as np
import pytest
import torch
from messages import full

from hrl_edu import diagnostics as diag


# ------------------------------------------------------------------------- the shares
def test_saturation_is_strictly_beyond_the_threshold_and_nan_for_nothing():
    assert diag.SAT_THRESHOLD == 3.0
    assert diag.saturation(np.array([3.0, -3.0, 3.0001, -3.5])) == 0.5
    assert diag.saturation(np.array([[1.0, 2.0]]), threshold=1.0) == 0.5
    assert math.isnan(diag.saturation(np.zeros((0, 2))))
    assert diag.saturation(torch.tensor([[4.0]])) == 1.0  # a tensor reads as an array
    assert isinstance(diag.saturation([0.0]), float)


def test_saturation_compares_in_double_precision_and_is_silent_on_no_rows():
    # float32(3.1) = 3.09999990... lies above 3.0999999 in float64; in float32 the two are the same number
    assert diag.saturation(np.float32([3.1]), threshold=3.0999999) == 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an empty batch gives nan, not numpy's "mean of empty slice"
        assert math.isnan(diag.saturation(np.zeros(0)))


def test_logit_summary_counts_beyond_plus_or_minus_six_strictly():
    assert diag.LOGIT_THRESHOLD == 6.0
    out = diag.logit_summary([6.0, -6.0, 6.5, -9.0])
    assert out == {"logit_out6": 0.5, "logit_mean": -0.625}
    assert diag.logit_summary([1.0, 3.0], threshold=2.0) == {"logit_out6": 0.5, "logit_mean": 2.0}
    assert all(isinstance(v, float) for v in out.values())
    # the mean in double precision: float32 would lose the 1 beside 1e8
    assert diag.logit_summary(np.float32([1e8, 1.0, -1e8]))["logit_mean"] == pytest.approx(1 / 3)


def test_reward_zero_share_names_kinds_by_code_with_a_prefix_and_skips_absent_ones():
    assert diag.KIND_NAMES == ("ha", "hg", "test")
    out = diag.reward_zero_share([0.0, -1.0, -0.5, 0.0], [2, 2, 0, 2])
    assert out == {"r0_ha": 0.0, "r0_test": pytest.approx(2 / 3)}
    assert list(out) == ["r0_ha", "r0_test"]
    assert diag.reward_zero_share([0.0], [1], prefix="x") == {"x_hg": 1.0}
    assert diag.reward_zero_share([], []) == {}
    assert all(isinstance(v, float) for v in out.values())


def test_position_zero_share_uses_the_chosen_dimensions_and_their_thresholds_strictly():
    achieved = np.array([[0.5, 0.0, 9.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.0], [0.4, 0.19, 9.0]])
    goal = np.zeros((4, 3))
    thr = np.array([0.5, 0.2, 0.1])
    # dims (0, 1): row 0 is exactly at the threshold on dim 0 (not reached), row 1 on dim 1; rows 2 and 3 reached
    # (row 3 is not on dim 2, which is not chosen)
    out = diag.position_zero_share(achieved, goal, thr, [0, 1], np.array([1, 1, 1, 0]))
    assert out == {"r0pos_ha": 1.0, "r0pos_hg": pytest.approx(1 / 3)}
    # dim 2 alone: rows 1 and 2 reached
    assert diag.position_zero_share(achieved, goal, thr, (2,), np.zeros(4)) == {"r0pos_ha": 0.5}


# ------------------------------------------------------------------------- input scale
def test_input_scale_written_out():
    # RMS per input: 4 (> 3, big), 3 (not: the threshold is strict), 0 (constant), 1
    x = np.array([[4.0, 3.0, 0.0, 1.0], [-4.0, -3.0, 0.0, -1.0]])
    out = diag.input_scale(x)
    assert out == {"in_big": 0.25, "in_big_energy": pytest.approx(16 / 26), "in_rms_max": 4.0,
                   "in_rms_max_dim": 0.0, "in_const": 0.25}
    assert all(type(v) is float for v in out.values())
    assert diag.input_scale(x, threshold=2.0)["in_big"] == 0.5
    assert diag.input_scale(x[:, 1:])["in_rms_max_dim"] == 0.0  # the first of the largest
    assert diag.input_scale(-x[:, ::-1])["in_rms_max_dim"] == 3.0


def test_input_scale_of_zeros_has_no_energy_and_constant_means_within_relative_tolerance():
    out = diag.input_scale(np.zeros((3, 2)))
    assert out["in_big_energy"] == 0.0 and out["in_const"] == 1.0 and out["in_big"] == 0.0
    # a spread of 1e-13 on a value of 1e3 is constant (tolerance 1e-12 * (1 + 1e3)); a spread of 1e-6 is not
    x = np.array([[1e3, 5.0], [1e3 + 1e-13 * 1e3, 5.0 + 1e-6]])
    assert diag.input_scale(x)["in_const"] == 0.5
    # big inputs carry all the energy when they are all there is
    assert diag.input_scale(np.full((2, 2), 5.0))["in_big_energy"] == 1.0
    # a spread exactly at the tolerance is constant: c = 1e-12 * (1 + c) in floating point
    c = 1.000000000001e-12
    assert diag.input_scale(np.array([[0.0], [c]]))["in_const"] == 1.0
    # 1.5e-12 exceeds 1e-12 * (1 + 1.5e-12): not constant
    assert diag.input_scale(np.array([[0.0], [1.5e-12]]))["in_const"] == 0.0
    # each input's tolerance follows its own magnitude: 1e-9 beside a constant 1e6 is still a spread
    assert diag.input_scale(np.array([[1e6, 0.0], [1e6, 1e-9]]))["in_const"] == 0.5


def test_input_scale_energy_share_when_the_total_is_below_one_and_in_double_precision():
    # RMS 0.5 and 0.1, threshold 0.2: the big input carries 0.25 / 0.26 of a total below 1
    out = diag.input_scale(np.array([[0.5, 0.1], [-0.5, 0.1]]), threshold=0.2)
    assert out["in_big"] == 0.5 and out["in_big_energy"] == pytest.approx(0.25 / 0.26)
    # float32 inputs, float64 arithmetic: sqrt((9 + 16) / 2) exactly as a double
    assert diag.input_scale(np.float32([[3.0], [4.0]]))["in_rms_max"] == math.sqrt(12.5)


@pytest.mark.parametrize("x", [np.zeros(5), np.zeros((0, 3)), np.zeros((2, 2, 2))])
def test_input_scale_needs_a_two_dimensional_batch_with_rows(x):
    msg = f"input_scale needs a (batch, inputs) array with rows; got shape {x.shape}"
    with pytest.raises(ValueError, match=full(msg)):
        diag.input_scale(x)


# ------------------------------------------------------------------------- a level's instruments
class _Actor:
    """u = obs[:, :2] + goal[:, :1]; the box [-1, 1] x [0, 4]. Takes float32 tensors, as the networks do."""

    half_range, mid = torch.tensor([1.0, 2.0]), torch.tensor([0.0, 2.0])

    def __init__(self, gaussian=False):
        self.gaussian = gaussian

    def preactivation(self, obs, goal):
        assert obs.dtype == goal.dtype == torch.float32
        u = obs[:, :2] + goal[:, :1]
        return (u, torch.full_like(u, -1.0)) if self.gaussian else u

    def squash(self, u):
        return torch.tanh(u) * self.half_range + self.mid


class _Critic:
    """Q(s, a, g) = a_0 + 2 a_1 + g_0 + s_2; with a bound, the logit is 10 * Q. Takes float32 tensors."""

    def __init__(self, q_bound=None):
        self.q_bound = q_bound

    def __call__(self, obs, a, goal):
        assert obs.dtype == a.dtype == goal.dtype == torch.float32
        return (a[:, 0] + 2 * a[:, 1] + goal[:, 0] + obs[:, 2]).unsqueeze(-1)

    def logit(self, obs, a, goal):
        return 10 * self(obs, a, goal)


class _DDPG:
    def __init__(self, q_bound=None, norm=None):
        self.actor, self.critic, self.norm = _Actor(), _Critic(q_bound), norm
        self.low, self.high = np.array([-1.0, 0.0]), np.array([1.0, 4.0])


class _SAC(_DDPG):
    def __init__(self):
        super().__init__()
        self.actor, self.q1 = _Actor(gaussian=True), _Critic()
        self.critic = None  # SAC's instruments read q1


def _batch():
    obs = np.array([[0.0, 0.0, 1.0], [5.0, -5.0, 1.0]], np.float64)
    return {"obs": obs, "goal": np.array([[1.0], [-1.0]]), "reward": np.array([0.0, -1.0]), "kind": np.array([1, 1])}


def _by_hand(batch, rng_seed):
    u = batch["obs"][:, :2] + batch["goal"][:, :1]
    pi = np.tanh(u) * [1.0, 2.0] + [0.0, 2.0]
    q = lambda a: a[:, 0] + 2 * a[:, 1] + batch["goal"][:, 0] + batch["obs"][:, 2]  # noqa: E731
    uniform = np.random.default_rng(rng_seed).uniform([-1.0, 0.0], [1.0, 4.0], size=(2, 2)).astype(np.float32)
    return pi, q(pi), q(uniform.astype(np.float64))


@pytest.mark.parametrize("learner", [_DDPG(), _SAC()], ids=["ddpg", "sac"])
def test_level_instruments_of_closed_form_nets(learner):
    batch = _batch()
    out = diag.level_instruments(learner, batch, np.random.default_rng(3))
    _, q_pi, q_rand = _by_hand(batch, 3)
    assert out["sat"] == 0.5  # u = (1, 1) and (4, -6)
    assert out["q_pi"] == pytest.approx(q_pi.mean(), rel=1e-6)
    assert out["q_sens"] == pytest.approx((q_pi - q_rand).mean(), rel=1e-5)
    assert "logit_out6" not in out
    assert out["r0_hg"] == 0.5 and "r0_ha" not in out
    # the first layer's inputs [obs, goal]: RMS 5/sqrt(2) (big), 5/sqrt(2), 1 (constant), 1
    assert out["in_big"] == 0.5 and out["in_const"] == 0.25
    assert out["in_rms_max"] == pytest.approx(5 / math.sqrt(2))


def test_level_instruments_add_logits_with_a_bound_positions_when_given_and_nothing_without_kinds():
    batch = _batch()
    out = diag.level_instruments(_DDPG(q_bound=5.0), batch, np.random.default_rng(0),
                                 position=(np.array([[0.5], [0.0]]), np.array([0.6]), [0]))
    _, q_pi, _ = _by_hand(batch, 0)
    assert out["logit_out6"] == float(np.mean(np.abs(10 * q_pi) > 6))
    assert out["logit_mean"] == pytest.approx(10 * q_pi.mean(), rel=1e-5)
    # achieved (0.5, 0.0) against goals (1, -1) on dim 0 with threshold 0.6: row 0 reached
    assert out["r0pos_hg"] == 0.5
    no_kind = {k: v for k, v in batch.items() if k != "kind"}
    out = diag.level_instruments(_DDPG(), no_kind, np.random.default_rng(0), position=(None, None, None))
    assert not any(k.startswith("r0") for k in out)


def test_level_instruments_of_a_learner_without_a_normaliser_attribute():
    learner = _DDPG()
    del learner.norm  # a learner may have no normaliser at all
    out = diag.level_instruments(learner, _batch(), np.random.default_rng(0))
    assert out["in_rms_max"] == pytest.approx(5 / math.sqrt(2))


def test_level_instruments_see_the_inputs_through_the_learners_normaliser():
    def halve(obs, goal):
        return obs / 10, goal / 10

    out = diag.level_instruments(_DDPG(norm=halve), _batch(), np.random.default_rng(0))
    assert out["in_big"] == 0.0 and out["in_rms_max"] == pytest.approx(0.5 / math.sqrt(2))


# ------------------------------------------------------------------------- reading a row
def test_levels_are_the_numbers_of_the_l_keys():
    row = {"l0_sat": 1, "l2_q_sens": 1, "l10_x": 1, "lx_y": 1, "loss": 1, "eval_success_rate": 1, "l1_": 1}
    assert diag._levels(row) == [0, 1, 2, 10]


def test_readings_write_each_symptom_in_full():
    row = {"l0_sat": 0.81, "l0_q_sens": -0.049, "l0_logit_out6": 0.51, "l0_r0_hg": 0.91, "l0_in_big": 0.25,
           "l0_in_big_energy": 0.51, "l0_in_rms_max": 7.31, "l0_in_rms_max_dim": 3.0, "l1_subgoal_success": 0.09,
           "eval_success_rate": 0.0}
    assert diag.readings(row) == [
        "level 0: saturated: 81% of actions at the bound; its critic ignores the action (Q(pi) - Q(random) = -0.049); "
        "51% of its critic's logits beyond +-6 (flat sigmoid, dQ/da ~ 0); inputs out of scale: 25% of its inputs "
        "have RMS above 3 (largest 7.3, input 3) and carry 51% of what its first layer sees; normalise them "
        "(ddpg.normalise_inputs=true); hindsight goals trivial: 91% already reached; reaches 9% of level 1's subgoals",
        "level 1: no symptom ()"]


def test_readings_at_the_thresholds_are_no_symptoms():
    row = {"l0_sat": 0.8, "l0_q_sens": 0.05, "l0_logit_out6": 0.5, "l0_r0_hg": 0.9, "l0_in_big_energy": 0.5,
           "l0_in_big": 0.5, "l0_in_rms_max": 4.0, "l1_subgoal_success": 0.1, "eval_success_rate": 0.49}
    assert diag.readings(row) == ["level 0: no symptom (sat 0.80, q_sens 0.05, logit_out6 0.50, r0_hg 0.90)",
                                  "level 1: no symptom ()"]
    assert diag.readings({"l0_q_sens": -0.05})[0] == "level 0: no symptom (q_sens -0.05)"


def test_readings_skip_missing_and_nan_values_and_the_optional_parts():
    row = {"l0_sat": float("nan"), "l0_q_sens": 0.0, "l0_r0_hg": 0.95, "l0_r0pos_hg": 0.5, "l0_in_big": 0.5,
           "l0_in_big_energy": 0.9, "l0_in_rms_max": 4.0, "l1_subgoal_success": float("nan"),
           "eval_success_rate": float("nan")}
    assert diag.readings(row) == [
        "level 0: its critic ignores the action (Q(pi) - Q(random) = +0.000); inputs out of scale: 50% of its "
        "inputs have RMS above 3 (largest 4.0) and carry 90% of what its first layer sees; normalise them "
        "(ddpg.normalise_inputs=true); hindsight goals trivial: 95% already reached; 50% in position alone",
        "level 1: no symptom ()"]


def test_readings_say_works_from_half_competence_whatever_the_instruments():
    row = {"l0_sat": 0.99, "l0_q_sens": 0.2, "l0_r0_hg": 0.5, "l1_subgoal_success": 0.5, "l1_sat": 0.9,
           "l1_logit_out6": 0.1, "eval_success_rate": 0.5}
    assert diag.readings(row) == ["level 0: works (50% of level 1's subgoals; sat 0.99, q_sens 0.20, r0_hg 0.50)",
                                  "level 1: works (50% greedy success; sat 0.90, logit_out6 0.10)"]
    assert diag.readings({}) == []


def test_readings_judge_each_level_below_the_top_by_the_subgoals_of_the_level_above():
    # three levels; each rate differs, so a level read against another's rate shows in its line
    row = {"l0_sat": 0.2, "l1_q_sens": 0.3, "l1_subgoal_success": 0.6, "l2_subgoal_success": 0.7, "l2_sat": 0.1,
           "eval_success_rate": 0.8}
    assert diag.readings(row) == ["level 0: works (60% of level 1's subgoals; sat 0.20)",
                                  "level 1: works (70% of level 2's subgoals; q_sens 0.30)",
                                  "level 2: works (80% greedy success; sat 0.10)"]
    row["eval_success_rate"] = 0.2  # the top fails; the levels below still work
    assert diag.readings(row)[:2] == ["level 0: works (60% of level 1's subgoals; sat 0.20)",
                                      "level 1: works (70% of level 2's subgoals; q_sens 0.30)"]
