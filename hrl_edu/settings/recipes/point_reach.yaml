what: flat SAC + HER reaches a point goal (the first thing that learns; tutorial 01)
algo: sac-her
env: PointReach-v0
steps: 6000
overrides: {eval_every: 500}
measured: {data: data/runs, config: sac-her_PointReach}
