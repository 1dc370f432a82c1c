"""Provenance: a run's recorded commit is marked dirty whenever the source differs from it."""

import subprocess

import pytest

from hrl_edu import train


def _git(root, *args):
    subprocess.run(["git", *args], cwd=root, check=True, capture_output=True)


@pytest.fixture
def checkout(tmp_path):
    (tmp_path / "hrl_edu").mkdir()
    (tmp_path / "hrl_edu" / "a.py").write_text("x = 1\n")
    (tmp_path / "data").mkdir()
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", "-A")
    _git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "init")
    return tmp_path


def test_a_clean_checkout_records_its_commit(checkout):
    sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=checkout, capture_output=True, text=True).stdout.strip()
    assert train.git_commit(checkout) == sha


def test_an_untracked_module_makes_the_commit_dirty(checkout):
    (checkout / "hrl_edu" / "new_idea.py").write_text("y = 2\n")
    tag = train.git_commit(checkout)
    assert "-dirty+src." in tag
    (checkout / "hrl_edu" / "new_idea.py").write_text("y = 3\n")  # another source, another hash
    assert train.git_commit(checkout) != tag


def test_a_changed_tracked_file_makes_it_dirty_and_untracked_data_does_not(checkout):
    (checkout / "data" / "run.csv").write_text("1\n")  # outputs are not source
    assert "dirty" not in train.git_commit(checkout)
    (checkout / "data" / "kept.csv").write_text("1\n")
    _git(checkout, "add", "data/kept.csv")
    _git(checkout, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "data")
    (checkout / "data" / "kept.csv").write_text("2\n")  # a regenerated, tracked output: still clean
    assert "dirty" not in train.git_commit(checkout)
    (checkout / "hrl_edu" / "a.py").write_text("x = 2\n")
    assert "-dirty" in train.git_commit(checkout)


def test_an_experiments_script_is_source_and_its_readme_is_not(checkout):
    folder = checkout / "experiments" / "ab"
    folder.mkdir(parents=True)
    (folder / "run_ab.py").write_text("z = 1\n")
    (folder / "README.md").write_text("old\n")
    _git(checkout, "add", "-A")
    _git(checkout, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "experiment")
    (folder / "README.md").write_text("regenerated\n")   # hrl-edu report --compare rewrites it: not source
    assert "dirty" not in train.git_commit(checkout)
    (folder / "run_ab.py").write_text("z = 2\n")          # the script that makes its runs: source
    assert "-dirty" in train.git_commit(checkout)
