"""Seeded learning checks (slow): the ideas must work, and must fail when switched off.

Budget, stated: PointReach-v0, seed 0, 6,000 env steps, SAC with 2x64 networks, greedy success over
the 20 fixed evaluation episodes at the end. Measured on the project machine (2 cores): about 30 s a run.
"""

import pytest

from hrl_edu import train

SETTINGS = {"hidden": "64,64", "eval_every": "6000", "eval_episodes": "20"}


@pytest.mark.slow
def test_sac_her_learns_point_reach_and_fails_without_her(tmp_path):
    with_her = train.train("sac-her", "PointReach-v0", steps=6000, seed=0, out=tmp_path / "her",
                           overrides=SETTINGS, progress=False)
    without = train.train("sac", "PointReach-v0", steps=6000, seed=0, out=tmp_path / "no_her",
                          overrides=SETTINGS, progress=False)
    s_her = train.read_metrics(with_her)[-1]["eval_success_rate"]
    s_flat = train.read_metrics(without)[-1]["eval_success_rate"]
    print(f"greedy success after 6000 steps: SAC+HER {s_her:.2f}, SAC {s_flat:.2f}")
    assert s_her >= 0.9
    assert s_flat <= s_her - 0.5, "HER switched off should do clearly worse"
