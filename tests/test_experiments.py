"""hrl_edu.experiments: the protocol's statistics, the verdict rule, specs and runs read from disk, the README."""

import csv
import math

import numpy as np
import pytest

from hrl_edu import cli, experiments, report

# -------------------------------------------------------------------------------------------------
# The statistics
# -------------------------------------------------------------------------------------------------


def test_sustained_is_the_mean_of_the_last_evaluations():
    assert experiments.sustained([0.0, 0.2, 0.4, 1.0, 0.8, 0.6], last=3) == pytest.approx(0.8)
    assert experiments.sustained([0.0, 1.0, 0.5], last=1) == 0.5
    assert experiments.sustained([0.3, 0.5], last=3) == pytest.approx(0.4)   # fewer evaluations: all of them
    assert math.isnan(experiments.sustained([], last=3))
    with pytest.raises(ValueError, match="last must be >= 1"):
        experiments.sustained([1.0], last=0)


def test_holm_matches_a_hand_computed_family():
    # sorted 0.01, 0.03, 0.04: 3 x 0.01 = 0.03; 2 x 0.03 = 0.06; 1 x 0.04 = 0.04 -> raised to the running max 0.06
    np.testing.assert_allclose(experiments.holm([0.01, 0.04, 0.03]), [0.03, 0.06, 0.06])
    # capped at 1, and NaN entries are no tests (m = 2 here)
    np.testing.assert_allclose(experiments.holm([0.6, np.nan, 0.02]), [0.6, np.nan, 0.04])
    np.testing.assert_allclose(experiments.holm([0.9, 0.8]), [1.0, 1.0])


def _t_two_sided_p(t: float, df: float, n: int = 20_000) -> float:
    """Reference: 2 (1/2 - integral_0^|t| of Student's t density), by Simpson's rule (no incomplete beta)."""
    t = abs(t)
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)
    x = np.linspace(0.0, t, n + 1)
    f = c * (1 + x**2 / df) ** (-(df + 1) / 2)
    integral = (t / n) / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())
    return 2 * (0.5 - integral)


def test_welch_p_matches_an_independent_reference():
    a = [27.5, 21.0, 19.0, 23.6, 17.0, 17.9, 16.9, 20.1, 21.9, 22.6, 23.1, 19.6, 19.0, 21.7, 21.4]
    b = [27.1, 22.0, 20.8, 23.4, 23.4, 23.5, 25.8, 22.0, 24.8, 20.2, 21.9, 22.1, 22.9, 20.5, 24.4]
    va, vb = np.var(a, ddof=1) / len(a), np.var(b, ddof=1) / len(b)
    t = (np.mean(a) - np.mean(b)) / math.sqrt(va + vb)
    nu = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    assert t == pytest.approx(-2.46, abs=0.01) and nu == pytest.approx(24.9, abs=0.1)   # Welch's t and df by hand
    assert experiments.welch_p(a, b) == pytest.approx(_t_two_sided_p(t, nu), abs=1e-6)
    assert experiments.welch_p(a, b) == pytest.approx(0.021, abs=1e-3)                   # the textbook p
    assert experiments.welch_p(a, b) == pytest.approx(experiments.welch_p(b, a))


def test_welch_p_at_a_tabled_critical_value():
    # two groups of 6 with equal spread: df = 10; the tabled two-sided 5% point of t with 10 df is 2.228
    base = np.array([-2.5, -1.5, -0.5, 0.5, 1.5, 2.5])
    sd = base.std(ddof=1)
    shift = 2.228 * math.sqrt(2 * sd**2 / 6)
    assert experiments.welch_p(base + shift, base) == pytest.approx(0.05, abs=5e-4)
    assert math.isnan(experiments.welch_p([1.0], [1.0, 2.0]))          # one value: no test
    assert experiments.welch_p([1.0, 1.0], [1.0, 1.0]) == 1.0          # constant and equal
    assert experiments.welch_p([2.0, 2.0], [1.0, 1.0]) == 0.0          # constant and different


def test_family_verdicts_holm_and_the_five_seed_rule():
    rng = np.random.default_rng(0)
    strong = (rng.normal(1.0, 0.1, 5), rng.normal(0.0, 0.1, 5))         # p far below 0.05 / 3
    few = (np.array([1.0, 1.1, 0.9]), np.array([0.0, 0.1, -0.1]))      # as clear, but 3 seeds
    weak = (np.array([0.30, 0.10, 0.25, 0.05, 0.20]), np.array([0.0, 0.1, 0.05, -0.05, 0.1]))
    null = (np.array([0.1, 0.3, 0.2, 0.0, 0.4]), np.array([0.2, 0.1, 0.3, 0.0, 0.35]))
    rows = experiments.family_verdicts([strong, few, weak, null])
    assert rows[0]["verdict"] == "better" and rows[0]["p_holm"] < 0.05
    assert rows[1]["verdict"] == "inconclusive" and rows[1]["p"] < 0.05          # fewer than 5 seeds
    assert rows[2]["p"] < 0.05 < rows[2]["p_holm"]         # significant alone, not once the null pair is tested too
    assert rows[2]["verdict"] == "inconclusive" and rows[2]["verdict_unadjusted"] == "better"
    assert rows[3]["verdict"] == "inconclusive" and rows[3]["p"] > 0.5
    np.testing.assert_allclose([r["p_holm"] for r in rows], experiments.holm([r["p"] for r in rows]))
    worse = experiments.family_verdicts([strong[::-1]])[0]
    assert worse["verdict"] == "worse" and worse["difference"] < 0
    assert experiments.family_verdicts([few], min_seeds=3)[0]["verdict"] == "better"


def test_a_test_without_data_counts_as_p_one_in_the_family():
    """Holm over the declared family: a pair still without runs is a test with p = 1, not a smaller family."""
    weak = (np.array([0.30, 0.10, 0.25, 0.05, 0.20]), np.array([0.0, 0.1, 0.05, -0.05, 0.1]))
    empty = (np.array([]), np.array([0.1, 0.2]))
    alone, = experiments.family_verdicts([weak])
    rows = experiments.family_verdicts([weak, empty, empty])
    assert math.isnan(rows[1]["p"]) and math.isnan(rows[1]["p_holm"]) and rows[1]["verdict"] == "inconclusive"
    assert rows[0]["p_holm"] == pytest.approx(min(1.0, 3 * alone["p"]))   # m = 3, as if both missing had p = 1
    assert alone["verdict"] == "better" and rows[0]["verdict"] == "inconclusive"
    # the missing tests arriving can only lower the adjusted p: a verdict given early stands
    done = experiments.family_verdicts([weak, weak, weak])
    assert done[0]["p_holm"] <= rows[0]["p_holm"]


# -------------------------------------------------------------------------------------------------
# A tiny experiment on disk
# -------------------------------------------------------------------------------------------------


def _run(folder, successes, step=1000, returns=None):
    folder.mkdir(parents=True)
    with (folder / "metrics.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["env_steps", "eval_success_rate", "eval_return", "wall_s"])
        for i, s in enumerate(successes):
            w.writerow([(i + 1) * step, s, returns[i] if returns else -10 * (1 - s), 1.0])


SPEC = """name: tiny
question: Does the new arm beat the old one?
sweeps:
  main: {runs: data/tiny, made_by: "hrl-edu sweep tiny.yaml --out data/tiny"}
arms:
  new: main/new
  old: main/old
protocol:
  metric: eval_success_rate
  budget: 4000
  seeds: 5
  last: 3
  target: {arm: new, score: 0.8, seeds: 5}
  comparisons:
    - [new, old]
"""


@pytest.fixture
def tiny(tmp_path, monkeypatch):
    """experiments/tiny: arm 'new' ends at 0.9 in 5 seeds plus a sixth seed cut short at 2k; arm 'old' at 0.1."""
    monkeypatch.setattr(experiments, "ROOT", tmp_path)
    monkeypatch.setattr(experiments, "EXPERIMENTS", tmp_path / "experiments")
    (tmp_path / "experiments" / "tiny").mkdir(parents=True)
    (tmp_path / "experiments" / "tiny" / "spec.yaml").write_text(SPEC)
    data = tmp_path / "data" / "tiny"
    for s in range(5):
        _run(data / f"new_s{s}", [0.0, 0.9, 0.9 - 0.01 * s, 0.9])
        _run(data / f"old_s{s}", [0.0, 0.1, 0.1 + 0.01 * s, 0.1])
    _run(data / "new_s5", [1.0, 1.0])   # cut short at 2000 < 4000, though at 1.0
    return tmp_path


def test_load_experiment_scores_runs_and_answers_the_family(tiny):
    exp = experiments.load_experiment("tiny")
    assert list(exp.arms) == ["new", "old"]
    assert [r.seed for r in exp.arms["new"]] == [0, 1, 2, 3, 4, 5]
    np.testing.assert_allclose(exp.scores["new"]["sustained"], [(1.8 + 0.9 - 0.01 * s) / 3 for s in range(5)])
    np.testing.assert_allclose(exp.scores["old"]["mean"], [(0.3 + 0.01 * s) / 4 for s in range(5)])
    row = exp.comparison("new", "old", "sustained")
    assert row["verdict"] == "better" and row["n_a"] == row["n_b"] == 5
    assert len(exp.comparisons) == 2   # one pair x two endpoints, Holm over both
    np.testing.assert_allclose([r["p_holm"] for r in exp.comparisons], experiments.holm([r["p"] for r in exp.comparisons]))


def test_a_run_cut_short_is_left_out_and_never_counted_for_a_target(tiny):
    exp = experiments.load_experiment("tiny")
    short = [r for r in exp.arms["new"] if r.seed == 5][0]
    assert not short.complete and short.last_step == 2000
    assert 5 not in exp.scores["new"]["seeds"].tolist()
    (target,) = exp.targets
    assert target["reached"] == 5 and target["n"] == 5 and target["runs"] == 6 and target["met"]
    # one finished seed falls below 0.8: 4 of 5 finished; the cut-short seed at 1.0 must not make it 5
    _run(tiny / "data" / "tiny" / "new_s9", [0.0, 0.1, 0.1, 0.1])
    (target,) = experiments.load_experiment("tiny").targets
    assert target["reached"] == 5 and target["n"] == 6 and target["met"]
    spec = tiny / "experiments" / "tiny" / "spec.yaml"
    spec.write_text(SPEC.replace("seeds: 5}", "seeds: 6}"))
    (target,) = experiments.load_experiment("tiny").targets
    assert target["reached"] == 5 and not target["met"]
    assert "1 cut short, not counted" in experiments.target_text(target)


def test_offset_shifts_every_score_and_no_difference(tiny):
    spec = tiny / "experiments" / "tiny" / "spec.yaml"
    base = experiments.load_experiment("tiny")
    spec.write_text(SPEC.replace("metric: eval_success_rate", "metric: eval_return\n  offset: 50")
                    .replace("  target: {arm: new, score: 0.8, seeds: 5}\n", ""))
    exp = experiments.load_experiment("tiny")
    np.testing.assert_allclose(exp.scores["new"]["mean"], [np.mean(-10 * (1 - np.array([0.0, 0.9, 0.9 - 0.01 * s, 0.9])))
                                                           + 50 for s in range(5)])
    assert exp.scores["old"]["sustained"].min() > 40
    for ep in experiments.ENDPOINTS:   # eval_return = -10 (1 - success): the differences scale by 10, p stays
        assert exp.comparison("new", "old", ep)["difference"] == pytest.approx(
            10 * base.comparison("new", "old", ep)["difference"])
        assert exp.comparison("new", "old", ep)["p"] == pytest.approx(base.comparison("new", "old", ep)["p"])
    assert "eval_return + 50" in experiments.format_compare(exp)


@pytest.mark.parametrize("change, key", [
    (("question:", "questoin:"), "questoin"),
    (("  budget: 4000", "  budget: -1"), "protocol.budget"),
    (("  last: 3", "  last: 0"), "protocol.last"),
    (("  seeds: 5\n  last", "  seeds: many\n  last"), "protocol.seeds"),
    (("    - [new, old]", "    - [new]"), "comparison"),
    (("    - [new, old]", "    - [new, older]"), "older"),
    (("  metric: eval_success_rate", "  metric: eval_succes"), "eval_succes"),
    (("  metric: eval_success_rate", "  metric: eval_success_rate\n  offset: fifty"), "protocol.offset"),
    (("  metric: eval_success_rate", "  metric: eval_success_rate\n  endpoint: final"), "endpoint"),
    (("score: 0.8", "score: 8"), "protocol.target.score"),
    (("  new: main/new", "  new: mian/new"), "mian/new"),
    (("runs: data/tiny, made_by", "runs: data/tiny, make_by"), "make_by"),
])
def test_a_bad_spec_names_the_key(tiny, change, key):
    spec = tiny / "experiments" / "tiny" / "spec.yaml"
    assert change[0] in SPEC
    spec.write_text(SPEC.replace(*change))
    with pytest.raises(experiments.ExperimentError, match=key):
        experiments.load_experiment("tiny")


def test_an_unknown_experiment_names_the_close_one(tiny):
    with pytest.raises(experiments.ExperimentError, match="did you mean 'tiny'"):
        experiments.load_experiment("tinny")


def test_report_compare_writes_the_readme(tiny, capsys):
    assert cli.main(["report", "--compare", "tiny"]) == 0
    out = capsys.readouterr().out
    assert "new - old" in out and "Holm over 2 tests" in out
    text = (tiny / "experiments" / "tiny" / "README.md").read_text()
    assert text.startswith("# tiny") and "| new - old | sustained |" in text and "**better**" in text
    assert "s5 at 2k" in text                              # the run cut short is listed ...
    assert "5 of 5 finished runs (1 cut short, not counted): met" in text   # ... and not counted
    assert "hrl-edu sweep tiny.yaml --out data/tiny" in text
    assert (tiny / "experiments" / "tiny" / "curves.png").stat().st_size > 0
    assert "new - old: sustained" in (tiny / "experiments" / "README.md").read_text()   # the index follows
    assert cli.main(["report", "--compare", "nothing_here"]) == 2


def test_the_shipped_experiments_load():
    """Every experiments/*/spec.yaml in the repository reads and scores its runs (no spec rots unnoticed)."""
    names = experiments.experiment_names()
    assert {"hsac_dcl_reach", "rchac"} <= set(names)
    for name in names:
        exp = experiments.load_experiment(name)
        assert exp.arms, name
    exp = experiments.load_experiment("hsac_dcl_reach")
    assert exp.protocol["offset"] == 50 and min(exp.scores["sac-her"]["mean"]) > 0
    assert report.MIN_SEEDS == exp.protocol["seeds"]


def test_a_warm_restarted_run_is_another_arm_but_an_exact_resume_counts(tiny):
    """A run continued with empty replay buffers is not the experiment its arm names: it is listed, not counted.
    A run continued from resume.pt under its own commit is the same run and counts; under another commit it does not."""
    import json

    run = tiny / "data" / "tiny" / "new_s0"
    cfg = {"commit": "abc1234", "resumes": [{"env_steps": 2000, "commit": "abc1234"}]}
    (run / "config.json").write_text(json.dumps(cfg))
    exp = experiments.load_experiment("tiny")
    assert 0 in exp.scores["new"]["seeds"].tolist() and exp.arms["new"][0].restarted == ""
    (run / "config.json").write_text(json.dumps({**cfg, "resumes": [{"env_steps": 2000, "commit": "def5678"}]}))
    exp = experiments.load_experiment("tiny")
    assert 0 not in exp.scores["new"]["seeds"].tolist() and "another commit" in exp.arms["new"][0].restarted
    (run / "config.json").write_text(json.dumps({"commit": "abc1234", "warm_restarts": [{"env_steps": 3000}]}))
    exp = experiments.load_experiment("tiny")
    assert 0 not in exp.scores["new"]["seeds"].tolist()
    assert exp.comparison("new", "old")["n_a"] == 4
    (target,) = exp.targets
    assert target["reached"] == 4 and not target["met"]
    assert "1 not trained in one piece" in experiments.target_text(target)
    assert "s0 warm-restarted at 3k" in "\n".join(experiments.arm_table(exp))
    # a warm restart after the budget (a run extended later) does not change what it measured at the budget
    (run / "config.json").write_text(json.dumps({"commit": "abc1234", "warm_restarts": [{"env_steps": 5000}]}))
    assert 0 in experiments.load_experiment("tiny").scores["new"]["seeds"].tolist()


def test_two_experiments_reading_each_others_runs_find_each_budget(tmp_path, monkeypatch):
    """'from' points both ways (a base arm shared by two experiments): each budget comes from the sweep that made
    the runs, and the lookup does not go round the loop."""
    monkeypatch.setattr(experiments, "ROOT", tmp_path)
    monkeypatch.setattr(experiments, "EXPERIMENTS", tmp_path / "experiments")
    for me, other, steps in (("one", "two", 4000), ("two", "one", 3000)):
        folder = tmp_path / "experiments" / me
        folder.mkdir(parents=True)
        (folder / f"{me}.yaml").write_text(f"name: {me}\nalgo: hac\nenv: PointReach-v0\nsteps: {steps}\nseeds: 5\n"
                                           f"configs:\n  - {{arm: {me}}}\n")
        (folder / "spec.yaml").write_text(
            f"name: {me}\nquestion: q\nsweeps:\n  own: {{spec: {me}.yaml, runs: data/{me}}}\n"
            f"  other: {{runs: data/{other}, from: {other}}}\narms:\n  {me}: own/{me}\n  {other}: other/{other}\n"
            f"protocol:\n  metric: eval_success_rate\n  seeds: 5\n  last: 3\n  comparisons:\n    - [{me}, {other}]\n")
        for s in range(5):
            _run(tmp_path / "data" / me / f"{me}_s{s}", [0.1, 0.5, 0.9, 0.9], step=steps // 4)
    exp = experiments.load_experiment("one")
    assert experiments._budgets(exp.spec, tmp_path / "experiments" / "one") == {"own": 4000, "other": 3000}
    assert len(exp.scores["two"]["sustained"]) == 5 and len(exp.scores["one"]["sustained"]) == 5


def test_plot_scores_draws_each_finished_seed_and_greys_an_arm_short_of_seeds(tiny):
    import matplotlib

    matplotlib.use("Agg")
    exp = experiments.load_experiment("tiny")
    fig = experiments.plot_scores(exp)
    left, right = fig.axes
    dots = left.collections
    assert [len(c.get_offsets()) for c in dots] == [5, 5]          # the seed cut short is not drawn
    np.testing.assert_allclose(sorted(dots[0].get_offsets()[:, 0]), sorted(exp.scores["new"]["sustained"]))
    np.testing.assert_allclose(sorted(right.collections[1].get_offsets()[:, 0]), sorted(exp.scores["old"]["mean"]))
    assert [t.get_text() for t in left.get_yticklabels()] == ["new (5)", "old (5)"]
    (tiny / "experiments" / "tiny" / "spec.yaml").write_text(SPEC.replace("seeds: 5\n  last", "seeds: 6\n  last"))
    fig = experiments.plot_scores(experiments.load_experiment("tiny"))
    assert tuple(fig.axes[0].collections[0].get_edgecolors()[0][:3]) == pytest.approx((0.6, 0.6, 0.6))


def test_two_experiments_naming_each_other_as_the_maker_of_the_same_runs_get_a_clear_error(tmp_path, monkeypatch):
    """A loop of 'from' with no sweep file and no manifest on the way: an error naming the sweep, not a recursion."""
    monkeypatch.setattr(experiments, "ROOT", tmp_path)
    monkeypatch.setattr(experiments, "EXPERIMENTS", tmp_path / "experiments")
    for me, other in (("one", "two"), ("two", "one")):
        folder = tmp_path / "experiments" / me
        folder.mkdir(parents=True)
        (folder / "spec.yaml").write_text(
            f"name: {me}\nquestion: q\nsweeps:\n  shared: {{runs: data/shared, from: {other}}}\narms:\n  a: shared/a\n"
            "protocol:\n  metric: eval_success_rate\n  seeds: 5\n  last: 3\n  comparisons: []\n")
    with pytest.raises(experiments.ExperimentError, match="sweep 'shared' has no budget"):
        experiments._budgets(experiments.read_spec("one")[0], tmp_path / "experiments" / "one")
