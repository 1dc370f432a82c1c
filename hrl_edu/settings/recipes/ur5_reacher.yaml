what: 2-level HAC moves the UR5 arm's three joints to a target configuration (tutorial 04)
algo: hac
env: UR5Reacher-v0
preset: tuned
steps: 100000
overrides: {eval_every: 10000}
measured: {data: data/runs, config: learn_ur5}
