# 2-level HAC on CausalDependency-v0 (press the button, then reach the caged goal), --preset tuned
# (time scales 10, 5; 20 updates of 256 per episode), with and without input normalisation, 3 seeds.
#   hrl-edu sweep experiments/seed_tasks/causal.yaml --out data/seed_tasks/causal
#   hrl-edu report data/seed_tasks/causal --threshold 0.5
name: causal
algo: hac
env: CausalDependency-v0
preset: tuned
steps: 60000
seeds: 3
overrides: {eval_every: 5000}
grid:
  ddpg.normalise_inputs: [true, false]
