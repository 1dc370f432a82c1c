# Causal_rchac: 3 seeds x 30,000 env steps, the runs that `python benchmarks/rchac_experiment.py` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/rchac/causal_rchac.yaml --out data/rchac/runs/causal_rchac --workers 2
name: rchac_causal_rchac
algo: rchac
env: CausalDependency-v0
steps: 30000
seeds: 3
overrides: {time_scales: "10,5", updates_per_episode: "20", hac.batch_size: "256", eval_every: "2500", eval_episodes: "20"}
configs:
  - {arm: "Causal_rchac"}
