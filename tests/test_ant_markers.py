"""Ant videos show x-y subgoals: drawn at the torso's height, in the level's colour."""

import gymnasium as gym
import numpy as np

import hrl_edu  # noqa: F401  (registers the envs)
from hrl_edu import render
from hrl_edu.hac import HAC, HACConfig


def _blue_pixels(img) -> int:
    """Pixels of the level-1 subgoal colour (blue well above red): none in the ant's arena otherwise."""
    img = img.astype(int)
    return int(((img[..., 2] - img[..., 0]) > 60).sum())


def _ant(**kw):
    return gym.make("hrl_edu/AntReacher-v0", body="heavy", subgoal="xy", render_mode="rgb_array", **kw)


def test_xy_subgoal_is_placed_at_the_torso_height():
    e = _ant().unwrapped
    obs, _ = e.reset(seed=1)
    s = obs["observation"]
    np.testing.assert_allclose(e.subgoal_marker([1.0, -2.0], s), [1.0, -2.0, s[2]])
    # a subgoal with a z keeps its own
    np.testing.assert_allclose(e.subgoal_marker([1.0, -2.0, 0.7, 3.0, 0.0], s), [1.0, -2.0, 0.7])
    e.close()


def test_hac_draws_an_xy_subgoal_in_the_ant_video():
    env = _ant(max_episode_steps=2)
    agent = HAC(env, HACConfig(levels=2, time_scales=(5, 5)), seed=0)
    frames, markers = [], []

    def grab(m):
        markers.append(m)
        env.unwrapped.set_markers(m)
        frames.append(env.render())

    agent.run_episode(env, train=False, seed=4, on_step=grab)
    assert markers[0], "HAC gave no marker for the x-y subgoal"
    point, rgba = markers[0][0]
    assert point.shape == (3,) and rgba == render.level_rgba(1)
    env.unwrapped.set_markers([])  # the same scene with the marker off
    plain = env.render()
    env.close()
    assert _blue_pixels(frames[0]) > 20, "the subgoal marker is not visible"
    assert _blue_pixels(plain) == 0, "blue pixels without a marker: the colour test proves nothing"
