"""Tiny inputs shared by the learners' direct tests (tests/test_ddpg_direct.py, tests/test_sac_direct.py): a 3-d
observation, a 2-d goal and an action box whose halves differ, so a test can tell a scale from an offset."""

import numpy as np

OBS, GOAL = 3, 2
LOW, HIGH = np.array([-1.0, 0.0], np.float32), np.array([1.0, 4.0], np.float32)
MID, HALF = (HIGH + LOW) / 2, (HIGH - LOW) / 2  # (0, 2) and (1, 2)


def inputs(n=5, seed=0):
    """n observations and goals, standard normal, float32."""
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, OBS)).astype(np.float32), rng.normal(size=(n, GOAL)).astype(np.float32)
