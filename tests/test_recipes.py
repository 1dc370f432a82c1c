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


# -------------------------------------------------------------------------------------------------
# attributed: each change's contribution, as its experiment answers it
# -------------------------------------------------------------------------------------------------

TINY_SPEC = """name: tiny
question: Does the new arm beat the old one?
sweeps:
  main: {runs: data/tiny, made_by: "hrl-edu sweep tiny.yaml --out data/tiny"}
arms:
  new: main/new
  old: main/old
protocol:
  metric: eval_success_rate
  budget: 4000
  seeds: 5
  last: 3
  comparisons:
    - [new, old]
"""


def _tiny_experiment(tmp_path, monkeypatch, seeds=5):
    """experiments/tiny: arm 'new' ends at 0.9 (+- 0.01 over seeds), 'old' at 0.1, 4 evaluations to 4000 steps."""
    from test_experiments import _run

    from hrl_edu import experiments

    monkeypatch.setattr(experiments, "ROOT", tmp_path)
    monkeypatch.setattr(experiments, "EXPERIMENTS", tmp_path / "experiments")
    (tmp_path / "experiments" / "tiny").mkdir(parents=True)
    (tmp_path / "experiments" / "tiny" / "spec.yaml").write_text(TINY_SPEC)
    for arm, level in (("new", 0.9), ("old", 0.1)):
        for s in range(seeds if arm == "new" else 5):
            _run(tmp_path / "data" / "tiny" / f"{arm}_s{s}", [0.0, level, level + 0.01 * s, level])


def _recipe(*entries):
    return recipes.Recipe(name="r", what="w", algo="hac", env="PointReach-v0", steps=4000,
                          measured={"data": "d", "config": "c"},
                          attributed=[dict(zip(recipes.ATTRIBUTED_KEYS, e, strict=True)) for e in entries])


def test_a_change_is_credited_with_its_experiments_answer_either_way_round(tmp_path, monkeypatch):
    _tiny_experiment(tmp_path, monkeypatch)
    forward, backward = recipes.contributions(_recipe(("the new thing", "tiny", "new", "old"),
                                                      ("the old thing", "tiny", "old", "new")))
    s = forward["sustained"]
    # sustained: new = 0.9 + 0.01 s / 3, old = 0.1 + 0.01 s / 3 -> a difference of exactly 0.8 in every seed
    assert s["difference"] == pytest.approx(0.8) and s["verdict"] == "better" and (s["n_a"], s["n_b"]) == (5, 5)
    assert forward["budget"] == 4000 and forward["min_seeds"] == 5
    b = backward["sustained"]   # declared as new - old: turned round, not a new test
    assert b["difference"] == pytest.approx(-0.8) and b["verdict"] == "worse"
    assert (b["lo"], b["hi"]) == pytest.approx((-s["hi"], -s["lo"])) and b["p_holm"] == s["p_holm"]
    assert backward["mean"]["difference"] == pytest.approx(-forward["mean"]["difference"])
    text = recipes.contribution_text(forward)
    assert text.startswith("the new thing: +0.80 [") and "sustained, better (Holm p < 0.001)" in text
    assert s["p_holm"] < 0.001   # shown as "< 0.001", never as a p of 0.000
    assert "5 v 5 seeds at 4k (tiny: new - old)" in text


def test_a_change_with_too_few_seeds_gets_no_verdict_and_an_undeclared_one_says_so(tmp_path, monkeypatch):
    _tiny_experiment(tmp_path, monkeypatch, seeds=3)
    few, undeclared, missing = recipes.contributions(_recipe(("a", "tiny", "new", "old"), ("b", "tiny", "new", "new"),
                                                             ("c", "nosuch", "x", "y")))
    assert "no verdict before 5 seeds an arm, 3 v 5 seeds" in recipes.contribution_text(few)
    assert "error" in undeclared and "no comparison new - new" in undeclared["error"]
    assert recipes.contribution_text(undeclared).startswith("b: not available here (tiny: new - new)")
    assert "error" in missing and "nosuch" in missing["error"]


def test_a_bad_attributed_entry_is_refused_naming_its_keys(tmp_path, monkeypatch):
    monkeypatch.setattr(recipes, "RECIPE_DIR", tmp_path)
    head = "what: x\nalgo: hac\nenv: PointReach-v0\nsteps: 10\nmeasured: {data: d, config: c}\n"
    (tmp_path / "bad.yaml").write_text(head + "attributed:\n  - {change: a, experiment: e, with: w}\n")
    with pytest.raises(ValueError, match=r"attributed\[0\] needs exactly the keys change, experiment, with, without; "
                                         r"got \['change', 'experiment', 'with'\]"):
        recipes.load("bad")
    (tmp_path / "bad.yaml").write_text(head + "attributed: {change: a}\n")
    with pytest.raises(ValueError, match="attributed is a list"):
        recipes.load("bad")


def test_the_ant_recipe_lists_each_change_with_the_ant_experiments_numbers(capsys):
    from hrl_edu import experiments

    r = recipes.load("ant_reacher")
    assert r.what.startswith("2-level HAC walks the ant to a goal >= 8 m away: HAC plus ")
    exp = experiments.load_experiment("ant_reacher")
    row = exp.comparison("h_fast_physics_batch256", "h_f_40_updates", "sustained")
    assert cli.main(["recipes"]) == 0
    out = capsys.readouterr().out
    line = next(ln.strip() for ln in out.splitlines() if "200 level-0 updates per episode (HAC 40):" in ln)
    assert line.startswith(f"200 level-0 updates per episode (HAC 40): {row['difference']:+.2f} "
                           f"[{row['lo']:+.2f}, {row['hi']:+.2f}] sustained, {row['verdict']}")
    assert all(c["change"] in out for c in r.attributed)
