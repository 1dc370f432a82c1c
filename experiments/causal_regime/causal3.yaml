# The regime pilot, three buttons: as causal2.yaml with 15 subgoals for the 150-step episode and 60 updates per
# episode (0.4 per env step). 1,000 episodes, as causal2.yaml.
#   hrl-edu sweep experiments/causal_regime/causal3.yaml --out data/causal_regime/causal3 --workers 1
name: causal3
algo: hac
env: CausalDependency3-v0
preset: tuned
steps: 150000
seeds: 5
overrides: {time_scales: [10, 15], updates_per_episode: 60, ddpg.normalise_inputs: true, eval_every: 7500}
