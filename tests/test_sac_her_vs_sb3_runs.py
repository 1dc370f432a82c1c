"""experiments/sac_her_vs_sb3's script writes every run as a run directory the experiments module scores."""

import importlib.util
import json

import pytest

from hrl_edu import experiments
from hrl_edu.runs import read_metrics

SCRIPT = experiments.EXPERIMENTS / "sac_her_vs_sb3" / "bench_sac_her_vs_sb3.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_sac_her_vs_sb3", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)   # stable-baselines3 is imported only where a run needs it
    return mod


def _run(lib, seed, success):
    return {"lib": lib, "env": "hrl_edu/PointReach-v0", "seed": seed, "steps": 3000, "train_s": 9.0,
            "overrides": {"hidden": "64,64"},
            "rows": [{"env_steps": 1000 * (i + 1), "success": s, "return": -50 * (1 - s), "train_s": 3.0 * (i + 1)}
                     for i, s in enumerate(success)]}


def test_an_invocations_json_becomes_run_directories_the_protocol_reads(bench, tmp_path):
    meta = {"command": "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --seeds 2", "commit": "abc123",
            "dirty_files": ["M hrl_edu/sac.py"], "date": "2026-12-18T15:34:06+00:00", "defaults": "matched",
            "runs": [_run("hrl-edu readable", 0, [0.0, 0.5, 1.0]), _run("SB3", 0, [0.0, 0.2, 0.4]),
                     _run("hrl-edu readable", 1, [0.1, 0.6, 0.8])]}
    path = tmp_path / "sac_her_vs_sb3_PointReach-v0_20261218-153406.json"
    path.write_text(json.dumps(meta))
    (root,) = bench.to_runs([str(path)], tmp_path / "out")
    assert root.name == "PointReach-v0_20261218-153406"
    assert sorted(p.name for p in root.iterdir()) == ["SB3_s0", "hrl-edu-readable_s0", "hrl-edu-readable_s1"]
    cfg = json.loads((root / "SB3_s0" / "config.json").read_text())
    assert cfg["command"] == meta["command"] and cfg["commit"] == "abc123-dirty" and cfg["library"] == "SB3"
    score = experiments.score_run(root / "hrl-edu-readable_s0", "eval_success_rate", budget=3000, last=2)
    assert score.complete and score.seed == 0 and score.commit == "abc123-dirty"
    assert score.sustained == pytest.approx(0.75) and score.mean == pytest.approx(0.5)
    short = experiments.score_run(root / "SB3_s0", "eval_success_rate", budget=4000, last=2)
    assert not short.complete   # its last evaluation is short of a larger budget


def test_the_shipped_runs_match_their_json(bench):
    """The run directories in data/ hold exactly the evaluations their invocation's JSON recorded."""
    data = experiments.ROOT / "data" / "sac_her_vs_sb3"
    jsons = sorted(data.glob("sac_her_vs_sb3_*.json"))
    assert jsons
    for path in jsons:
        recorded = json.loads(path.read_text())
        envs = {r["env"] for r in recorded["runs"]}
        for r in recorded["runs"]:
            run = bench.runs_root(data, path.stem, r["env"], len(envs)) / f"{r['lib'].replace(' ', '-')}_s{r['seed']}"
            rows = read_metrics(run)
            assert [x["env_steps"] for x in rows] == [x["env_steps"] for x in r["rows"]], run
            assert [x["eval_success_rate"] for x in rows] == [x["success"] for x in r["rows"]], run
