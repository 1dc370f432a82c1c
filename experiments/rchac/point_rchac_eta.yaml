# Point_rchac-eta0.25, Point_rchac-eta0.75: 2 seeds x 40,000 env steps, the runs that `python benchmarks/rchac_experiment.py` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/rchac/point_rchac_eta.yaml --out data/rchac/runs/point_rchac_eta --workers 2
name: rchac_point_rchac_eta
algo: rchac
env: PointFourRooms-v0
steps: 40000
seeds: 2
overrides: {regularisation.interval: "20", eval_every: "5000", eval_episodes: "20"}
configs:
  - {arm: "Point_rchac-eta0.25", eta: "0.25"}
  - {arm: "Point_rchac-eta0.75", eta: "0.75"}
