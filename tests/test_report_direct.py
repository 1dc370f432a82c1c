"""hrl_edu.report checked function by function on hand-placed inputs with closed-form answers (seconds).

The t distribution against its closed forms for 1-4 degrees of freedom and a numerical integral of its
density for the others; Welch's interval on groups whose degrees of freedom come out whole; the bootstrap
on two-valued samples whose resampled means take three values; the run-directory helpers on tiny files.
"""

import json
import math
import re

import numpy as np
import pytest

from hrl_edu import report as R


def message(text):
    return "^" + re.escape(text) + "$"


# ---------------------------------------------------------------------------- the t distribution
def t_cdf_closed(t, df):
    """Student's t distribution function for df 1-4, in closed form."""
    if df == 1:
        return 0.5 + math.atan(t) / math.pi
    if df == 2:
        return 0.5 + t / (2 * math.sqrt(2 + t * t))
    if df == 3:
        u = t / math.sqrt(3)
        return 0.5 + (u / (1 + u * u) + math.atan(u)) / math.pi
    u = t * t / 4
    return 0.5 + 3 / 8 * t / math.sqrt(1 + u) * (1 - u / (3 * (1 + u)))


def t_cdf_integral(t, df, n=6_000):
    """0.5 + the integral of the t density from 0 to t (Simpson's rule)."""
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)
    f = lambda x: c * (1 + x * x / df) ** (-(df + 1) / 2)  # noqa: E731
    h = t / n
    s = f(0) + f(t) + sum((4 if i % 2 else 2) * f(i * h) for i in range(1, n))
    return 0.5 + s * h / 3


T_VALUES = [-40.0, -7.0, -2.5, -1.0, -0.3, 0.05, 0.8, 1.0, 1.7, 3.0, 12.0, 400.0]


@pytest.mark.parametrize("df", [1, 2, 3, 4])
def test_t_cdf_matches_the_closed_forms(df):
    for t in T_VALUES:
        assert R.t_cdf(t, df) == pytest.approx(t_cdf_closed(t, df), abs=1e-12), t
    assert R.t_cdf(0.0, df) == 0.5


@pytest.mark.parametrize("df", [0.5, 2.5, 7.3, 30.0, 250.0])
def test_t_cdf_matches_the_integral_of_the_density(df):
    for t in [-6.0, -1.5, -0.2, 0.4, 1.0, 2.2, 5.0]:
        assert R.t_cdf(t, df) == pytest.approx(t_cdf_integral(t, df), abs=1e-10), t


def test_t_cdf_tends_to_the_normal_and_refuses_df_not_positive():
    for t in (-2.0, 0.5, 1.96):
        assert R.t_cdf(t, 1e7) == pytest.approx(0.5 * (1 + math.erf(t / math.sqrt(2))), abs=1e-6)
    assert R.t_cdf(1e5, 3) == pytest.approx(1.0, abs=1e-14) and R.t_cdf(-1e5, 3) == pytest.approx(0.0, abs=1e-14)
    for df in (0, -1.0):
        with pytest.raises(ValueError, match=message(f"df must be > 0; got {df}")):
            R.t_cdf(1.0, df)
    assert R.t_cdf(1.0, 1e-3) == pytest.approx(t_cdf_integral(1.0, 1e-3, 20_000), abs=1e-6)


def test_betacf_is_the_continued_fraction_of_the_incomplete_beta():
    # the fraction is a B(a, b) I_x(a, b) / (x^a (1-x)^b); I_x(1, 1) = x, I_x(2, 1) = x^2, I_x(1, 2) = 1 - (1-x)^2
    for x in (0.05, 0.3, 0.6):
        assert R._betacf(1.0, 1.0, x) == pytest.approx(1 / (1 - x), rel=1e-13)
        assert R._betacf(2.0, 1.0, x) == pytest.approx(2 * 0.5 * x**2 / (x**2 * (1 - x)), rel=1e-13)
    for x in (0.1, 0.4):
        assert R._betacf(1.0, 2.0, x) == pytest.approx(0.5 * (1 - (1 - x) ** 2) / (x * (1 - x) ** 2), rel=1e-13)
    # I_x(3, 2) = 4 x^3 - 3 x^4, B(3, 2) = 1/12
    for x in (0.2, 0.45):
        assert R._betacf(3.0, 2.0, x) == pytest.approx(3 * (4 * x**3 - 3 * x**4) / 12 / (x**3 * (1 - x) ** 2), rel=1e-12)


def test_betacf_guards_its_denominators_against_zero():
    # a = 1, b = 1, x = 1: d = 1 - 2 x / 2 = 0 at the start, taken as 1e-300
    assert R._betacf(1.0, 1.0, 1.0) == pytest.approx(1e300, rel=1e-12)


def t_quantile_closed(p, df):
    if df == 1:
        return math.tan(math.pi * (p - 0.5))
    return (2 * p - 1) / math.sqrt(2 * p * (1 - p))  # df 2


@pytest.mark.parametrize("df", [1, 2])
def test_t_quantile_matches_the_closed_forms(df):
    for p in (0.001, 0.025, 0.2, 0.45, 0.7, 0.95, 0.975, 0.999):
        assert R.t_quantile(p, df) == pytest.approx(t_quantile_closed(p, df), abs=1e-9), p


def test_t_quantile_inverts_t_cdf_and_refuses_p_outside_the_open_unit_interval():
    for df in (2.5, 9.0, 80.0):
        for p in (0.05, 0.6, 0.995):
            assert R.t_cdf(R.t_quantile(p, df), df) == pytest.approx(p, abs=1e-12)
    assert R.t_quantile(0.975, 3) == pytest.approx(3.182446305284263, abs=1e-9)
    for p in (0, 1, 1.5, -0.1):
        with pytest.raises(ValueError, match=message(f"p must be in (0, 1); got {p}")):
            R.t_quantile(p, 3)


# ---------------------------------------------------------------------------- Welch's interval
T975_DF1, T975_DF2 = math.tan(math.pi * 0.475), 0.95 / math.sqrt(2 * 0.975 * 0.025)
T95_DF2 = 0.9 / math.sqrt(2 * 0.95 * 0.05)


def test_welch_with_unequal_sizes_and_variances_whose_df_is_two():
    # var(a) / 3 = 2, var(b) / 2 = 4: nu = 6^2 / (2^2 / 2 + 4^2 / 1) = 2
    c = math.sqrt(6)
    a, b = [5 - c, 5, 5 + c], [0.0, 4.0]
    lo, hi = R.welch_diff_ci(a, b)
    half = T975_DF2 * math.sqrt(6)
    assert lo == pytest.approx(3 - half, abs=1e-9) and hi == pytest.approx(3 + half, abs=1e-9)
    lo, hi = R.welch_diff_ci(b, a, level=0.9)
    half = T95_DF2 * math.sqrt(6)
    assert lo == pytest.approx(-3 - half, abs=1e-9) and hi == pytest.approx(-3 + half, abs=1e-9)


def test_welch_with_equal_variances_and_sizes():
    # var / 2 = 1 each: nu = 2^2 / (1 / 1 + 1 / 1) = 2
    lo, hi = R.welch_diff_ci([0.0, 2.0], [10.0, 12.0])
    assert lo == pytest.approx(-10 - T975_DF2 * math.sqrt(2), abs=1e-9)
    assert hi == pytest.approx(-10 + T975_DF2 * math.sqrt(2), abs=1e-9)


@pytest.mark.parametrize("swap", [False, True])
def test_welch_with_one_constant_group_takes_the_others_df(swap):
    # a constant: nu = vb^2 / (vb^2 / (n_b - 1)) = n_b - 1 = 1
    a, b = [1.0, 1.0, 1.0], [0.0, 4.0]
    if swap:
        a, b = b, a
    lo, hi = R.welch_diff_ci(a, b)
    d = -1.0 if not swap else 1.0
    half = T975_DF1 * 2  # se^2 = var(b) / 2 = 4
    assert lo == pytest.approx(d - half, abs=1e-8) and hi == pytest.approx(d + half, abs=1e-8)


def test_welch_degenerate_groups_nans_and_level():
    assert R.welch_diff_ci([2.0, 2.0], [0.5, 0.5, 0.5]) == (1.5, 1.5)
    assert all(math.isnan(v) for v in R.welch_diff_ci([1.0], [1.0, 2.0]))
    assert all(math.isnan(v) for v in R.welch_diff_ci([1.0, 2.0], [3.0]))
    assert all(math.isnan(v) for v in R.welch_diff_ci([1.0, 2.0], [3.0, np.nan]))
    # NaNs are dropped before the statistics
    assert R.welch_diff_ci([0.0, np.nan, 2.0], [[10.0, 12.0]]) == R.welch_diff_ci([0.0, 2.0], [10.0, 12.0])
    lo, hi = R.welch_diff_ci([0.0, 2.0], [10.0, 12.0])
    assert isinstance(lo, float) and isinstance(hi, float)
    for level in (0, 1, 1.2):
        with pytest.raises(ValueError, match=message(f"level must be in (0, 1); got {level}")):
            R.welch_diff_ci([0.0, 1.0], [0.0, 1.0], level=level)


# ---------------------------------------------------------------------------- the bootstrap
def test_bootstrap_of_two_values_has_three_resampled_means():
    # means of 2 draws from {0, 1}: 0 (1/4), 0.5 (1/2), 1 (1/4)
    assert R.bootstrap_ci([0.0, 1.0]) == (0.0, 1.0)
    assert R.bootstrap_ci([0.0, 1.0], level=0.4) == (0.5, 0.5)  # the 0.3 and 0.7 quantiles
    assert R.bootstrap_ci([0.0, 1.0], level=0.6) == (0.0, 1.0)  # the 0.2 and 0.8 quantiles
    assert R.bootstrap_ci([3.0, 3.0]) == (3.0, 3.0)


def test_bootstrap_is_seeded_percentiles_of_resampled_means():
    x = np.array([0.3, 1.9, -0.4, 2.5, 0.8])
    rng = np.random.default_rng(0)
    means = x[rng.integers(0, 5, size=(10_000, 5))].mean(axis=1)
    expected = tuple(np.quantile(means, [0.025, 0.975]))
    assert R.bootstrap_ci(x) == expected and R.bootstrap_ci(list(x), n_boot=10_000, seed=0) == expected
    rng = np.random.default_rng(7)
    means = x[rng.integers(0, 5, size=(300, 5))].mean(axis=1)
    got = R.bootstrap_ci(np.append(x, np.nan).reshape(2, 3), n_boot=300, seed=7, level=0.8)
    assert got == tuple(np.quantile(means, [0.1, 0.9])) and all(type(v) is float for v in got)
    lo, hi = R.bootstrap_ci(x, n_boot=1)
    assert lo == hi


def test_bootstrap_needs_two_values_and_checks_its_arguments():
    for v in ([1.0], [np.nan, 2.0], []):
        assert all(math.isnan(c) for c in R.bootstrap_ci(v))
    for level in (0, 1, -0.5):
        with pytest.raises(ValueError, match=message(f"level must be in (0, 1); got {level}")):
            R.bootstrap_ci([0.0, 1.0], level=level)
    for n in (0, -3):
        with pytest.raises(ValueError, match=message(f"n_boot must be >= 1; got {n}")):
            R.bootstrap_ci([0.0, 1.0], n_boot=n)


def test_bootstrap_diff_resamples_each_group_on_its_own():
    a, b = np.array([0.3, 1.9, -0.4]), np.array([2.0, 2.5, 0.1, 0.0])
    rng = np.random.default_rng(0)
    da = a[rng.integers(0, 3, (10_000, 3))].mean(1)
    db = b[rng.integers(0, 4, (10_000, 4))].mean(1)
    assert R.bootstrap_diff_ci(a, b) == tuple(np.quantile(da - db, [0.025, 0.975]))
    rng = np.random.default_rng(3)
    da = a[rng.integers(0, 3, (500, 3))].mean(1)
    db = b[rng.integers(0, 4, (500, 4))].mean(1)
    got = R.bootstrap_diff_ci(list(a) + [np.nan], b, n_boot=500, seed=3, level=0.5)
    assert got == tuple(np.quantile(da - db, [0.25, 0.75])) and all(type(v) is float for v in got)
    # closed form: a's means are 0, 0.5, 1 and b is constant 5
    assert R.bootstrap_diff_ci([0.0, 1.0], [5.0, 5.0]) == (-5.0, -4.0)
    assert R.bootstrap_diff_ci([0.0, 1.0], [5.0, 5.0], level=0.4) == (-4.5, -4.5)


def test_bootstrap_diff_needs_two_values_a_group():
    for a, b in (([1.0], [1.0, 2.0]), ([1.0, 2.0], [np.nan, 2.0])):
        assert all(math.isnan(c) for c in R.bootstrap_diff_ci(a, b))
    with pytest.raises(ValueError, match=message("level must be in (0, 1); got 1.0")):
        R.bootstrap_diff_ci([0.0, 1.0], [0.0, 1.0], level=1.0)


# ---------------------------------------------------------------------------- verdicts
def test_verdict_reads_the_side_of_zero_and_the_number_of_seeds():
    assert R.verdict((0.1, 0.5)) == "better" and R.verdict((-0.5, -0.1)) == "worse"
    assert R.verdict((0.0, 0.5)) == "inconclusive" and R.verdict((-0.5, 0.0)) == "inconclusive"
    assert R.verdict((-0.1, 0.1)) == "inconclusive"
    assert R.verdict((0.1, 0.5), "up", "down") == "up" and R.verdict((-0.5, -0.1), "up", "down") == "down"
    assert R.verdict((0.1, 0.5), n=5) == "better" and R.verdict((0.1, 0.5), n=4) == "inconclusive"
    assert R.verdict((0.1, 0.5), n=2, min_seeds=2) == "better" and R.verdict((0.1, 0.5), n=1, min_seeds=2) == "inconclusive"
    assert R.MIN_SEEDS == 5
    for bad in ((np.nan, np.nan), (0.1, np.inf), (-np.inf, -0.1), (np.nan, -1.0), (1.0, np.nan)):
        assert R.verdict(bad) == "inconclusive"


def test_compare_answers_with_welchs_interval_and_the_smaller_groups_seeds():
    a, b = [0.9, 1.0, 1.1, 0.95, 1.05], [0.6, 0.5, 0.4, 0.55, 0.45]
    out = R.compare(a, b)
    lo, hi = R.welch_diff_ci(a, b)
    assert out == {"difference": pytest.approx(0.5), "lo": lo, "hi": hi, "n_a": 5, "n_b": 5, "verdict": "better"}
    assert R.compare(b, a)["verdict"] == "worse"
    # numbers as text (a CSV's cells) are read as numbers
    assert R.compare([str(v) for v in a], [str(v) for v in b]) == out
    assert R.compare(b, a, "faster", "slower")["verdict"] == "slower"
    assert R.compare(a, b[:4])["verdict"] == "inconclusive" and R.compare(a, b[:4], min_seeds=4)["verdict"] == "better"
    assert R.compare(a[:4], b)["n_a"] == 4
    assert R.compare(a, b, level=0.5)["lo"] == R.welch_diff_ci(a, b, 0.5)[0]
    empty = R.compare([], [1.0, 2.0])
    assert math.isnan(empty["difference"]) and empty["n_a"] == 0 and empty["verdict"] == "inconclusive"
    assert math.isnan(R.compare([1.0, 2.0], [])["difference"])


# ---------------------------------------------------------------------------- steps to a threshold
def test_steps_to_threshold_is_the_first_step_at_or_above_it():
    assert R.steps_to_threshold([500, 1000, 1500], [0.2, 0.95, 1.0], 0.9) == 1000.0
    assert R.steps_to_threshold([500, 1000, 1500], [0.2, 0.9, 1.0]) == 1000.0  # default 0.9, reached when equal
    assert R.steps_to_threshold([500, 1000, 1500], [0.2, 0.89, 1.0]) == 1500.0
    assert math.isnan(R.steps_to_threshold([500, 1000], [0.2, 0.3]))
    assert R.steps_to_threshold([7], [1.0], 1.0) == 7.0 and type(R.steps_to_threshold([7], [1.0])) is float
    assert R.steps_to_threshold([0, 1, 2], [0.95, 0.0, 0.99]) == 0.0
    assert math.isnan(R.steps_to_threshold([], []))


def test_steps_to_threshold_checks_its_inputs():
    with pytest.raises(ValueError, match=message("xs and ys must be 1-D of the same length; got shapes (2,) and (3,)")):
        R.steps_to_threshold([1, 2], [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match=message("xs and ys must be 1-D of the same length; got shapes (1, 2) and (1, 2)")):
        R.steps_to_threshold([[1, 2]], [[0.1, 0.2]])
    for xs in ([1, 1], [2, 1], [1, 3, 2]):
        with pytest.raises(ValueError, match=message("xs must be strictly increasing")):
            R.steps_to_threshold(xs, [0.0] * len(xs))


def test_censored_median_ranks_never_last():
    assert R.censored_median([1.0, np.nan, 3.0]) == 3.0
    assert R.censored_median([4.0, 1.0, 2.0, 3.0]) == 2.5
    assert R.censored_median([1.0, 2.0, np.nan, 4.0]) == 3.0
    assert math.isnan(R.censored_median([1.0, np.nan]))
    assert math.isnan(R.censored_median([np.nan, np.nan, 1.0]))
    assert math.isnan(R.censored_median([]))
    assert type(R.censored_median([1, 2])) is float


def test_describe_counts_the_values_and_bootstraps_their_mean():
    out = R.describe([1.0, 2.0, np.nan, 3.0])
    assert out == {"n": 3, "mean": 2.0, "std": 1.0, "ci_low": R.bootstrap_ci([1, 2, 3])[0],
                   "ci_high": R.bootstrap_ci([1, 2, 3])[1]}
    out = R.describe([[1.0, 5.0], [2.0, 4.0]], n_boot=50, seed=4, level=0.5)
    assert (out["ci_low"], out["ci_high"]) == R.bootstrap_ci([1, 5, 2, 4], 50, 4, 0.5)
    assert out["n"] == 4 and out["std"] == pytest.approx(np.std([1, 5, 2, 4], ddof=1))
    one = R.describe([0.5])
    assert one["n"] == 1 and one["mean"] == 0.5 and math.isnan(one["std"]) and math.isnan(one["ci_low"])
    none = R.describe([np.nan])
    assert none["n"] == 0 and math.isnan(none["mean"]) and math.isnan(none["std"])
    assert type(R.describe([1, 2])["mean"]) is float and type(R.describe([1, 2])["std"]) is float


# ---------------------------------------------------------------------------- run directories
def write_run(path, rows, config=None):
    """A run directory: metrics.csv from (env_steps, success, return) rows, and config.json if given."""
    path.mkdir(parents=True, exist_ok=True)
    lines = ["env_steps,eval_success_rate,eval_return"] + [",".join(str(v) for v in r) for r in rows]
    (path / "metrics.csv").write_text("\n".join(lines) + "\n")
    if config is not None:
        (path / "config.json").write_text(json.dumps(config))
    return path


def cfg(algo="sac", seed=0, **train):
    return {"train": {"algo": algo, "env_id": "hrl_edu/Point-v0", "seed": seed, **train}, "commit": "abc",
            "hrl_edu_version": "1", "command": "x"}


def test_run_scores_are_the_last_and_the_mean_evaluation(tmp_path):
    a = write_run(tmp_path / "a", [(10, 0.0, -5), (20, 0.5, -3), (30, 1.0, -1)])
    b = write_run(tmp_path / "b", [(10, 0.25, -4), (20, 0.75, -2)])
    out = R.run_scores([a, b])
    assert out["final"].tolist() == [1.0, 0.75] and out["mean"].tolist() == [0.5, 0.5]
    out = R.run_scores([str(b)], "eval_return")
    assert out["final"].tolist() == [-2.0] and out["mean"].tolist() == [-3.0]
    with pytest.raises(ValueError, match=message(f"{a}: metrics.csv has no 'loss' values")):
        R.run_scores([a], "loss")
    empty = tmp_path / "e"
    empty.mkdir()
    (empty / "metrics.csv").write_text("env_steps,eval_success_rate\n")
    with pytest.raises(ValueError, match=message(f"{empty}: metrics.csv has no 'eval_success_rate' values")):
        R.run_scores([empty])


def test_find_runs_searches_down_and_keeps_a_sweeps_finished_runs(tmp_path):
    with pytest.raises(FileNotFoundError, match=message(f"{tmp_path / 'nope'} is not a directory")):
        R.find_runs(tmp_path / "nope")
    with pytest.raises(FileNotFoundError, match=message(f"{tmp_path} holds no run directories (directories with a "
                                                        "metrics.csv)")):
        R.find_runs(tmp_path)
    for name in ("b", "a/x", "c"):
        write_run(tmp_path / name, [(1, 0.0, 0.0)])
    assert R.find_runs(tmp_path / "b") == [tmp_path / "b"]
    assert R.find_runs(str(tmp_path)) == [tmp_path / "a/x", tmp_path / "b", tmp_path / "c"]
    manifest = tmp_path / "manifest.json"
    manifest.write_text(json.dumps({"runs": [{"name": "b", "status": "failed"}, {"name": "a/x", "status": "done"}]}))
    assert R.find_runs(tmp_path) == [tmp_path / "a/x", tmp_path / "c"]
    manifest.write_text(json.dumps({"runs": [{"name": n, "status": "running"} for n in ("a/x", "b", "c")]}))
    with pytest.raises(FileNotFoundError):
        R.find_runs(tmp_path)
    for broken in ("{not json", json.dumps({"other": []}), json.dumps({"runs": [3]}), json.dumps({"runs": [{"name": "b"}]})):
        manifest.write_text(broken)
        assert R.find_runs(tmp_path) == [tmp_path / "a/x", tmp_path / "b", tmp_path / "c"]


def test_run_config_drops_the_seed_and_the_bookkeeping(tmp_path):
    d = write_run(tmp_path / "r", [(1, 0.0, 0.0)], {**cfg(seed=3, lr=0.1), "sections": {"sac": {"tau": 0.005}}})
    key, seed = R._run_config(d)
    assert seed == 3
    assert key == {"train": {"algo": "sac", "env_id": "hrl_edu/Point-v0", "lr": 0.1}, "sections": {"sac": {"tau": 0.005}}}
    d = write_run(tmp_path / "n", [(1, 0.0, 0.0)], {"note": 1})
    assert R._run_config(d) == ({"note": 1, "train": {}}, None)
    assert R._run_config(write_run(tmp_path / "sac_her_s12", [(1, 0.0, 0.0)])) == ({"name": "sac_her"}, 12)
    assert R._run_config(write_run(tmp_path / "plain", [(1, 0.0, 0.0)])) == ({"name": "plain"}, None)
    assert R._run_config(write_run(tmp_path / "x_s1b", [(1, 0.0, 0.0)])) == ({"name": "x_s1b"}, None)
    assert R._run_config(write_run(tmp_path / "_s_s2", [(1, 0.0, 0.0)])) == ({"name": "_s"}, 2)


def test_flatten_and_fmt():
    assert R._flatten({"a": 1, "b": {"c": 2, "d": {"e": 3}}, "f": {}}) == {"a": 1, "b.c": 2, "b.d.e": 3, "f": {}}
    assert R._flatten({"x": 1}, "p.") == {"p.x": 1}
    assert R._fmt([1, 0.5, [2, "a"]]) == "1,0.5,2,a" and R._fmt(1e-05) == "1e-05" and R._fmt(0.25) == "0.25"
    assert R._fmt(3) == "3" and R._fmt("sac") == "sac" and R._fmt(None) == "None" and R._fmt(True) == "True"


def test_groups_are_labelled_by_what_differs_and_sorted_by_seed(tmp_path):
    runs = [write_run(tmp_path / f"r{i}", [(1, 0.0, 0.0)], cfg(algo, seed, lr=lr))
            for i, (algo, seed, lr) in enumerate([("sac", 2, 0.1), ("ddpg", 0, 0.1), ("sac", 1, 0.1), ("sac", 0, 0.01)])]
    groups = R.group_runs(runs)
    assert list(groups) == ["algo=sac, lr=0.1", "algo=ddpg, lr=0.1", "algo=sac, lr=0.01"]
    assert groups["algo=sac, lr=0.1"] == [runs[2], runs[0]]
    same = R.group_runs([runs[0], runs[2]])
    assert list(same) == ["sac Point-v0"] and same["sac Point-v0"] == [runs[2], runs[0]]


def test_group_labels_use_the_full_path_when_last_names_clash_and_number_lookalikes(tmp_path):
    a = write_run(tmp_path / "a", [(1, 0.0, 0.0)], {**cfg(), "sections": {"sac": {"lr": 1}, "her": {"lr": 2}}})
    b = write_run(tmp_path / "b", [(1, 0.0, 0.0)], {**cfg(), "sections": {"sac": {"lr": 3}, "her": {"lr": 4}}})
    assert list(R.group_runs([a, b])) == ["her.lr=2, sac.lr=1", "her.lr=4, sac.lr=3"]
    c = write_run(tmp_path / "c", [(1, 0.0, 0.0)], cfg(n=[1, 2]))
    d = write_run(tmp_path / "d", [(1, 0.0, 0.0)], cfg(n="1,2"))
    e = write_run(tmp_path / "e", [(1, 0.0, 0.0)], cfg(n="1,2", m=None))
    assert list(R.group_runs([c, d])) == ["n=1,2", "n=1,2 #2"]
    assert list(R.group_runs([c, d, e])) == ["n=1,2", "n=1,2 #2", "n=1,2 #3"]  # m=None is m absent


def test_a_section_only_some_algorithms_have_says_nothing_when_it_is_alike(tmp_path):
    sac = write_run(tmp_path / "s", [(1, 0.0, 0.0)], {**cfg("sac"), "sections": {"sac": {"alpha": 0.2}}})
    ddpg = write_run(tmp_path / "d", [(1, 0.0, 0.0)], cfg("ddpg"))
    sac2 = write_run(tmp_path / "s2", [(1, 0.0, 0.0)], {**cfg("sac"), "sections": {"sac": {"alpha": 0.1}}})
    assert list(R.group_runs([sac, ddpg])) == ["algo=sac", "algo=ddpg"]
    assert list(R.group_runs([sac, ddpg, sac2])) == ["algo=sac, alpha=0.2", "algo=ddpg", "algo=sac, alpha=0.1"]
    both = write_run(tmp_path / "b", [(1, 0.0, 0.0)], {**cfg("ddpg"), "sections": {"sac": {"alpha": 0.2}, "x": {"k": 1}}})
    assert list(R.group_runs([sac, both])) == ["algo=sac", "algo=ddpg"]  # x.k: a section only ddpg has


def test_a_field_absent_from_one_config_is_named_unless_its_whole_section_is(tmp_path):
    """Only a *section* some algorithms lack says nothing; a field one config lacks (an older config) is named."""
    row = [(1, 0.0, 0.0)]
    # both have section sac, one lacks its field tau: tau is what tells them apart
    a = write_run(tmp_path / "a", row, {**cfg("sac"), "sections": {"sac": {"alpha": 0.2, "tau": 0.005}}})
    b = write_run(tmp_path / "b", row, {**cfg("sac"), "sections": {"sac": {"alpha": 0.2}}})
    assert list(R.group_runs([a, b])) == ["tau=0.005", ""]
    # the section is the path's second part, also for a field nested deeper in it
    c = write_run(tmp_path / "c", row, {**cfg("hac"), "sections": {"hac": {"x": 1, "ddpg": {"lr": 0.5}}}})
    d = write_run(tmp_path / "d", row, {**cfg("hac"), "sections": {"hac": {"x": 1}}})
    assert list(R.group_runs([c, d])) == ["lr=0.5", ""]
    # outside the sections nothing is skipped for being absent
    e = write_run(tmp_path / "e", row, {**cfg("sac"), "env_kwargs": {"a": {"b": 1}}})
    f = write_run(tmp_path / "f", row, cfg("sac"))
    assert list(R.group_runs([e, f])) == ["b=1", ""]
    # a path skipped for its section stops nothing: the fields after it are still compared
    g = write_run(tmp_path / "g", row, {**cfg("sac", lr=1), "sections": {"sac": {"alpha": 0.2}}})
    h = write_run(tmp_path / "h", row, cfg("ddpg", lr=2))
    assert list(R.group_runs([g, h])) == ["algo=sac, lr=1", "algo=ddpg, lr=2"]


def test_groups_of_runs_without_configs_go_by_name(tmp_path):
    runs = [write_run(tmp_path / n, [(1, 0.0, 0.0)]) for n in ("her_s1", "her_s0", "plain", "her_x")]
    groups = R.group_runs(runs)
    assert groups == {"name=her": [runs[1], runs[0]], "name=plain": [runs[2]], "name=her_x": [runs[3]]}
    assert R.group_runs([runs[2]]) == {"runs": [runs[2]]}


# ---------------------------------------------------------------------------- alignment and the report
def test_align_says_whether_the_runs_shared_their_steps(tmp_path):
    a = write_run(tmp_path / "a", [(100, 0.0, 0), (200, 0.5, 0)], cfg(eval_every=100, total_steps=200))
    b = write_run(tmp_path / "b", [(100, 0.5, 0), (200, 1.0, 0)], cfg(eval_every=100, total_steps=200))
    c = write_run(tmp_path / "c", [(104, 1.0, 0), (230, 1.0, 0)], cfg(eval_every=100, total_steps=200))
    xs, ys, exact = R.align([a, b])
    assert xs.tolist() == [100, 200] and ys.tolist() == [[0.0, 0.5], [0.5, 1.0]] and exact is True
    xs, ys, exact = R.align([a, c], "eval_success_rate")
    assert xs.tolist() == [100, 200] and ys.tolist() == [[0.0, 0.5], [1.0, 1.0]] and exact is False
    assert R.align([a], "eval_return")[1].tolist() == [[0.0, 0.0]]


def two_groups(tmp_path):
    for seed, rows in enumerate([[(10, 0.0, -3), (20, 0.5, -2), (30, 1.0, -1)], [(10, 0.0, -5), (20, 1.0, -1), (30, 1.0, -1)],
                                 [(10, 0.0, -4), (20, 0.0, -4), (30, 0.5, -2)]]):
        write_run(tmp_path / f"sac_s{seed}", rows, cfg("sac", seed))
    for seed, rows in enumerate([[(10, 0.0, -5), (20, 0.0, -5), (30, 0.0, -5)], [(10, 0.25, -3), (20, 0.5, -2), (30, 0.75, -1)]]):
        write_run(tmp_path / f"ddpg_s{seed}", rows, cfg("ddpg", seed))
    return tmp_path


def test_report_tables(tmp_path):
    root = two_groups(tmp_path / "runs")
    out = R.report(root, tmp_path / "out", n_boot=200, seed=1, plots=False)
    assert list(out["groups"]) == ["algo=ddpg", "algo=sac"]
    rows = out["rows"]
    assert [(r["group"], r["metric"], r["env_steps"]) for r in rows[:6]] == [
        ("algo=ddpg", "eval_success_rate", 10), ("algo=ddpg", "eval_success_rate", 20),
        ("algo=ddpg", "eval_success_rate", 30), ("algo=ddpg", "eval_return", 10), ("algo=ddpg", "eval_return", 20),
        ("algo=ddpg", "eval_return", 30)]
    assert rows[2] == {"group": "algo=ddpg", "metric": "eval_success_rate", "env_steps": 30,
                       **R.describe([0.0, 0.75], 200, 1, 0.95)}
    assert type(rows[0]["env_steps"]) is int and len(rows) == 12
    th = out["thresholds"]
    assert [(t["run"], t["seed"], t["env_steps"]) for t in th[:2]] == [("ddpg_s0", 0, th[0]["env_steps"]), ("ddpg_s1", 1, th[1]["env_steps"])]
    assert math.isnan(th[0]["env_steps"]) and math.isnan(th[1]["env_steps"])
    assert [t["env_steps"] for t in th[2:]] == [30, 20, th[4]["env_steps"]] and math.isnan(th[4]["env_steps"])
    assert all(t["metric"] == "eval_success_rate" and t["threshold"] == 0.9 for t in th)
    assert type(th[2]["env_steps"]) is int
    ddpg, sac = out["summary"]
    assert ddpg == {"group": "algo=ddpg", "n": 2, "metric": "eval_success_rate", "env_steps": 30, "mean": 0.375,
                    "std": pytest.approx(0.75 / math.sqrt(2)), "ci_low": rows[2]["ci_low"], "ci_high": rows[2]["ci_high"],
                    "reached": 0, "median_steps_to_threshold": ddpg["median_steps_to_threshold"]}
    assert math.isnan(ddpg["median_steps_to_threshold"])
    assert sac["reached"] == 2 and sac["median_steps_to_threshold"] == 30.0 and sac["n"] == 3
    assert out["files"] == [tmp_path / "out/report.csv", tmp_path / "out/steps_to_threshold.csv"]
    text = (tmp_path / "out/steps_to_threshold.csv").read_text().splitlines()
    assert text[0] == "group,run,seed,metric,threshold,env_steps"
    assert text[1] == "algo=ddpg,ddpg_s0,0,eval_success_rate,0.9," and text[3] == "algo=sac,sac_s0,0,eval_success_rate,0.9,30"
    head = (tmp_path / "out/report.csv").read_text().splitlines()[0]
    assert head == "group,metric,env_steps,n,mean,std,ci_low,ci_high"


def test_report_threshold_metric_metrics_and_output_default(tmp_path):
    root = two_groups(tmp_path)
    out = R.report(root, metrics=["eval_return"], threshold=-2, threshold_metric="eval_return", n_boot=20, plots=False)
    assert (root / "report.csv").exists() and out["files"][0] == root / "report.csv"
    assert {r["metric"] for r in out["rows"]} == {"eval_return"}
    assert [t["env_steps"] for t in out["thresholds"]][2:5] == [20, 20, 30]
    assert out["summary"][0]["metric"] == "eval_return" and out["summary"][1]["reached"] == 3
    with pytest.raises(ValueError, match=message("threshold must be in [0, 1] (eval_success_rate is a rate); got 1.5")):
        R.report(root, threshold=1.5, plots=False)
    with pytest.raises(ValueError, match=re.escape("threshold must be in [0, 1] (my_success_rate is a rate); got -0.1")):
        R.report(root, threshold=-0.1, threshold_metric="my_success_rate", plots=False)
    assert R.report(root, threshold=0.0, n_boot=5, plots=False)["summary"][0]["median_steps_to_threshold"] == 10.0
    assert R.report(root, threshold=1.0, n_boot=5, plots=False)["summary"][1]["reached"] == 2


def test_report_takes_the_default_metrics_the_runs_have(tmp_path):
    d = tmp_path / "only"
    d.mkdir()
    (d / "metrics.csv").write_text("env_steps,eval_return\n10,-1\n20,0\n")
    out = R.report(d, tmp_path / "o", threshold=0.5, n_boot=5, plots=False)
    assert {r["metric"] for r in out["rows"]} == {"eval_return"} and out["summary"][0]["metric"] == "eval_return"
    assert out["thresholds"][0]["run"] == "only" and math.isnan(out["thresholds"][0]["env_steps"])
    assert out["summary"][0]["reached"] == 0 and out["groups"] == {"runs": [d]}
    with pytest.raises(ValueError, match="has no column 'eval_success_rate'"):
        R.report(d, tmp_path / "o", metrics=["eval_success_rate"], plots=False)
    (d / "metrics.csv").write_text("env_steps,loss\n10,1\n")
    with pytest.raises(ValueError, match="has no column 'eval_success_rate'"):
        R.report(d, tmp_path / "o", plots=False)


def test_report_draws_the_curves_by_default(tmp_path):
    root = two_groups(tmp_path / "runs")
    out = R.report(root, tmp_path / "out", metrics=["eval_success_rate"], n_boot=5)
    curves = [tmp_path / "out/curves_eval_success_rate.png", tmp_path / "out/curves_eval_success_rate.svg"]
    assert out["files"][2:] == curves and all(p.stat().st_size > 1000 for p in curves)
    assert curves[0].read_bytes()[:4] == b"\x89PNG" and b"<svg" in curves[1].read_bytes()[:2000]


def test_write_csv_leaves_nan_cells_empty(tmp_path):
    p = tmp_path / "t.csv"
    R._write_csv(p, [{"a": 1, "b": float("nan"), "c": "x"}, {"a": 2.5, "b": 0.0, "c": ""}], ["c", "a"])
    assert p.read_text().splitlines() == ["c,a", "x,1", ",2.5"]
    R._write_csv(p, [{"a": float("nan")}], ["a"])
    assert p.read_text().splitlines() == ["a", '""']  # csv quotes a row of one empty cell


def test_format_summary_is_an_aligned_table(tmp_path):
    summary = [{"group": "algo=sac", "n": 3, "metric": "eval_success_rate", "env_steps": 30, "mean": 0.8333333,
                "std": 0.2886751, "ci_low": 0.5, "ci_high": 1.0, "reached": 2, "median_steps_to_threshold": 30.0},
               {"group": "b", "n": 1, "metric": "eval_success_rate", "env_steps": 30, "mean": 0.25, "std": float("nan"),
                "ci_low": float("nan"), "ci_high": float("nan"), "reached": 0, "median_steps_to_threshold": float("nan")}]
    text = R.format_summary({"summary": summary}, 0.9)
    assert text.splitlines() == [
        "group     n  final eval_success_rate mean +- std [95% CI]        steps to 0.9 (median, reached)",
        "algo=sac  3  0.833 +- 0.289 [0.500, 1.000] at 30 steps    30 (2/3)",
        "b         1  0.250 +- - [n<2] at 30 steps    never (0/1)"]
    summary[1].update(std=None, ci_low=None, median_steps_to_threshold=None)
    assert R.format_summary({"summary": summary}, 0.75).splitlines()[2] == "b         1  0.250 +- - [n<2] at 30 steps    never (0/1)"
    assert R.format_summary({"summary": []}, 0.9) == ""
    assert R._missing(None) and R._missing(float("nan")) and not R._missing(0.0) and not R._missing(1)
    assert not R._missing("nan")


def test_welch_with_se_one_and_one_constant_group():
    # var([0, 2]) / 2 = 1 and b constant: se = 1, nu = 1
    lo, hi = R.welch_diff_ci([0.0, 2.0], [5.0, 5.0])
    assert lo == pytest.approx(-4 - T975_DF1, abs=1e-8) and hi == pytest.approx(-4 + T975_DF1, abs=1e-8)


def test_format_summary_of_one_group():
    one = [{"group": "g", "n": 2, "metric": "eval_return", "env_steps": 5, "mean": -1.0, "std": 0.5, "ci_low": -1.5,
            "ci_high": -0.5, "reached": 1, "median_steps_to_threshold": 5.0}]
    assert R.format_summary({"summary": one}, -2).splitlines() == [
        "group  n  final eval_return mean +- std [95% CI]        steps to -2 (median, reached)",
        "g  2  -1.000 +- 0.500 [-1.500, -0.500] at 5 steps    5 (1/2)"]  # padded to the widest group name, not the header


def test_describe_and_the_bootstraps_default_to_ten_thousand_resamples_with_seed_zero():
    x = [0.31, 1.97, -0.43, 2.59, 0.83, 1.21, -1.7, 0.05, 3.3, 0.66, -0.2, 1.49]  # nearly all resampled means distinct
    expected = R.bootstrap_ci(x, 10_000, 0, 0.95)
    assert R.bootstrap_ci(x) == expected and R.bootstrap_ci(x, 10_001) != expected
    assert R.bootstrap_ci(x, seed=1) != expected
    d = R.describe(x)
    assert (d["ci_low"], d["ci_high"]) == expected


def test_numbers_as_text_are_read_as_numbers():
    assert R.bootstrap_ci(["0", "1"]) == (0.0, 1.0)
    assert R.describe(["1", "2", "3"])["mean"] == 2.0
    assert R.steps_to_threshold(["5", "10"], ["0.1", "0.95"]) == 10.0
    assert R.censored_median(["1", "nan", "3"]) == 3.0


def test_censored_median_of_one_value_is_that_value():
    assert R.censored_median([4.0]) == 4.0 and math.isnan(R.censored_median([np.nan]))


def test_run_scores_of_one_evaluation_and_integer_metrics(tmp_path):
    d = tmp_path / "one"
    d.mkdir()
    (d / "metrics.csv").write_text("env_steps,eval_success_rate\n10,1\n")
    out = R.run_scores([d])
    assert out["final"].dtype == np.float64 and out["final"].tolist() == [1.0] and out["mean"].tolist() == [1.0]


def test_report_defaults_nested_output_nested_runs_and_one_evaluation(tmp_path):
    root = tmp_path / "runs"
    write_run(root / "deep/sac_s0", [(10, 0.5, -1), (20, 1.0, 0)], cfg("sac", 0))
    write_run(root / "deep/sac_s1", [(10, 0.0, -2), (20, 0.25, -1)], cfg("sac", 1))
    write_run(root / "ddpg_s0", [(20, 1.0, 0)], cfg("ddpg", 0))
    out = R.report(root, tmp_path / "a/b", metrics=["eval_success_rate"], level=0.5, plots=False)
    assert (tmp_path / "a/b/report.csv").exists()
    sac = [r for r in out["rows"] if r["group"] == "algo=sac"]
    assert sac[1] == {"group": "algo=sac", "metric": "eval_success_rate", "env_steps": 20,
                      **R.describe([1.0, 0.25], 10_000, 0, 0.5)}
    assert [t["run"] for t in out["thresholds"]] == ["ddpg_s0", "deep/sac_s0", "deep/sac_s1"]
    assert out["thresholds"][0]["env_steps"] == 20


def test_the_curves_are_seven_by_four_inches_at_120_dpi_with_the_groups_named(tmp_path):
    import struct

    root = two_groups(tmp_path / "runs")
    R._plot(R.group_runs(R.find_runs(root)), "eval_return", tmp_path / "c")
    w, h = struct.unpack(">II", (tmp_path / "c.png").read_bytes()[16:24])
    assert (w, h) == (840, 480)
    svg = (tmp_path / "c.svg").read_text()
    assert "algo=sac" in svg and "algo=ddpg" in svg


def test_a_root_with_its_own_metrics_is_the_one_run(tmp_path):
    write_run(tmp_path, [(1, 0.0, 0.0)])
    write_run(tmp_path / "inner", [(1, 0.0, 0.0)])
    assert R.find_runs(tmp_path) == [tmp_path]


def test_group_keys_ignore_the_order_of_config_keys_and_seeds_sort_numerically_unseeded_last(tmp_path):
    a = write_run(tmp_path / "a", [(1, 0.0, 0.0)], {"train": {"seed": 1, "algo": "sac", "lr": 0.1}})
    b = write_run(tmp_path / "b", [(1, 0.0, 0.0)], {"train": {"lr": 0.1, "algo": "sac", "seed": 0}})
    assert R.group_runs([a, b]) == {"sac": [b, a]}
    z = write_run(tmp_path / "z_s0", [(1, 0.0, 0.0)])
    y = write_run(tmp_path / "z_s1", [(1, 0.0, 0.0)])
    z_none = write_run(tmp_path / "q/z", [(1, 0.0, 0.0)])
    assert R.group_runs([z_none, y, z]) == {"runs": [z, y, z_none]}
    y2 = write_run(tmp_path / "p/a_s1", [(1, 0.0, 0.0)], {"train": {"seed": 1}})
    z2 = write_run(tmp_path / "p/z_s0", [(1, 0.0, 0.0)], {"train": {"seed": 0}})
    assert R.group_runs([y2, z2]) == {"runs": [z2, y2]}


def test_welch_and_the_bootstrap_difference_read_numbers_as_text():
    assert R.welch_diff_ci(["0", "2"], ["5", "5"]) == R.welch_diff_ci([0.0, 2.0], [5.0, 5.0])
    assert R.bootstrap_diff_ci(["0", "1"], ["5", "5"]) == (-5.0, -4.0)
