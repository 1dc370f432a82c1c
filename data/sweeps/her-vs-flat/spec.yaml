name: her-vs-flat
algo: sac-her
env: PointReach-v0
steps: 6000
seeds: 3
overrides: {hidden: [64, 64], eval_every: 1000, eval_episodes: 20}
grid:
  n_sampled_goal: [0, 4]
