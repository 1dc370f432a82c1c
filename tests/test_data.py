"""data/: every manifest entry loads, and its checkpoints still perform as the manifest says."""

import json
from pathlib import Path

import pytest

from hrl_edu import train

DATA = Path(__file__).resolve().parent.parent / "data"
MANIFEST = json.loads((DATA / "manifest.json").read_text())["entries"] if (DATA / "manifest.json").exists() else []
#: re-evaluated greedy success may differ from the manifest by at most this (float noise across machines)
TOLERANCE = 0.1
FIELDS = {"name", "algorithm", "env", "preset", "seeds", "env_steps", "final_greedy_success", "runs", "commands",
          "commit", "date"}


def test_manifest_exists_and_is_complete():
    assert MANIFEST, "data/manifest.json is missing or empty"
    for entry in MANIFEST:
        assert FIELDS <= set(entry), f"{entry.get('name')}: missing {sorted(FIELDS - set(entry))}"
        assert len(entry["runs"]) == len(entry["seeds"]) == len(entry["commands"])


def test_data_is_small():
    total = sum(p.stat().st_size for p in DATA.rglob("*") if p.is_file())
    assert total < 50 * 2**20, f"data/ holds {total / 2**20:.1f} MB; keep it under 50 MB"
    assert not list(DATA.rglob("resume.pt")), "resume.pt (replay buffers) must not be shipped in data/"


@pytest.mark.parametrize("entry", MANIFEST, ids=lambda e: e["name"])
def test_checkpoints_reproduce_their_success(entry):
    for seed, rel in zip(entry["seeds"], entry["runs"], strict=True):
        run = train.load_run(DATA / rel)
        env = run.make_env()
        got = train.evaluate(run.agent, env, run.train_cfg.eval_episodes, run.train_cfg.eval_seed)["eval_success_rate"]
        env.close()
        want = entry["final_greedy_success"][str(seed)]
        assert abs(got - want) <= TOLERANCE, f"{rel}: re-evaluated success {got:.2f}, manifest says {want:.2f}"
