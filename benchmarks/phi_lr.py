"""phi's learning rate at our update size: HESS's 1e-4 against 1e-3, measured side by side.

HESS trains phi with Adam at 1e-4 for 50,000 steps per round; hrl-edu's default round is 500 steps
(``RegularisationConfig.steps_per_update``). This script trains the same phi (same seed, same triplets) on
random-walk trajectories of the point mass for one round at each rate and prints the triplet loss on a fixed
held-out set of triplets, per seed, and the ratio.

    python benchmarks/phi_lr.py                 # 3 seeds, 500 steps
    python benchmarks/phi_lr.py --steps 5000
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from hrl_edu.regularisation import RegularisationConfig, Representation, slowness_loss


def trajectories(seed: int, episodes: int = 50, length: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """Correlated random walks in a 4-d state (x, y, vx, vy) like the point mass's, with episode ids."""
    rng = np.random.default_rng(seed)
    states, ids = [], []
    for ep in range(episodes):
        pos, vel = rng.uniform(-1.9, 1.9, 2), np.zeros(2)
        for _ in range(length):
            vel = 0.8 * vel + 0.02 * rng.normal(size=2)
            pos = np.clip(pos + vel, -1.9, 1.9)
            states.append(np.r_[pos, vel])
            ids.append(ep)
    return np.asarray(states, np.float32), np.asarray(ids)


def held_out_loss(rep: Representation, states, ids, c: int, n: int = 2000, seed: int = 123) -> float:
    rng = np.random.default_rng(seed)
    ok = np.flatnonzero(np.r_[ids[c:] == ids[:-c], np.zeros(c, bool)])
    a = ok[rng.integers(0, ok.size, n)]
    S = torch.as_tensor(states)
    with torch.no_grad():
        return float(slowness_loss(rep.phi(S[a]), rep.phi(S[a + 1]), rep.phi(S[a + c]), rep.config.margin).mean())


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--steps", type=int, default=500)
    args = p.parse_args(argv)
    torch.set_num_threads(1)
    print(f"held-out triplet loss after one round of {args.steps} steps (lower is better)")
    print("seed   before   lr=1e-4   lr=1e-3   ratio 1e-4/1e-3")
    ratios = []
    for seed in args.seeds:
        states, ids = trajectories(seed)
        row = []
        for lr in (1e-4, 1e-3):
            rep = Representation(4, RegularisationConfig(lr=lr, steps_per_update=args.steps), seed=seed)
            before = held_out_loss(rep, states, ids, rep.config.c)
            rep.update(states, ids)
            row.append(held_out_loss(rep, states, ids, rep.config.c))
        ratios.append(row[0] / row[1])
        print(f"{seed:4d}   {before:6.3f}   {row[0]:7.3f}   {row[1]:7.3f}   {ratios[-1]:6.2f}")
    print(f"mean ratio {np.mean(ratios):.2f} (min {np.min(ratios):.2f}, max {np.max(ratios):.2f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
