# dcl-paper-ng_ArmPush7DoF: 3 seeds x 10,000 env steps, the runs that `python benchmarks/bench_hsac_dcl.py --env ArmPush7DoF-v0 --steps 10000 --eval-every 2000 --variants sac-her hsac-ng dcl-paper-ng` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/hsac_dcl_push/hsac_dcl.yaml --out data/hsac_dcl/push/runs/hsac_dcl --workers 2
name: hsac_dcl_push_hsac_dcl
algo: hsac-dcl
env: ArmPush7DoF-v0
steps: 10000
seeds: 3
overrides: {eval_every: "2000", eval_episodes: "20", shaping: "ng", curriculum.variant: "paper", sac.hidden: "64,64", meta.hidden: "64,64"}
configs:
  - {arm: "dcl-paper-ng_ArmPush7DoF"}
