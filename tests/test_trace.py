"""hrl_edu.trace: the greedy episode recorder replays HAC's own greedy evaluation."""

from __future__ import annotations

from pathlib import Path

import pytest

from hrl_edu import trace
from hrl_edu import train as train_mod

DATA = Path(__file__).resolve().parent.parent / "data"


def test_trace_replays_run_episode():
    """greedy_trace plays the same greedy episode as HAC.run_episode(train=False) on a shipped 2-level run."""
    run = train_mod.load_run(DATA / "runs" / "hac2_FourRooms_s0")
    env = run.make_env()
    for seed in (10000, 10001, 10002):
        want = run.agent.run_episode(env, train=False, seed=seed)
        got = trace.greedy_trace(run.agent, env, seed=seed, probes={"x": lambda e: float(e.unwrapped.data.qpos[0])})
        assert got["steps"] == want["steps"] and got["is_success"] == want["is_success"]
        assert got["hit_rate"] == pytest.approx(want["l1_subgoal_success"])
        assert len(got["x"]) == got["steps"]
        assert sum(a["steps"] for a in got["attempts"]) == got["steps"]
        assert all(a["steps"] <= run.agent.levels[0].H for a in got["attempts"])
    env.close()
    s = trace.summarise([got])
    assert s["episodes"] == 1 and 0 <= s["hit_rate"] <= 1 and s["subgoal_distance"] >= 0


def test_trace_refuses_other_depths():
    run = train_mod.load_run(DATA / "runs" / "hac3_FourRooms_s0")
    with pytest.raises(ValueError, match="2-level HAC only"):
        trace.greedy_trace(run.agent, run.make_env(), seed=0)
