# sac-her_ArmReach7DoF: 3 seeds x 10,000 env steps, the runs that `python benchmarks/bench_hsac_dcl.py (ArmReach7DoF-v0, 10,000 steps, seeds 0-2, every variant)` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/hsac_dcl_reach_10k/sac_her.yaml --out data/hsac_dcl/runs/sac_her --workers 2
name: hsac_dcl_reach_10k_sac_her
algo: sac-her
env: ArmReach7DoF-v0
steps: 10000
seeds: 3
overrides: {eval_every: "1000", eval_episodes: "20", hidden: "64,64"}
configs:
  - {arm: "sac-her_ArmReach7DoF"}
