# dcl-paper-ng_ArmReach7DoF: 5 seeds x 100,000 env steps, the runs that `python benchmarks/bench_hsac_dcl.py --steps 100000 --seeds 0 1 2 3 4 --variants sac-her-ng hsac-ng dcl-paper-ng sac-her --eval-every 5000` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/hsac_dcl_reach/hsac_dcl.yaml --out data/hsac_dcl/arm_reach_100k/runs/hsac_dcl --workers 2
name: hsac_dcl_reach_hsac_dcl
algo: hsac-dcl
env: ArmReach7DoF-v0
steps: 100000
seeds: 5
overrides: {eval_every: "5000", eval_episodes: "20", shaping: "ng", curriculum.variant: "paper", sac.hidden: "64,64", meta.hidden: "64,64"}
configs:
  - {arm: "dcl-paper-ng_ArmReach7DoF"}
