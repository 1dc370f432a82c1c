"""Seeded learning check (slow): SAC + HER solves PointReach, far above what doing nothing or acting at random scores.

Budget, stated: PointReach-v0, seed 0, 6,000 env steps, SAC with 2x64 networks, greedy success over the 20 fixed
evaluation episodes (seeds 10000-10019) at the end. About 25 s on the project machine (2 cores).

The other half of the claim, that SAC *without* HER fails at this budget, is shown by the shipped runs
(data/runs/sac_PointReach_s{0,1,2} against sac-her_PointReach_s{0,1,2}, re-evaluated by tests/test_data.py);
that ``n_sampled_goal=0`` switches relabelling off is a unit test (tests/test_replay_her.py).
"""

import pytest

from hrl_edu import baselines, train

SETTINGS = {"hidden": "64,64", "eval_every": "6000", "eval_episodes": "20"}


@pytest.mark.slow
def test_sac_her_learns_point_reach_beyond_both_baselines(tmp_path):
    out = train.train("sac-her", "PointReach-v0", steps=6000, seed=0, out=tmp_path / "her", overrides=SETTINGS,
                      progress=False)
    s_her = train.read_metrics(out)[-1]["eval_success_rate"]
    env = train.make_env("PointReach-v0")
    base = baselines.scores(env, episodes=20, seed=10_000)
    env.close()
    nothing, rand = base["do_nothing"]["eval_success_rate"], base["random"]["eval_success_rate"]
    print(f"greedy success after 6000 steps: SAC+HER {s_her:.2f}; do nothing {nothing:.2f}, random {rand:.2f}")
    assert s_her >= 0.9
    assert s_her >= max(nothing, rand) + 0.5, "SAC+HER must beat doing nothing and acting at random by far"
