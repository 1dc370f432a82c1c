# UR5_rchac: 3 seeds x 50,000 env steps, the runs that `python benchmarks/rchac_experiment.py` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/rchac/ur5_rchac.yaml --out data/rchac/runs/ur5_rchac --workers 2
name: rchac_ur5_rchac
algo: rchac
env: UR5Reacher-v0
steps: 50000
seeds: 3
overrides: {time_scales: "25,25", atomic_noise: "0.1", subgoal_noise: "0.1", updates_per_episode: "300", hac.batch_size: "256", regularisation.interval: "20", eval_every: "5000", eval_episodes: "20"}
configs:
  - {arm: "UR5_rchac"}
