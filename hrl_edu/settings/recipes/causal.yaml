what: 2-level HAC presses the button, then reaches the caged goal (CHAC's causal task)
algo: hac
env: CausalDependency-v0
preset: tuned
steps: 60000
overrides: {eval_every: 5000}
measured: {data: data/seed_tasks/causal, config: ddpg.normalise_inputs=true}
