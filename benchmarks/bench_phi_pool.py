"""HESS's prioritised triplets: the sorted pool against a stable sort of every priority at every step, side by side.

One representation round (``Representation.update``) per arm and store size, as a later round of a run sees it (every
state's priority already its last triplet loss, here uniform on [0, 1]), the two arms on the same states and
priorities, each from the same seed: ``sorted_pool=True`` (the default, :class:`hrl_edu.regularisation.TopShare`) and
``sorted_pool=False`` (``triplet_indices``' sort). Both draw the same indices, so both end with the same phi (checked
here too); the ratio is CPU seconds per gradient step of this thread (``time.thread_time``), so other processes on a
shared machine do not enter it. Below ``SORTED_POOL_MIN`` anchors (10,000) the default re-sorts too, so the smallest
store's two columns run the same code: their ratio shows the noise of the measurement.

    python benchmarks/bench_phi_pool.py              # stores of 2,000 / 20,000 / 100,000 states, 300 steps a round
    python benchmarks/bench_phi_pool.py --quick      # smoke check
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from hrl_edu.regularisation import RegularisationConfig, Representation
from hrl_edu.runs import git_commit


def one_round(states, ep_ids, priorities, steps: int, sorted_pool: bool):
    cfg = RegularisationConfig(c=10, steps_per_update=steps, batch_size=100, lr=1e-4, sorted_pool=sorted_pool)
    rep = Representation(states.shape[1], cfg, seed=0)
    t = time.thread_time()
    out = rep.update(states, ep_ids, priorities)
    return (time.thread_time() - t) / steps, out["priorities"]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--steps", type=int, default=300)
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    sizes, steps = ((2_000, 20_000), 30) if args.quick else ((2_000, 20_000, 100_000), args.steps)
    rng = np.random.default_rng(0)
    print("python benchmarks/bench_phi_pool.py" + " --quick" * args.quick + f" --steps {args.steps}" * (not args.quick))
    print(f"commit {git_commit()}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    print(f"{'states':>8} {'re-sorted ms/step':>18} {'sorted pool ms/step':>20} {'speed-up':>9}  same priorities")
    for n in sizes:
        states = np.cumsum(rng.normal(0, 0.1, (n, 17)), 0).astype(np.float32)   # CausalDependency2's 17-D states
        ep_ids = np.repeat(np.arange(n // 100 + 1), 100)[:n]
        # a later round: every state carries the triplet loss it had when last drawn
        priorities = rng.uniform(0.0, 1.0, n)
        slow, p_slow = one_round(states, ep_ids, priorities, steps, sorted_pool=False)
        fast, p_fast = one_round(states, ep_ids, priorities, steps, sorted_pool=True)
        print(f"{n:>8,} {slow * 1e3:>18.2f} {fast * 1e3:>20.2f} {slow / fast:>8.1f}x  {np.array_equal(p_slow, p_fast)}")


if __name__ == "__main__":
    main()
