"""Bad input as a new user types it: a one-line error that names the bad value and what is allowed."""

import pytest

from hrl_edu import cli, envs


def test_unknown_env_kwarg_lists_the_envs_own(capsys):
    with pytest.raises(ValueError, match="no keyword argument 'nosuch'") as info:
        envs.make("PointReach-v0", nosuch=1)
    assert "goal_threshold" in str(info.value) and "render_mode" in str(info.value)
    assert cli.main(["train", "sac-her", "PointReach-v0", "--out", "unused", "--steps", "10", "--quiet",
                     "--env-kwarg", "nosuch=1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "'nosuch'" in err and "goal_threshold" in err, err


@pytest.mark.parametrize("env_id", ["PointReach-v0", "AntFourRooms-v0", "CausalDependency-v0", "GoalPendulum-v0"])
def test_every_listed_env_kwarg_is_accepted(env_id):
    allowed = envs.env_kwargs(f"hrl_edu/{env_id}")
    assert allowed and "render_mode" in allowed
    env = envs.make(env_id, render_mode=None, max_episode_steps=3)  # gymnasium.make's own keywords pass through
    env.close()


def test_a_known_env_kwarg_still_reaches_the_constructor():
    env = envs.make("PointReach-v0", goal_threshold=0.3)
    assert env.unwrapped.goal_threshold.tolist() == [0.3, 0.3]
    env.close()


@pytest.mark.parametrize("threshold", ["2", "-0.1"])
def test_report_threshold_outside_zero_one_is_refused(tmp_path, capsys, threshold):
    assert cli.main(["report", str(tmp_path), "--threshold", threshold, "--no-plots"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "[0, 1]" in err and threshold in err, err
    assert not (tmp_path / "report.csv").exists()
