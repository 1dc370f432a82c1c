"""Intervals for claims over seeds: does a nominal 95% interval cover the true difference 95% of the time?"""

import numpy as np
import pytest

from hrl_edu import report


def test_t_quantiles_match_tables():
    assert report.t_quantile(0.975, 2) == pytest.approx(4.3027, abs=1e-3)
    assert report.t_quantile(0.975, 4) == pytest.approx(2.7764, abs=1e-3)
    assert report.t_quantile(0.95, 10) == pytest.approx(1.8125, abs=1e-3)
    assert report.t_cdf(0.0, 7) == pytest.approx(0.5)


@pytest.mark.parametrize("n", [3, 5])
def test_welch_interval_covers_at_its_nominal_level_the_bootstrap_does_not(n):
    rng = np.random.default_rng(0)
    trials, true_diff = 1000, 0.2
    welch = boot = 0
    for _ in range(trials):
        a = rng.normal(0.5 + true_diff, 0.15, n)
        b = rng.normal(0.5, 0.3, n)  # unequal spreads: Welch's case
        lo, hi = report.welch_diff_ci(a, b)
        welch += lo <= true_diff <= hi
        lo, hi = report.bootstrap_diff_ci(a, b, n_boot=400, seed=int(rng.integers(1 << 30)))
        boot += lo <= true_diff <= hi
    assert 0.93 <= welch / trials <= 0.975, welch / trials
    assert boot / trials < 0.92, boot / trials  # why the bootstrap is not used for claims with few seeds


def test_verdict_says_inconclusive_when_the_interval_spans_zero():
    assert report.verdict((0.1, 0.4)) == "better"
    assert report.verdict((-0.4, -0.1)) == "worse"
    assert report.verdict((-0.1, 0.4)) == "inconclusive"
    assert report.verdict((float("nan"), float("nan"))) == "inconclusive"
    assert report.verdict((0.1, 0.4), n=5) == "better"
    assert report.verdict((0.1, 0.4), n=3) == "inconclusive"  # too few seeds for a claim, whatever the interval
    assert report.welch_diff_ci([1.0], [0.0, 1.0]) != report.welch_diff_ci([1.0], [0.0, 1.0])  # nan: one seed


def test_compare_answers_with_the_interval_and_the_seed_rule():
    a, b = [0.8, 0.9, 0.85, 0.95, 0.9], [0.2, 0.3, 0.25, 0.3, 0.2]
    r = report.compare(a, b, "helps", "hurts")
    assert r["difference"] == pytest.approx(np.mean(a) - np.mean(b))
    assert (r["lo"], r["hi"]) == pytest.approx(report.welch_diff_ci(a, b))
    assert (r["n_a"], r["n_b"], r["verdict"]) == (5, 5, "helps")
    assert report.compare(b, a, "helps", "hurts")["verdict"] == "hurts"
    assert report.compare(a[:3], b[:3])["verdict"] == "inconclusive"  # the interval excludes 0, but 3 seeds
    assert report.compare(a, [0.9, 0.7, 1.0, 0.8, 0.95])["verdict"] == "inconclusive"  # spans 0


def test_run_scores_reads_the_last_evaluation_and_the_mean_over_evaluations(tmp_path):
    for name, values in (("s0", [0.0, 0.5, 1.0]), ("s1", [0.2, 0.2, 0.2])):
        (tmp_path / name).mkdir()
        (tmp_path / name / "metrics.csv").write_text(
            "env_steps,eval_success_rate\n" + "".join(f"{1000 * (i + 1)},{v}\n" for i, v in enumerate(values)))
    s = report.run_scores([tmp_path / "s0", tmp_path / "s1"])
    assert s["final"] == pytest.approx([1.0, 0.2]) and s["mean"] == pytest.approx([0.5, 0.2])
    with pytest.raises(ValueError, match="eval_return"):
        report.run_scores([tmp_path / "s0"], "eval_return")
