"""Damaged run directories and non-finite settings: each gives an error naming the file or the field."""

import shutil
import subprocess
import sys

import pytest
import torch

from hrl_edu import train

TINY = {"hidden": "16,16", "learning_starts": "50", "batch_size": "16", "eval_episodes": "1", "eval_every": "100",
        "buffer_size": "1000"}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A two-evaluation sac-her run (copied per test before it is damaged)."""
    out = tmp_path_factory.mktemp("runs") / "run"
    return train.train("sac-her", "PointReach-v0", steps=200, seed=0, out=out, overrides=TINY, progress=False)


@pytest.fixture
def copy(run_dir, tmp_path):
    return shutil.copytree(run_dir, tmp_path / "run")


def _resume(out, steps=300):
    return train.train("sac-her", "PointReach-v0", steps=steps, out=out, resume=True, progress=False)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "hrl_edu.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def _truncate(path, keep=0.5):
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])


# -- corrupt files on --resume and on eval ------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["resume.pt", "checkpoint.pt"])
def test_truncated_torch_file_on_resume_names_it(copy, name):
    _truncate(copy / name)
    with pytest.raises(ValueError, match=rf"{name} could not be loaded .*corrupt or truncated"):
        _resume(copy)


def test_resume_pt_of_another_kind_names_the_missing_fields(copy):
    torch.save({"agent": {}}, copy / "resume.pt")
    with pytest.raises(ValueError, match=r"resume.pt has no env_steps, episodes, .*not a resume.pt written by hrl-edu"):
        _resume(copy)


@pytest.mark.parametrize("text, match", [
    ('{"train": {"algo": "sac-her", ', r"config.json is not valid JSON .*corrupt"),
    ('{"sections": {}}', r"config.json is not a valid hrl-edu config: it has no field 'train'"),
    ('{"train": {"algo": "sac-her", "lr": 1}, "sections": {}}', r"config.json is not a valid hrl-edu config: .*lr"),
])
def test_corrupt_config_json_on_resume_and_eval(copy, text, match):
    (copy / "config.json").write_text(text)
    with pytest.raises(ValueError, match=match):
        _resume(copy)
    with pytest.raises(ValueError, match=match):
        train.load_run(copy)
    if "JSON" not in match:
        return
    res = _cli("eval", copy, "--episodes", "1")
    assert res.returncode == 2 and "config.json" in res.stderr and "Traceback" not in res.stderr, res.stderr


def test_corrupt_metrics_cell_is_named_with_line_and_column(copy):
    lines = (copy / "metrics.csv").read_text().splitlines()
    header = lines[0].split(",")
    cells = lines[2].split(",")
    cells[header.index("eval_return")] = "-3.1x"
    (copy / "metrics.csv").write_text("\n".join([*lines[:2], ",".join(cells)]) + "\n")
    with pytest.raises(ValueError, match=r"metrics.csv, line 3, column 'eval_return': '-3.1x' is not a number"):
        train.read_metrics(copy)
    with pytest.raises(ValueError, match=r"metrics.csv, line 3"):
        _resume(copy)


def test_truncated_metrics_row_is_an_error_not_nan(copy):
    text = (copy / "metrics.csv").read_text()
    (copy / "metrics.csv").write_text(text[: len(text) - len(text.splitlines()[-1]) // 2 - 1] + "\n")
    with pytest.raises(ValueError, match=r"metrics.csv, line 3: \d+ cells, the header has \d+ \(a truncated"):
        train.read_metrics(copy)
    res = _cli("train", "sac-her", "PointReach-v0", "--out", copy, "--resume", "--steps", "300", "--quiet")
    assert res.returncode == 2 and "metrics.csv, line 3" in res.stderr and "Traceback" not in res.stderr, res.stderr


def test_binary_garbage_metrics_is_named(copy):
    (copy / "metrics.csv").write_bytes(b"\x80\x81\xff" * 50)
    with pytest.raises(ValueError, match="metrics.csv"):
        train.read_metrics(copy)


def test_kill_between_the_two_saves_of_an_evaluation_is_detected(copy, run_dir, tmp_path):
    # the state a kill between checkpoint.pt and resume.pt leaves: checkpoint at 200 steps, resume.pt at 100
    early = train.train("sac-her", "PointReach-v0", steps=100, seed=0, out=tmp_path / "early", overrides=TINY,
                        progress=False)
    shutil.copy(early / "resume.pt", copy / "resume.pt")
    with pytest.raises(train.InconsistentResume, match=r"checkpoint.pt is at 200 env steps but resume.pt at 100"):
        _resume(copy)
    # the way out the message names: a warm restart from the checkpoint
    train.train("sac-her", "PointReach-v0", steps=300, out=copy, resume="warm", progress=False)
    assert [r["env_steps"] for r in train.read_metrics(copy)] == [100, 200, 300]


def test_warm_restart_of_a_directory_without_resume_pt_still_continues(copy):
    (copy / "resume.pt").unlink()
    train.train("sac-her", "PointReach-v0", steps=300, out=copy, resume="warm", progress=False)
    assert [r["env_steps"] for r in train.read_metrics(copy)] == [100, 200, 300]


# -- non-finite settings ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("key, value, match", [
    ("lr", "nan", r"--set lr=nan: expected a finite number \(the field is a float\), got 'nan'"),
    ("ddpg.actor_lr", "-inf", r"--set ddpg.actor_lr=-inf: expected a finite number"),
    ("batch_size", "inf", r"--set batch_size=inf: expected an integer \(the field is an int\), got 'inf'"),
    ("eval_every", "inf", r"--set eval_every=inf: expected an integer"),
    ("eval_every", "1e400", r"--set eval_every=1e400: expected an integer"),
    ("hidden", "64,nan", r"--set hidden=64,nan: expected comma-separated int values"),
])
def test_non_finite_settings_are_refused(tmp_path, key, value, match):
    algo = "ddpg-her" if key.startswith("ddpg.") else "sac-her"
    with pytest.raises(ValueError, match=match):
        train.train(algo, "PointReach-v0", steps=10, out=tmp_path / "x", overrides={key: value})
    assert not (tmp_path / "x").exists()


def test_non_finite_setting_on_the_cli_exits_2(tmp_path):
    res = _cli("train", "sac-her", "PointReach-v0", "--steps", "10", "--out", tmp_path / "x", "--quiet",
               "--set", "lr=nan")
    assert res.returncode == 2 and "--set lr=nan: expected a finite number" in res.stderr, res.stderr


def test_a_sweep_continues_a_run_stopped_between_the_two_saves_warm(copy, tmp_path):
    import json

    from hrl_edu import sweep

    early = train.train("sac-her", "PointReach-v0", steps=100, seed=0, out=tmp_path / "early", overrides=TINY,
                        progress=False)
    shutil.copy(early / "resume.pt", copy / "resume.pt")
    result = sweep.run_job({"out": str(copy), "algo": "sac-her", "env": "PointReach-v0", "steps": 300, "seed": 0,
                            "overrides": {}, "env_kwargs": {}, "preset": None, "mode": "resume"})
    assert result["status"] == "done", result["error"]
    assert [r["env_steps"] for r in train.read_metrics(copy)] == [100, 200, 300]
    assert json.loads((copy / "config.json").read_text())["warm_restarts"][0]["env_steps"] == 200
