"""HAC's `tuned` preset (the learnability runs of tutorial 04): its values, and the shipped runs that used it."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from hrl_edu import runs
from hrl_edu import train as train_mod

DATA = Path(__file__).resolve().parent.parent / "data"
MANIFEST = json.loads((DATA / "manifest.json").read_text())["entries"]
#: the learnability entries; a "superseded" one was made with an earlier tuned preset and says so
LEARN = [e for e in MANIFEST if e["name"].startswith("learn_") and "superseded" not in e]


def _spec():
    return train_mod.ALGORITHMS["hac"]


@pytest.mark.parametrize(
    "task, scales, updates, noise",
    [("UR5Reacher-v0", (25, 25), 300, (0.1, 0.1)), ("CausalDependency-v0", (10, 5), 20, (0.2, 0.2)),
     ("AntReacher-v0", (20, 25), 100, (0.2, 0.2))],
)
def test_tuned_preset_values(task, scales, updates, noise):
    env = train_mod.make_env(task)
    s = _spec().defaults(env, "tuned")
    h = s["hac"]
    assert (h.levels, h.time_scales, h.updates_per_episode, h.batch_size) == (2, scales, updates, 256)
    assert (h.atomic_noise, h.subgoal_noise) == noise
    assert s["ddpg"].use_target_networks  # kept from hrl-edu's default, unlike levy / chac
    assert s["ddpg"].normalise_inputs == (task == "CausalDependency-v0")  # measured to matter there
    env.close()


def test_learn_entries_are_shipped():
    assert {e["name"] for e in LEARN} == {"learn_ur5", "learn_causal", "learn_ant"}
    superseded = [e for e in MANIFEST if "superseded" in e and e["name"].startswith("learn_")]
    assert superseded and all(e["superseded"].startswith("made with --preset tuned before") for e in superseded)


@pytest.mark.parametrize("entry", LEARN, ids=lambda e: e["name"])
def test_shipped_runs_used_the_tuned_preset(entry):
    """Each run's config.json holds exactly what `--preset tuned` gives today (plus only train-loop --set fields)."""
    spec = _spec()
    assert entry["preset"] == "tuned"
    for rel, command in zip(entry["runs"], entry["commands"], strict=True):
        data = json.loads((DATA / rel / "config.json").read_text())
        assert data["preset"] == "tuned" and "--preset tuned" in command
        env = train_mod.make_env(data["train"]["env_id"])
        tuned = spec.defaults(env, "tuned")
        want = json.loads(json.dumps(runs.sections_to_json(tuned)))  # tuples -> lists
        env.close()
        for section, fields in want.items():
            got = data["sections"][section]
            fresh = json.loads(json.dumps(dataclasses.asdict(type(tuned[section])())))
            for key, value in fields.items():
                # a field added after the run was made must sit at its default in the preset
                expected = got[key] if key in got else fresh[key]
                assert value == expected, f"{rel}: {section}.{key} is {expected!r} in the run, {value!r} in tuned"
        assert data["train"]["total_steps"] == entry["env_steps"]
