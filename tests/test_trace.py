"""hrl_edu.trace: the greedy episode recorder replays HAC's own greedy evaluation."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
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
    assert s["episodes"] == 1 and s["attempts"] == len(got["attempts"])
    assert s["hit_rate"] == pytest.approx(want["l1_subgoal_success"])  # the agent's own count of its hits
    dist = [math.dist(a["subgoal"], a["start"]) for a in got["attempts"]]
    assert s["subgoal_distance"] == pytest.approx(sum(dist) / len(dist))


def test_trace_refuses_other_depths():
    run = train_mod.load_run(DATA / "runs" / "hac3_FourRooms_s0")
    with pytest.raises(ValueError, match="2-level HAC only"):
        trace.greedy_trace(run.agent, run.make_env(), seed=0)


def _episode(start, ends, goal, success=False):
    pts = [np.array(start, float)] + [np.array(e, float) for e in ends]
    return {"goal": np.array(goal, float), "is_success": success, "steps": 10 * len(ends),
            "attempts": [{"start": a, "end": b, "subgoal": b, "reached": True, "steps": 10} for a, b in zip(pts[:-1], pts[1:], strict=True)]}


def test_walk_summary_on_hand_made_paths():
    # walks 1 m per attempt, 4 attempts, from (-3, 3) towards (3, 3): ends at (1, 3), in the goal's quadrant
    east = _episode([-3, 3], [[-2, 3], [-1, 3], [0, 3], [1, 3]], [3, 3])
    # walks 4 x 1 m in a square: back where it started, two quadrants from its goal
    loop = _episode([-3, -3], [[-2, -3], [-2, -2], [-3, -2], [-3, -3]], [3, 3])
    w = trace.walk_summary([east, loop])
    assert w["moved"] == pytest.approx(1.0) and w["attempts"] == 4 and w["bound"] == pytest.approx(4.0)
    assert w["start_to_goal"] == pytest.approx((6 + 6 * np.sqrt(2)) / 2)
    assert w["progress"] == pytest.approx((6 - 2) / 2)  # the loop makes none
    assert w["ends_in_goal_quadrant"] == 0.5
    assert w["ends_in_goal_quadrant_adjacent"] == 1.0 and w["ends_in_goal_quadrant_diagonal"] == 0.0
    # east's 4 subgoals point at the goal (cos 1); the loop's, seen from each start: east 1/sqrt2, north
    # 6/sqrt61 (goal 5, 6 away), west -1/sqrt2, south -5/sqrt61 (goal 6, 5 away)
    assert w["cos_to_goal"] == pytest.approx((4 + 1 / np.sqrt(61)) / 8)
    with pytest.raises(ValueError, match="at least one"):
        trace.walk_summary([])


def test_segment_crosses_box_and_the_blocked_split():
    wall = (0.0, 0.0, 0.5, 3.5)  # the four rooms' central vertical wall
    assert trace.segment_crosses_box([-2, 0], [2, 0], wall)  # straight through it
    assert not trace.segment_crosses_box([-2, 5], [2, 5], wall)  # through the doorway above it
    assert trace.segment_crosses_box([-2, 3.7], [2, 3.7], wall, margin=0.3)  # grazes it with the body's width
    assert not trace.segment_crosses_box([-2, 3.7], [2, 3.7], wall)
    assert not trace.segment_crosses_box([-3, -1], [-1, 1], wall)  # ends before it
    assert trace.segment_crosses_box([0.1, 0.1], [0.2, 0.2], wall)  # inside
    ep = _episode([-2, 0], [[-1, 0], [-1, 5], [1, 5]], [2, 5])
    ep["attempts"][0]["subgoal"] = np.array([2.0, 0.0])  # sent through the wall, did not get there
    ep["attempts"][0]["reached"] = False
    w = trace.walk_summary([ep], walls=[wall])
    assert w["blocked"] == pytest.approx(1 / 3) and w["hit_rate_blocked"] == 0.0 and w["hit_rate_clear"] == 1.0
    assert "blocked" not in trace.walk_summary([ep])
