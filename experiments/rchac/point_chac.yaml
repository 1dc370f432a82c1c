# Point_chac-const, Point_chac: 3 seeds x 40,000 env steps, the runs that `python benchmarks/rchac_experiment.py` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/rchac/point_chac.yaml --out data/rchac/runs/point_chac --workers 2
name: rchac_point_chac
algo: chac
env: PointFourRooms-v0
steps: 40000
seeds: 3
overrides: {eval_every: "5000", eval_episodes: "20"}
configs:
  - {arm: "Point_chac-const", curiosity.signal: "constant"}
  - {arm: "Point_chac"}
