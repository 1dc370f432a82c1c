"""The fast update path (hrl_edu.fast_update) gives the readable update's losses and parameters.

Two learners built alike, one with ``fast_update=False`` (the readable code the tutorials show) and one
with ``True``, take the same updates on the same batches; every logged number and every tensor of their
``state_dict`` (nets, targets, normaliser statistics, optimiser moments, random generators) must agree.
"""

import copy
import inspect

import numpy as np
import pytest
import torch
from state_paths import tensors

from hrl_edu import fast_update
from hrl_edu.ddpg import DDPG, DDPGConfig
from hrl_edu.sac import SAC, DiscreteSAC, DiscreteSACConfig, SACConfig

OBS, GOAL, ACT, N_OPTIONS, B = 5, 3, 2, 3, 64
#: float32 tolerance; on CPU the two paths run the same kernels in the same order and agree bit for bit
ATOL = 1e-6

DDPG_OPTIONS = {
    "defaults (target networks)": {},
    "HAC's code: no targets, bounded critic, clipped target": {"use_target_networks": False, "q_bound": 10.0,
                                                                "clip_target": True},
    "input norm, bounded with slack, action penalty": {"normalise_inputs": True, "q_bound": 10.0, "q_slack": 0.1,
                                                      "action_l2": 1.0},
    "input norm without targets, preactivation penalty": {"normalise_inputs": True, "use_target_networks": False,
                                                         "action_l2": 0.5, "action_penalty": "preactivation"},
}
SAC_OPTIONS = {
    "defaults": {},
    "fixed temperature": {"autotune": False, "alpha_init": 0.2},
    "input norm, bounded with slack, clipped target": {"normalise_inputs": True, "q_bound": 10.0, "q_slack": 0.1,
                                                      "clip_target": True},
}
DISCRETE_OPTIONS = {"defaults": {}, "fixed temperature": {"autotune": False}}


def batches(n: int, discrete: bool = False, seed: int = 0) -> list[dict]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        b = {
            "obs": rng.normal(size=(B, OBS)).astype(np.float32) * 3,
            "goal": rng.normal(size=(B, GOAL)).astype(np.float32),
            "action": rng.uniform(-1, 1, size=(B, ACT)).astype(np.float32),
            "reward": -(rng.random(B) < 0.7).astype(np.float32),
            "next_obs": rng.normal(size=(B, OBS)).astype(np.float32) * 3,
            "terminated": (rng.random(B) < 0.1).astype(np.float32),
        }
        if discrete:
            del b["goal"]
            b["action"] = rng.integers(0, N_OPTIONS, B).astype(np.float32)
            b["discount"] = (0.99 ** rng.integers(1, 5, B)).astype(np.float32)
        out.append(b)
    return out


def make(kind: str, options: dict, fast: bool):
    if kind == "ddpg":
        return DDPG(OBS, GOAL, [-1, -2], [1, 2], DDPGConfig(hidden=(32, 32), fast_update=fast, **options), seed=3)
    if kind == "sac":
        return SAC(OBS, GOAL, [-1, -2], [1, 2], SACConfig(hidden=(32, 32), fast_update=fast, **options), seed=3)
    return DiscreteSAC(OBS, N_OPTIONS, DiscreteSACConfig(hidden=(32, 32), fast_update=fast, **options), seed=3)


def max_differences(kind: str, options: dict, n_updates: int = 6) -> tuple[float, float, dict]:
    """(largest stat difference, largest state difference, the readable learner's state) after n updates."""
    data = batches(n_updates, discrete=kind == "discrete")
    runs = []
    for fast in (False, True):
        learner = make(kind, options, fast)
        stats = [learner.update(copy.deepcopy(b)) for b in data]
        runs.append((stats, learner.state_dict(), learner))
    (stats0, state0, _), (stats1, state1, fast_learner) = runs
    assert fast_learner.__dict__.get("_fast") is not None, "the fast learner did not run the fast path"
    d_stats = 0.0
    for s0, s1 in zip(stats0, stats1, strict=True):
        assert s0.keys() == s1.keys()
        d_stats = max(d_stats, *(abs(s0[k] - s1[k]) for k in s0))
    paths0, paths1 = dict(tensors(state0)), dict(tensors(state1))
    assert paths0.keys() == paths1.keys(), "the fast path changed the checkpoint's layout"
    d_state = max(
        (a.double() - paths1[p].double()).abs().max().item() for p, a in paths0.items() if a.numel()
    )
    return d_stats, d_state, state0


CASES = [("ddpg", k, v) for k, v in DDPG_OPTIONS.items()] + [("sac", k, v) for k, v in SAC_OPTIONS.items()] + [
    ("discrete", k, v) for k, v in DISCRETE_OPTIONS.items()
]


@pytest.mark.parametrize(("kind", "name", "options"), CASES, ids=[f"{k}-{n}" for k, n, _ in CASES])
def test_fast_update_matches_readable(kind, name, options):
    d_stats, d_state, state = max_differences(kind, options)
    assert d_stats <= ATOL, f"{kind} ({name}): a logged loss differs by {d_stats:.3g}"
    assert d_state <= ATOL, f"{kind} ({name}): a parameter or optimiser state differs by {d_state:.3g}"
    # the updates moved the nets (a test of two idle learners would pass trivially)
    fresh = dict(tensors(make(kind, options, False).state_dict()))
    moved = max((a.double() - fresh[p].double()).abs().max().item()
                for p, a in tensors(state) if p in fresh and a.numel() and a.dtype.is_floating_point)
    assert moved > 1e-3


def test_fast_update_is_the_default_and_switchable():
    for cfg in (DDPGConfig(), SACConfig(), DiscreteSACConfig()):
        assert cfg.fast_update is True
    learner = make("ddpg", {}, fast=False)
    learner.update(batches(1)[0])
    assert learner.__dict__.get("_fast") is None, "fast_update=False must run the readable code"


def test_a_replaced_optimiser_or_network_is_picked_up():
    data = batches(3)
    ref, fast = make("ddpg", {}, False), make("ddpg", {}, True)
    for lrn in (ref, fast):
        lrn.update(data[0])
        lrn.actor_opt = torch.optim.Adam(lrn.actor.parameters(), lr=1e-2)  # a user's own optimiser
        for b in data[1:]:
            lrn.update(copy.deepcopy(b))
    for (p, a), (_, b) in zip(tensors(ref.state_dict()), tensors(fast.state_dict()), strict=True):
        assert torch.allclose(a.double(), b.double(), atol=ATOL), p
    fast.actor.net = torch.nn.Sequential(torch.nn.Linear(OBS + GOAL, ACT), torch.nn.Tanh())
    with pytest.raises(ValueError, match="fast_update=False"):
        fast.update(data[0])


def test_the_readable_update_stays_the_one_tutorials_show():
    """Tutorial 01 prints ``inspect.getsource(sac.SAC.update)``: the readable steps must be in it."""
    src = inspect.getsource(SAC.update)
    for step in ("critic_loss = ((q1 - y) ** 2).mean() + ((q2 - y) ** 2).mean()", "self.critics.requires_grad_(False)",
                 "alpha_loss = -(self.log_alpha", "polyak_update(self.critics_target, self.critics, cfg.tau)"):
        assert step in src
    assert fast_update.FastDDPG.__doc__


@pytest.mark.parametrize("cls, fast", [(DDPG, "FastDDPG"), (SAC, "FastSAC"), (DiscreteSAC, "FastDiscreteSAC")])
def test_the_fast_path_is_attached_outside_the_readable_update(cls, fast):
    """The decorator line names the fast learner; the readable body has no branch into it."""
    head, body = inspect.getsource(cls.update).split("def update", 1)
    assert f"@fast_path({fast})" in head
    assert "fast" not in body.replace("fast_update", ""), "the readable update must read straight through"
    assert "fast" not in inspect.getsource(cls.update.__wrapped__).split("def update", 1)[1].replace("fast_update", "")


def test_optimiser_step_hooks_still_run():
    """A hook on an optimiser's step (e.g. a learning-rate logger) must see every step on the fast path too."""
    data = batches(3)
    ref, fast = make("sac", {}, False), make("sac", {}, True)
    calls = {"ref": 0, "fast": 0}
    for name, lrn in (("ref", ref), ("fast", fast)):
        lrn.critic_opt.register_step_post_hook(lambda *a, name=name: calls.__setitem__(name, calls[name] + 1))
        for b in data:
            lrn.update(copy.deepcopy(b))
    assert calls == {"ref": 3, "fast": 3}
    for (p, a), (_, b) in zip(tensors(ref.state_dict()), tensors(fast.state_dict()), strict=True):
        assert torch.equal(a, b), p
