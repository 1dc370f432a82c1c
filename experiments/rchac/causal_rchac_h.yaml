# Causal_rchac-H10, Causal_rchac-H50: 2 seeds x 30,000 env steps, the runs that `python benchmarks/rchac_experiment.py` made (the same algorithm, overrides and seeds;
# no preset, no env arguments). Runs into the experiment's data directory:
#   hrl-edu sweep experiments/rchac/causal_rchac_h.yaml --out data/rchac/runs/causal_rchac_h --workers 2
name: rchac_causal_rchac_h
algo: rchac
env: CausalDependency-v0
steps: 30000
seeds: 2
overrides: {updates_per_episode: "20", hac.batch_size: "256", eval_every: "2500", eval_episodes: "20"}
configs:
  - {arm: "Causal_rchac-H10", time_scales: "10,10"}
  - {arm: "Causal_rchac-H50", time_scales: "50,50"}
