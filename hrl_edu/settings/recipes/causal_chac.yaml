what: CHAC (HAC + forward-model surprise) on the causal task (tutorial 05)
algo: chac
env: CausalDependency-v0
preset: tuned
steps: 40000
overrides: {eval_every: 5000, curiosity.hidden: [64, 64, 64], curiosity.signal: surprise}
measured: {data: data/seed_tasks/causal_curiosity, config: curiosity.signal=surprise}
