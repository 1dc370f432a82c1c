"""Recipes (hrl_edu.recipes): each one trains by name, is the set-up its runs measured, and is listed with the
sustained score computed from those runs."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from hrl_edu import algorithms, cli, recipes
from hrl_edu.agent import TrainConfig, apply_overrides, make_env

ROOT = Path(__file__).resolve().parent.parent


def _rows(*success, step=1000):
    return [{"env_steps": step * (i + 1), "eval_success_rate": s} for i, s in enumerate(success)]


def test_the_sustained_score_is_the_mean_of_the_last_three_evaluations():
    assert recipes.sustained_score(_rows(0.0, 0.0, 1.0, 0.4, 0.6, 0.8)) == pytest.approx(0.6)
    assert recipes.sustained_score(_rows(0.5, 1.0)) == pytest.approx(0.75)  # fewer than three: all of them
    with pytest.raises(ValueError, match="no evaluation"):
        recipes.sustained_score([])


def test_a_run_cut_short_is_listed_but_not_scored():
    out = recipes.summarise_runs({"a_s0": _rows(0.0, 1.0, 1.0, 1.0), "a_s1": _rows(1.0, 1.0)}, budget=4000)
    assert out["scores"] == {"a_s0": 1.0} and out["seeds"] == 1 and out["cut_short"] == {"a_s1": 2000}
    assert recipes.summarise_runs({"a_s1": _rows(1.0)}, budget=4000)["mean"] is None


def test_a_bad_recipe_name_or_key_is_refused(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match="unknown recipe 'nope'; allowed: .*ant_reacher"):
        recipes.load("nope")
    (tmp_path / "bad.yaml").write_text("what: x\nalgo: hac\nenv: PointReach-v0\nsteps: 10\nmeasured: {data: d, "
                                       "config: c}\nenv_kwarg: {}\n")
    monkeypatch.setattr(recipes, "RECIPE_DIR", tmp_path)
    with pytest.raises(ValueError, match=r"recipe bad: unknown keys \['env_kwarg'\]"):
        recipes.load("bad")


def test_train_refuses_a_recipe_with_an_algorithm_or_no_algorithm(capsys):
    assert cli.main(["train", "hac", "--recipe", "causal", "--out", "x"]) == 2
    assert cli.main(["train", "--out", "x"]) == 2
    assert "--recipe causal names the algorithm" in capsys.readouterr().err


@pytest.mark.parametrize("name", recipes.names())
def test_each_recipe_is_the_set_up_its_runs_measured(name):
    """The recipe's config sections equal those in each measured run's config.json, field for field."""
    r = recipes.load(name)
    dirs = recipes.run_dirs(r, ROOT)
    assert dirs, f"recipe {name}: no runs {r.measured['config']}_s* in {r.measured['data']}"
    kw = recipes.train_kwargs(name)
    spec = algorithms.lookup(r.algo)
    env = make_env(r.env, **kw["env_kwargs"])
    sections = spec.defaults(env, kw["preset"])
    train_cfg = TrainConfig(algo=r.algo, env_id=r.env, **spec.train_defaults)
    apply_overrides(sections, train_cfg, kw["overrides"])
    env.close()
    mine = {"train": dataclasses.asdict(train_cfg), **{k: dataclasses.asdict(v) for k, v in sections.items()}}
    mine = json.loads(json.dumps(mine))  # tuples as lists, as config.json has them
    for run in dirs:
        saved = json.loads((run / "config.json").read_text())
        assert saved["train"]["algo"] == r.algo and saved["train"]["env_id"].split("/")[-1] == r.env
        assert saved["train"]["total_steps"] == r.steps, f"{run}: budget {saved['train']['total_steps']}"
        assert saved.get("env_kwargs", {}) == kw["env_kwargs"] and saved.get("preset") == kw["preset"]
        for section, fields in {"train": saved["train"], **saved["sections"]}.items():
            for key, value in fields.items():
                if key in ("seed", "env_id", "total_steps", "torch_threads") or key not in mine[section]:
                    continue  # the seed is the run's; threads do not change results; a removed field cannot differ
                assert mine[section][key] == value, f"{run}: {section}.{key} is {value!r}, recipe {mine[section][key]!r}"


def test_the_listing_shows_each_recipe_with_the_score_of_its_runs(capsys):
    assert cli.main(["recipes"]) == 0
    out = capsys.readouterr().out
    r = recipes.load("causal")
    m = recipes.measured(r, ROOT)
    assert m is not None and m["seeds"] >= 3
    assert f"{m['mean']:.2f} over {m['seeds']} seeds" in out
    for name in recipes.names():
        assert f"\n{name} " in out


@pytest.mark.parametrize("name", recipes.names())
def test_each_recipe_trains_by_name(name, tmp_path, monkeypatch):
    """A few hundred steps through `hrl-edu train --recipe NAME`: the run records the recipe's algo, env and env
    arguments."""
    monkeypatch.setenv("HRL_EDU_TENSORBOARD", "0")
    out = tmp_path / name
    assert cli.main(["train", "--recipe", name, "--seed", "3", "--steps", "200", "--set", "eval_every=200",
                     "--set", "eval_episodes=1", "--out", str(out), "--quiet"]) == 0
    saved = json.loads((out / "config.json").read_text())
    r = recipes.load(name)
    assert saved["train"]["algo"] == r.algo and saved["train"]["seed"] == 3
    assert saved["env_kwargs"] == r.env_kwargs and saved["preset"] == r.preset
    assert (out / "metrics.csv").read_text().count("\n") == 2  # the header and one evaluation
