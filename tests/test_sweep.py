"""Sweeps (local and Ray backends, resume after a kill, failures recorded) and the report's statistics."""

import csv
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from hrl_edu import report, sweep

TINY = {"hidden": [16, 16], "learning_starts": 50, "batch_size": 16, "eval_every": 100, "eval_episodes": 2,
        "buffer_size": 2000}
SPEC = {
    "name": "tiny",
    "algo": "sac-her",
    "env": "PointReach-v0",
    "steps": 200,
    "seeds": 2,
    "overrides": TINY,
    "configs": [{"n_sampled_goal": 4}, {"n_sampled_goal": 0}, {"lr": "banana"}],  # the last one fails
}
GOOD = ["n_sampled_goal=4_s0", "n_sampled_goal=4_s1", "n_sampled_goal=0_s0", "n_sampled_goal=0_s1"]
BAD = ["lr=banana_s0", "lr=banana_s1"]


def _metrics_without_wall(run_dir):
    with open(run_dir / "metrics.csv") as fh:
        return [{k: v for k, v in row.items() if k != "wall_s"} for row in csv.DictReader(fh)]


def _runs(manifest):
    return {r["name"]: r for r in manifest["runs"]}


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    spec = out.parent / "tiny.json"
    spec.write_text(json.dumps(SPEC))
    t = time.perf_counter()
    manifest = sweep.run_sweep(spec, out, backend="local", workers=2, progress=False)
    return out, manifest, time.perf_counter() - t


# -------------------------------------------------------------------------------------------------
# Sweeps
# -------------------------------------------------------------------------------------------------


def test_local_sweep_runs_every_config_and_seed(local_sweep):
    out, manifest, _ = local_sweep
    runs = _runs(manifest)
    assert list(runs) == GOOD + BAD  # configs outermost, then seeds; deterministic names
    for name in GOOD:
        assert runs[name]["status"] == "done" and runs[name]["attempts"] == 1
        assert runs[name]["wall_s"] > 0 and runs[name]["final"]["env_steps"] == 200
        assert [int(r["env_steps"]) for r in _metrics_without_wall(out / name)] == [100, 200]
        cfg = json.loads((out / name / "config.json").read_text())
        assert cfg["train"]["seed"] == runs[name]["seed"] and cfg["sections"]["sac"]["hidden"] == [16, 16]
    assert json.loads((out / "n_sampled_goal=0_s1" / "config.json").read_text())["sections"]["loop"]["n_sampled_goal"] == 0
    assert json.loads((out / "manifest.json").read_text()) == manifest
    assert not (out / ".sweep.lock").exists()
    # seeds differ, configs differ
    assert _metrics_without_wall(out / GOOD[0]) != _metrics_without_wall(out / GOOD[1])


def test_failing_run_recorded_with_traceback_while_others_finish(local_sweep):
    out, manifest, _ = local_sweep
    runs = _runs(manifest)
    for name in BAD:
        assert runs[name]["status"] == "failed"
        assert "Traceback" in runs[name]["error"] and "lr=banana" in runs[name]["error"]
    assert sweep.summary(manifest) == {"done": 4, "failed": 2}


def test_rerun_of_a_finished_sweep_skips_done_runs(local_sweep, tmp_path):
    out, manifest, _ = local_sweep
    stamps = {n: (out / n / "metrics.csv").stat().st_mtime_ns for n in GOOD}
    spec = dict(SPEC, configs=SPEC["configs"][:2])  # without the failing config: nothing left to run
    again = sweep.run_sweep(spec, out, workers=2, progress=False)
    assert sweep.summary(again) == {"done": 4}
    assert {n: (out / n / "metrics.csv").stat().st_mtime_ns for n in GOOD} == stamps
    assert all(r["attempts"] == 1 for r in again["runs"])
    # the directory holds this sweep: another config under an existing name is refused
    with pytest.raises(sweep.SweepError, match="was run with overrides"):
        sweep.run_sweep(dict(spec, overrides={**TINY, "batch_size": 32}), out, progress=False)


def test_run_state(local_sweep, tmp_path):
    out, _, _ = local_sweep
    assert sweep.run_state(out / GOOD[0], 200) == ("done", 200)
    assert sweep.run_state(out / GOOD[0], 400) == ("resume", 200)  # a longer budget continues it
    assert sweep.run_state(tmp_path / "nothing", 200) == ("fresh", 0)
    (tmp_path / "half").mkdir()
    (tmp_path / "half" / "config.json").write_text("{}")  # killed before its first evaluation
    assert sweep.run_state(tmp_path / "half", 200) == ("restart", 0)
    # a finished run whose checkpoints were pruned before shipping stays done: it is not trained again
    pruned = tmp_path / "pruned"
    shutil.copytree(out / GOOD[0], pruned)
    for name in ("checkpoint.pt", "resume.pt"):
        (pruned / name).unlink(missing_ok=True)
    assert sweep.run_state(pruned, 200) == ("done", 200)
    assert sweep.run_state(pruned, 400) == ("restart", 200)  # but nothing to continue a longer budget from


def _ray_sweep(*args, attempts: int = 3, **kwargs):
    """run_sweep on a new local Ray. Ray gives its raylet a fixed 30 s to register; on a loaded machine that can pass
    before it does ("timed out during startup"). Try again, and after ``attempts`` skip, saying why: a Ray that
    cannot start here says nothing of the sweep's code."""
    import ray

    for attempt in range(attempts):
        try:
            return sweep.run_sweep(*args, **kwargs)
        except Exception as exc:
            if "timed out during startup" not in f"{exc} {exc.__cause__} {exc.__context__}":
                raise
            ray.shutdown()
            if attempt == attempts - 1:
                pytest.skip(f"a local Ray could not start on this machine in {attempts} tries: {exc}")


@pytest.mark.slow  # starting a local Ray takes 20-40 s
def test_ray_backend_gives_the_same_results(local_sweep, tmp_path):
    ray = pytest.importorskip("ray", reason='the ray backend needs `pip install "ray[default]"`')
    out, _, _ = local_sweep
    assert not ray.is_initialized()
    # the sweep starts a local Ray with 2 CPUs (what `--backend ray --workers 2` does) and stops it after
    manifest = _ray_sweep(SPEC, tmp_path / "ray", backend="ray", workers=2, progress=False)
    assert not ray.is_initialized()
    assert manifest["backend"]["name"] == "ray" and manifest["backend"]["workers"] == 2
    assert sweep.summary(manifest) == {"done": 4, "failed": 2}
    for name in GOOD:
        assert _metrics_without_wall(tmp_path / "ray" / name) == _metrics_without_wall(out / name), name


def test_resume_after_kill_loses_and_repeats_nothing(tmp_path):
    spec_path, out = tmp_path / "k.json", tmp_path / "k"
    spec = {k: v for k, v in SPEC.items() if k != "configs"}  # one config over three seeds
    spec.update(name="kill", steps=400, seeds=3)
    spec_path.write_text(json.dumps(spec))
    log = (tmp_path / "log").open("w")
    names = ["default_s0", "default_s1", "default_s2"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "hrl_edu.cli", "sweep", str(spec_path), "--out", str(out), "--workers", "1", "--quiet"],
        start_new_session=True, stdout=log, stderr=log,
    )
    try:  # kill it once the first run is done and the second has a checkpoint to resume from
        deadline = time.time() + 900  # a wait, not a speed check: a loaded machine may take long to get there
        while time.time() < deadline and proc.poll() is None:
            try:
                first_done = _runs(json.loads((out / "manifest.json").read_text()))[names[0]]["status"] == "done"
            except (FileNotFoundError, json.JSONDecodeError, KeyError):
                first_done = False
            if first_done and (out / names[1] / "resume.pt").exists():
                break
            time.sleep(0.05)
        assert proc.poll() is None, f"the sweep ended before it could be killed: {(tmp_path / 'log').read_text()[-2000:]}"
        assert time.time() < deadline, "timed out waiting for the first run"
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its worker processes
        proc.wait()
        log.close()
    killed = _runs(json.loads((out / "manifest.json").read_text()))
    assert killed[names[1]]["status"] == "running"  # what a killed sweep leaves
    assert int(sweep.run_state(out / names[1], 400)[1]) < 400
    files = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in (out / names[0]).iterdir() if p.is_file()}
    (out / names[2]).mkdir()  # as if killed before its first evaluation: nothing to resume, so it restarts
    (out / names[2] / "config.json").write_text("{}")

    manifest = sweep.run_sweep(spec_path, out, workers=2, progress=False)
    runs = _runs(manifest)
    assert all(runs[n]["status"] == "done" for n in names)
    assert {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in (out / names[0]).iterdir() if p.is_file()} == files
    assert runs[names[0]]["attempts"] == 1  # not repeated
    assert runs[names[1]]["attempts"] == 2 and runs[names[1]]["resumed_from"] >= 100  # continued, not restarted
    assert runs[names[2]]["resumed_from"] is None and json.loads((out / names[2] / "config.json").read_text())["train"]
    for n in names:
        assert [int(r["env_steps"]) for r in _metrics_without_wall(out / n)] == [100, 200, 300, 400]


# -------------------------------------------------------------------------------------------------
# Bad specs, backends
# -------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"sedds": 3}, "unknown key 'sedds'.*did you mean 'seeds'"),
        ({"algo": "sac-hre"}, "unknown algorithm 'sac-hre'.*sac-her"),
        ({"grid": {}}, "grid is empty"),
        ({"grid": {"lr": []}}, "grid.lr is an empty list"),
        ({"grid": {"lr": 0.001}}, "grid.lr must be a list"),
        ({"seeds": 0}, "seeds: 0 makes no runs"),
        ({"seeds": []}, "seeds is an empty list"),
        ({"steps": 0}, "steps must be a positive integer"),
        ({"configs": []}, "configs is empty"),
        ({"configs": [{"lrr": 0.1}]}, "'lrr' is not a config field of sac-her.*did you mean"),
        ({"overrides": {"seed": 3}}, "'seed' cannot be overridden.*'seeds'"),
        ({"configs": [{"lr": 0.1}, {"lr": 0.1}]}, "configs 0 and 1 are the same"),
        ({"configs": [{"lr": 0.1}], "grid": {"lr": [0.1, 0.2]}}, "lr set by both grid and configs"),
        ({"env": "PointRech-v0"}, "unknown env id"),
        ({"configs": [{"hidden": {"a": 1}}]}, "a value is a number"),
    ],
)
def test_bad_spec_errors_name_the_problem(change, message):
    spec = {**{k: v for k, v in SPEC.items() if k != "configs"}, **change}
    with pytest.raises(sweep.SweepError, match=message):
        sweep.load_spec(spec)


def test_missing_required_key():
    with pytest.raises(sweep.SweepError, match="missing 'steps'"):
        sweep.load_spec({k: v for k, v in SPEC.items() if k != "steps"})


def test_grid_is_a_cartesian_product_crossed_with_configs():
    spec = sweep.load_spec({**SPEC, "seeds": [3, 5], "configs": [{"batch_size": 8}, {"batch_size": 32}],
                            "grid": {"lr": [0.001, 0.0003], "hidden": [[8, 8]]}})
    jobs = spec.jobs()
    assert len(jobs) == 2 * 2 * 1 * 2
    assert jobs[0].name == "batch_size=8_lr=0.001_hidden=8-8_s3"
    assert jobs[0].overrides["hidden"] == "8,8" and jobs[0].overrides["eval_every"] == "100"
    assert [j.seed for j in jobs[:2]] == [3, 5]
    assert len({j.name for j in jobs}) == len(jobs)


def test_env_keys_of_a_config_reach_its_env_and_nothing_else(tmp_path):
    spec = sweep.load_spec({**SPEC, "seeds": 1, "steps": 100, "env_kwargs": {"goal_threshold": 0.2},
                            "configs": [{}, {"env.goal_threshold": 0.5, "env.subgoal_velocity": True}]})
    jobs = spec.jobs()
    assert [j.env_kwargs for j in jobs] == [{"goal_threshold": 0.2}, {"goal_threshold": 0.5, "subgoal_velocity": True}]
    assert all(not any(k.startswith("env.") for k in j.overrides) for j in jobs)
    assert jobs[1].name == "env.goal_threshold=0.5_env.subgoal_velocity=true_s0"
    manifest = sweep.run_sweep(spec, tmp_path / "sw", workers=1, progress=False)
    assert [r["status"] for r in manifest["runs"]] == ["done", "done"]
    made = [json.loads((tmp_path / "sw" / j.name / "config.json").read_text())["env_kwargs"] for j in jobs]
    assert made == [j.env_kwargs for j in jobs]
    assert manifest["runs"][1]["env_kwargs"] == jobs[1].env_kwargs and "env_kwargs" not in manifest["runs"][0]


def test_an_arm_names_its_runs_and_is_not_a_setting():
    spec = sweep.load_spec({**SPEC, "seeds": [0, 1], "configs": [{"arm": "small", "batch_size": 8},
                                                                {"batch_size": 32}]})
    jobs = spec.jobs()
    assert [j.name for j in jobs] == ["small_s0", "small_s1", "batch_size=32_s0", "batch_size=32_s1"]
    assert all("arm" not in j.overrides for j in jobs) and jobs[0].overrides["batch_size"] == "8"


def test_a_bad_env_key_names_its_config():
    with pytest.raises(sweep.SweepError, match=r"config env.no_such_argument=1: env 'PointReach-v0' with env_kwargs"):
        sweep.load_spec({**SPEC, "configs": [{}, {"env.no_such_argument": 1}]})


def test_yaml_and_json_specs(tmp_path, monkeypatch):
    (tmp_path / "s.yaml").write_text("algo: sac-her\nenv: PointReach-v0\nsteps: 200\nseeds: 2\ngrid:\n  lr: [0.001, 0.0003]\n")
    (tmp_path / "s.json").write_text(json.dumps({"algo": "sac-her", "env": "PointReach-v0", "steps": 200, "seeds": 2}))
    if sweep_yaml_available():
        assert [j.name for j in sweep.load_spec(tmp_path / "s.yaml", check=False).jobs()][:2] == ["lr=0.001_s0", "lr=0.001_s1"]
    monkeypatch.setitem(sys.modules, "yaml", None)  # without PyYAML: JSON works, YAML says what to install
    assert sweep.load_spec(tmp_path / "s.json", check=False).name == "s"
    with pytest.raises(sweep.SweepError, match="pip install pyyaml"):
        sweep.load_spec(tmp_path / "s.yaml", check=False)
    with pytest.raises(sweep.SweepError, match="does not exist"):
        sweep.load_spec(tmp_path / "nope.yaml")


def sweep_yaml_available():
    try:
        import yaml  # noqa: F401
    except ImportError:
        return False
    return True


def test_ray_missing_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(sweep.SweepError, match=r'pip install "ray\[default\]"'):
        sweep.run_sweep(SPEC, tmp_path / "r", backend="ray", progress=False)


def test_dead_ray_address_fails_fast(tmp_path):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    t = time.perf_counter()
    with pytest.raises(sweep.SweepError, match="does not answer"):
        sweep.check_ray_address(f"127.0.0.1:{port}")
    with pytest.raises(sweep.SweepError, match="does not answer"):
        sweep.check_ray_address(f"ray://127.0.0.1:{port}")
    assert time.perf_counter() - t < 8
    with pytest.raises(sweep.SweepError, match="is not HOST:PORT"):
        sweep.check_ray_address("127.0.0.1:http")


def test_cli_sweep_errors(tmp_path, capsys):
    from hrl_edu import cli

    (tmp_path / "bad.json").write_text(json.dumps({**SPEC, "seeds": 0}))
    assert cli.main(["sweep", str(tmp_path / "bad.json"), "--out", str(tmp_path / "o")]) == 2
    assert "seeds: 0 makes no runs" in capsys.readouterr().err
    (tmp_path / "ok.json").write_text(json.dumps(SPEC))
    assert cli.main(["sweep", str(tmp_path / "ok.json"), "--out", str(tmp_path / "o"), "--address", "x:1"]) == 2
    assert "--address is for --backend ray" in capsys.readouterr().err


def test_second_sweep_in_the_same_directory_is_refused(tmp_path):
    out = tmp_path / "busy"
    out.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        (out / ".sweep.lock").write_text(json.dumps({"pid": holder.pid, "host": socket.gethostname()}))
        with pytest.raises(sweep.SweepError, match=f"another sweep \\(pid {holder.pid}\\)"):
            sweep.run_sweep(SPEC, out, progress=False)
    finally:
        holder.kill()
        holder.wait()


# -------------------------------------------------------------------------------------------------
# The report
# -------------------------------------------------------------------------------------------------


def test_bootstrap_ci():
    assert math.isnan(report.bootstrap_ci([0.5])[0]) and math.isnan(report.bootstrap_ci([])[1])
    assert report.bootstrap_ci([0.7, 0.7, 0.7]) == pytest.approx((0.7, 0.7))
    v = [0.8, 0.9, 1.0, 0.6]
    assert report.bootstrap_ci(v, seed=3) == report.bootstrap_ci(v, seed=3)  # seeded
    lo, hi = report.bootstrap_ci(v, n_boot=20_000, seed=0)
    assert min(v) <= lo < np.mean(v) < hi <= max(v)
    lo90, hi90 = report.bootstrap_ci(v, n_boot=20_000, seed=0, level=0.9)
    assert lo <= lo90 and hi90 <= hi
    x = np.random.default_rng(0).normal(5.0, 2.0, 400)  # large n: close to mean +- 1.96 s / sqrt(n)
    lo, hi = report.bootstrap_ci(x, n_boot=5000, seed=1)
    half = 1.96 * x.std(ddof=1) / np.sqrt(len(x))
    assert abs(lo - (x.mean() - half)) < 0.1 * half and abs(hi - (x.mean() + half)) < 0.1 * half
    assert report.bootstrap_ci([1.0, float("nan"), 1.0]) == pytest.approx((1.0, 1.0))
    with pytest.raises(ValueError, match="level"):
        report.bootstrap_ci(v, level=95)


def test_bootstrap_diff_ci():
    a, b = [0.5, 0.6, 0.7], [0.1, 0.2, 0.3]
    lo, hi = report.bootstrap_diff_ci(a, b, seed=0)
    assert 0.2 <= lo < 0.4 < hi <= 0.6  # the difference of means is 0.4; the interval stays within the extremes
    assert report.bootstrap_diff_ci(a, b, seed=5) == report.bootstrap_diff_ci(a, b, seed=5)
    lo, hi = report.bootstrap_diff_ci(a, a)
    assert lo < 0 < hi
    x = np.random.default_rng(0).normal(1.0, 1.0, 300)
    y = np.random.default_rng(1).normal(0.0, 1.0, 300)  # large n: close to the normal interval
    lo, hi = report.bootstrap_diff_ci(x, y, n_boot=5000)
    half = 1.96 * np.sqrt(x.var(ddof=1) / 300 + y.var(ddof=1) / 300)
    d = x.mean() - y.mean()
    assert abs(lo - (d - half)) < 0.15 * half and abs(hi - (d + half)) < 0.15 * half
    assert math.isnan(report.bootstrap_diff_ci([1.0], b)[0])
    with pytest.raises(ValueError, match="level"):
        report.bootstrap_diff_ci(a, b, level=2)


def test_steps_to_threshold():
    xs = [100, 200, 300, 400]
    assert report.steps_to_threshold(xs, [0.1, 0.95, 0.5, 1.0], 0.9) == 200  # the first crossing
    assert report.steps_to_threshold(xs, [0.1, 0.9, 0.5, 1.0], 0.9) == 200  # >= counts
    assert math.isnan(report.steps_to_threshold(xs, [0.1, 0.2, 0.5, 0.89], 0.9))
    assert math.isnan(report.steps_to_threshold([], [], 0.9))
    with pytest.raises(ValueError, match="same length"):
        report.steps_to_threshold(xs, [0.1], 0.9)
    assert report.censored_median([100, float("nan"), 300]) == 300
    assert math.isnan(report.censored_median([100, float("nan"), float("nan")]))


def _fake_run(root, name, seed, lr, rows, eval_every=100, total=300):
    d = root / name
    d.mkdir(parents=True)
    (d / "config.json").write_text(json.dumps({
        "train": {"algo": "sac-her", "env_id": "hrl_edu/PointReach-v0", "seed": seed, "eval_every": eval_every,
                  "total_steps": total},
        "sections": {"sac": {"lr": lr, "hidden": [16, 16]}},
        "commit": f"abc{seed}", "command": f"hrl-edu train ... --seed {seed}",
    }))
    with (d / "metrics.csv").open("w") as fh:
        fh.write("env_steps,episodes,eval_success_rate,eval_return,wall_s\n")
        for i, (steps, succ) in enumerate(rows):
            fh.write(f"{steps},{i + 1},{succ},{-50 * (1 - succ)},{i * 0.5 + seed}\n")
    return d


def test_report_statistics_on_synthetic_runs(tmp_path):
    fast = {0: [0.2, 0.9, 1.0], 1: [0.4, 0.8, 0.9], 2: [0.0, 1.0, 0.8]}
    slow = {0: [0.0, 0.1, 0.5], 1: [0.1, 0.3, 0.95]}
    for s, ys in fast.items():
        _fake_run(tmp_path, f"fast_s{s}", s, 0.001, list(zip([100, 200, 300], ys, strict=True)))
    for s, ys in slow.items():
        _fake_run(tmp_path / "nested", f"slow_s{s}", s, 0.0003, list(zip([100, 200, 300], ys, strict=True)))
    res = report.report(tmp_path, out=tmp_path / "rep", n_boot=2000, seed=7)

    assert set(res["groups"]) == {"lr=0.001", "lr=0.0003"}  # labelled by what differs; seed and commit ignored
    assert [d.name for d in res["groups"]["lr=0.001"]] == ["fast_s0", "fast_s1", "fast_s2"]
    with (tmp_path / "rep" / "report.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 * 2 * 3  # groups x metrics x budgets
    for label, runs in (("lr=0.001", fast), ("lr=0.0003", slow)):
        for j, steps in enumerate([100, 200, 300]):
            vals = [ys[j] for ys in runs.values()]
            row = next(r for r in rows if r["group"] == label and r["metric"] == "eval_success_rate"
                       and int(r["env_steps"]) == steps)
            assert int(row["n"]) == len(vals)
            assert float(row["mean"]) == pytest.approx(np.mean(vals))
            assert float(row["std"]) == pytest.approx(np.std(vals, ddof=1))
            lo, hi = report.bootstrap_ci(vals, n_boot=2000, seed=7)
            assert (float(row["ci_low"]), float(row["ci_high"])) == pytest.approx((lo, hi))
    with (tmp_path / "rep" / "steps_to_threshold.csv").open() as fh:
        thr = {r["run"]: r["env_steps"] for r in csv.DictReader(fh)}
    assert thr == {"fast_s0": "200", "fast_s1": "300", "fast_s2": "200", "nested/slow_s0": "", "nested/slow_s1": "300"}
    summary = {s["group"]: s for s in res["summary"]}
    assert summary["lr=0.001"]["median_steps_to_threshold"] == 200 and summary["lr=0.001"]["reached"] == 3
    assert math.isnan(summary["lr=0.0003"]["median_steps_to_threshold"])  # half never got there
    for metric in ("eval_success_rate", "eval_return"):
        for ext in ("png", "svg"):
            assert (tmp_path / "rep" / f"curves_{metric}.{ext}").stat().st_size > 1000
    assert "lr=0.001" in report.format_summary(res, 0.9)


def test_group_labels_name_what_differs(tmp_path):
    a = _fake_run(tmp_path, "a_s0", 0, 0.001, [(100, 0.5)])
    b = _fake_run(tmp_path, "b_s0", 0, 0.001, [(100, 0.5)])
    cfg = json.loads((b / "config.json").read_text())
    cfg["train"]["algo"], cfg["sections"] = "ddpg-her", {"ddpg": {"actor_lr": 0.001, "hidden": [8]}}
    (b / "config.json").write_text(json.dumps(cfg))
    assert set(report.group_runs([a, b])) == {"algo=sac-her", "algo=ddpg-her"}  # not every field of both sections
    assert list(report.group_runs([a])) == ["sac-her PointReach-v0"]


def test_report_puts_uneven_evaluations_at_their_budgets(tmp_path):
    _fake_run(tmp_path, "a_s0", 0, 0.001, [(100, 0.1), (210, 0.5), (300, 1.0)])
    _fake_run(tmp_path, "a_s1", 1, 0.001, [(120, 0.3), (200, 0.7), (330, 0.8)], total=300)
    xs, ys, exact = report.align(sorted(tmp_path.iterdir()), "eval_success_rate")
    assert not exact and list(xs) == [100, 200, 300]
    assert ys.tolist() == [[0.1, 0.5, 1.0], [0.3, 0.7, 0.8]]
    res = report.report(tmp_path, n_boot=100)
    assert (tmp_path / "curves_eval_success_rate.png").exists() and len(res["rows"]) == 2 * 3


def test_report_on_a_sweep_skips_failed_runs(local_sweep, tmp_path):
    out, _, _ = local_sweep
    res = report.report(out, out=tmp_path, n_boot=200, plots=False)
    assert set(res["groups"]) == {"n_sampled_goal=4", "n_sampled_goal=0"}
    assert all(len(d) == 2 for d in res["groups"].values())


def test_cli_report(tmp_path, capsys):
    from hrl_edu import cli

    for s in (0, 1):
        _fake_run(tmp_path / "runs", f"x_s{s}", s, 0.001, [(100, 0.5), (200, 1.0)], total=200)
    assert cli.main(["report", str(tmp_path / "runs"), "--n-boot", "100", "--no-plots"]) == 0
    text = capsys.readouterr().out
    assert "sac-her PointReach-v0" in text and "report.csv" in text
    assert cli.main(["report", str(tmp_path / "empty_nope")]) == 2


# -------------------------------------------------------------------------------------------------
# A run whose process dies
# -------------------------------------------------------------------------------------------------

#: a PointReach whose reset with seed 1 kills its process (what an out-of-memory kill looks like to the sweep) while
#: the run of seed 0 is training: seed 0's first reset waits until seed 1 is dying. Installed as sitecustomize so
#: that every worker process, spawned or Ray's, registers it at start-up.
_CRASH_MODULE = '''
import os
import time

import gymnasium

MARKS = os.environ.get("HRL_EDU_TEST_MARKS", "")


def _make(**kwargs):
    from hrl_edu.envs.point import PointReachEnv

    class DiesOnSeedOne(PointReachEnv):
        def reset(self, *, seed=None, options=None):
            if seed == 1:
                open(os.path.join(MARKS, "dying"), "w").close()
                os._exit(3)
            if seed == 0 and MARKS:
                start = time.time()
                while not os.path.exists(os.path.join(MARKS, "dying")) and time.time() - start < 120:
                    time.sleep(0.05)
                time.sleep(1.0)  # seed 1's process is gone by now; this run is still in flight
            return super().reset(seed=seed, options=options)

    return DiesOnSeedOne(**kwargs)


gymnasium.register("crashtest/DiesOnSeedOne-v0", entry_point=_make, max_episode_steps=50)
'''


@pytest.fixture
def dying_env(tmp_path, monkeypatch):
    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(_CRASH_MODULE)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(site), *filter(None, [os.environ.get("PYTHONPATH")])]))
    (tmp_path / "marks").mkdir()
    monkeypatch.setenv("HRL_EDU_TEST_MARKS", str(tmp_path / "marks"))
    sys.path.insert(0, str(site))
    import gymnasium

    if "crashtest/DiesOnSeedOne-v0" not in gymnasium.registry:
        exec(_CRASH_MODULE, {})  # the sweep's own process checks the spec with the env
    yield {**{k: v for k, v in SPEC.items() if k != "configs"}, "name": "dies", "env": "crashtest/DiesOnSeedOne-v0",
           "steps": 300, "seeds": [0, 1, 2]}
    sys.path.remove(str(site))


def _check_death_recorded(manifest, out, how, steps):
    runs = _runs(manifest)
    assert runs["default_s1"]["status"] == "failed", runs["default_s1"]
    assert how in runs["default_s1"]["error"], runs["default_s1"]["error"]
    for name in ("default_s0", "default_s2"):  # the others finish, in the same sweep
        assert runs[name]["status"] == "done", runs[name]
        assert [int(r["env_steps"]) for r in _metrics_without_wall(out / name)] == list(range(100, steps + 1, 100))
    assert json.loads((out / "manifest.json").read_text())["runs"] == manifest["runs"]


def test_local_worker_that_dies_is_recorded_and_the_others_finish(dying_env, tmp_path):
    out = tmp_path / "local_dies"
    manifest = sweep.run_sweep(dying_env, out, backend="local", workers=2, progress=False)
    _check_death_recorded(manifest, out, "the worker process died", 300)


def test_ray_worker_that_dies_is_recorded_and_the_others_finish(dying_env, tmp_path):
    pytest.importorskip("ray", reason='the ray backend needs `pip install "ray[default]"`')
    out = tmp_path / "ray_dies"
    # Ray's tasks are separate processes either way; a short run keeps this test quick on a loaded machine
    manifest = _ray_sweep({**dying_env, "steps": 100}, out, backend="ray", workers=2, progress=False)
    _check_death_recorded(manifest, out, "Ray task failed", 100)
