"""plots' spread over seeds: the sample standard deviation (ddof=1) in tables and bands, as in report.describe."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from hrl_edu import plots, report


def _run(tmp_path, name, returns):
    d = tmp_path / name
    d.mkdir()
    rows = "\n".join(f"{1000 * (i + 1)},{r}" for i, r in enumerate(returns))
    (d / "metrics.csv").write_text("env_steps,eval_return\n" + rows + "\n")
    return d


def test_final_table_std_is_the_sample_std(tmp_path):
    finals = [1.0, 2.0, 4.0]
    dirs = [_run(tmp_path, f"s{i}", [0.0, v]) for i, v in enumerate(finals)]
    row = plots.final_table({"g": dirs}, "eval_return")[0]
    assert row["std"] == pytest.approx(np.std(finals, ddof=1))  # 1.528; ddof=0 would give 1.247
    assert row["std"] == pytest.approx(report.describe(finals)["std"])
    assert (row["mean"], row["min"], row["max"], row["n"]) == (pytest.approx(7 / 3), 1.0, 4.0, 3)


def test_one_run_has_no_spread(tmp_path):
    row = plots.final_table({"g": [_run(tmp_path, "s0", [0.0, 3.0])]}, "eval_return")[0]
    assert np.isnan(row["std"])


def test_band_is_mean_plus_minus_the_sample_std(tmp_path):
    import matplotlib.pyplot as plt

    a, b = [0.0, 2.0], [2.0, 6.0]
    dirs = [_run(tmp_path, "s0", a), _run(tmp_path, "s1", b)]
    _, ax = plt.subplots()
    plots.learning_curves({"g": dirs}, "eval_return", ax=ax)
    (band,) = ax.collections
    ys = band.get_paths()[0].vertices[:, 1]
    sd = np.std([a, b], axis=0, ddof=1)  # [1.414, 2.828]
    mean = np.mean([a, b], axis=0)
    assert ys.min() == pytest.approx((mean - sd).min())
    assert ys.max() == pytest.approx((mean + sd).max())
    plt.close("all")
