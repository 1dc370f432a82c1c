# Point_hac: 3 seeds x 40,000 env steps, the runs that `python benchmarks/rchac_experiment.py` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/rchac/point_hac.yaml --out data/rchac/runs/point_hac --workers 2
name: rchac_point_hac
algo: hac
env: PointFourRooms-v0
steps: 40000
seeds: 3
overrides: {eval_every: "5000", eval_episodes: "20"}
configs:
  - {arm: "Point_hac"}
