# dcl-lp-ng_ArmReach7DoF, dcl-lp-paper_ArmReach7DoF, dcl-paper-ng_ArmReach7DoF, dcl-paper-paper_ArmReach7DoF, dcl-reverse-ng_ArmReach7DoF, dcl-reverse-paper_ArmReach7DoF: 3 seeds x 10,000 env steps, the runs that `python benchmarks/bench_hsac_dcl.py (ArmReach7DoF-v0, 10,000 steps, seeds 0-2, every variant)` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/hsac_dcl_reach_10k/hsac_dcl.yaml --out data/hsac_dcl/runs/hsac_dcl --workers 2
name: hsac_dcl_reach_10k_hsac_dcl
algo: hsac-dcl
env: ArmReach7DoF-v0
steps: 10000
seeds: 3
overrides: {eval_every: "1000", eval_episodes: "20", sac.hidden: "64,64", meta.hidden: "64,64"}
configs:
  - {arm: "dcl-lp-ng_ArmReach7DoF", shaping: "ng", curriculum.variant: "learning_progress"}
  - {arm: "dcl-lp-paper_ArmReach7DoF", shaping: "paper", curriculum.variant: "learning_progress"}
  - {arm: "dcl-paper-ng_ArmReach7DoF", shaping: "ng", curriculum.variant: "paper"}
  - {arm: "dcl-paper-paper_ArmReach7DoF", shaping: "paper", curriculum.variant: "paper"}
  - {arm: "dcl-reverse-ng_ArmReach7DoF", shaping: "ng", curriculum.variant: "reverse"}
  - {arm: "dcl-reverse-paper_ArmReach7DoF", shaping: "paper", curriculum.variant: "reverse"}
