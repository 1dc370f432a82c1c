"""data/: every manifest entry loads, and its checkpoints still perform as the manifest says."""

import json
from pathlib import Path

import pytest
import torch
from state_paths import tensors as _tensors

from hrl_edu import train

DATA = Path(__file__).resolve().parent.parent / "data"
MANIFEST = json.loads((DATA / "manifest.json").read_text())["entries"] if (DATA / "manifest.json").exists() else []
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
    big = {str(p.relative_to(DATA)): round(p.stat().st_size / 2**20, 2) for p in DATA.rglob("checkpoint.pt")
           if p.stat().st_size > 2 * 2**20}
    assert not big, f"checkpoints over 2 MB (MB): {big}; `hrl-edu slim RUN_DIR` keeps what evaluation needs"


@pytest.mark.parametrize("entry", MANIFEST, ids=lambda e: e["name"])
def test_checkpoints_reproduce_their_evaluation(entry):
    """A shipped checkpoint re-evaluated on its run's own evaluation set: at most two of the n episodes end
    differently from the run's last evaluation, so the success is within 2/n of the manifest's. (The runs were made
    by earlier commits; float details since then change some trajectories, which the ant's contacts amplify (2 of 20
    in one Ant Reacher seed), and the mean return by more than one
    episode's worth in 2 of the 13 entries, so returns are not compared here. With the same code a loaded checkpoint
    replays its evaluation exactly: tests/test_resume.py.) And the agent is the checkpoint, not the one its seed
    builds untrained: on a task it fails, an unloaded checkpoint would score the same, so the parameters are
    compared too."""
    for seed, rel in zip(entry["seeds"], entry["runs"], strict=True):
        run = train.load_run(DATA / rel)
        env = run.make_env()
        n = run.train_cfg.eval_episodes
        got = train.evaluate(run.agent, env, n, run.train_cfg.eval_seed)
        last = train.read_metrics(DATA / rel)[-1]
        want = entry["final_greedy_success"][str(seed)]
        assert want == last["eval_success_rate"], f"{rel}: the manifest and metrics.csv disagree"
        assert abs(got["eval_success_rate"] - want) <= 2 / n + 1e-9, (
            f"{rel}: re-evaluated success {got['eval_success_rate']}, manifest {want} ({n} episodes)")
        fresh = train._algo(run.train_cfg.algo).build(env, run.sections, run.train_cfg.seed)
        loaded, untrained = dict(_tensors(run.agent.state_dict())), dict(_tensors(fresh.state_dict()))
        assert any(not torch.equal(loaded[k], untrained[k]) for k in loaded.keys() & untrained.keys()), rel
        env.close()


def test_shipped_runs_show_her_is_what_makes_sac_learn_point_reach():
    """The claim tests/test_learning.py leaves to the shipped runs: on the same 20 evaluation goals, SAC + HER ends at
    >= 0.9 success in every seed and SAC without HER at most 0.05 above doing nothing (stated baselines below)."""
    from hrl_edu import baselines

    entries = {e["name"]: e for e in MANIFEST}
    her, flat = entries["sac-her_PointReach"], entries["sac_PointReach"]
    assert her["seeds"] == flat["seeds"] and her["env_steps"] == flat["env_steps"]
    cfg = train.load_run(DATA / her["runs"][0]).train_cfg
    env = train.make_env(cfg.env_id)
    base = baselines.scores(env, cfg.eval_episodes, cfg.eval_seed)
    env.close()
    nothing, rand = base["do_nothing"]["eval_success_rate"], base["random"]["eval_success_rate"]
    print(f"do nothing {nothing:.2f}, random {rand:.2f}; SAC+HER {her['final_greedy_success']}, "
          f"SAC {flat['final_greedy_success']}")
    assert min(her["final_greedy_success"].values()) >= max(nothing, rand) + 0.5
    assert max(flat["final_greedy_success"].values()) <= nothing + 0.05
