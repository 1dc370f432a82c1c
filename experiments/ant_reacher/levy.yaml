# AntReacher-v0, arm (a) of the attribution: HAC as published (--preset levy): HAC's light body, absolute subgoals
# with HAC's subgoal dimensions (x, y, z and two velocities), its time scales and noise, no target networks, 40
# updates per episode. Same budget and evaluations as attribution.yaml.
#   hrl-edu sweep experiments/ant_reacher/levy.yaml --out data/ant_reacher/levy --workers 1
name: levy
algo: hac
env: AntReacher-v0
preset: levy
steps: 200000
seeds: 5
overrides: {eval_every: 20000}
configs:
  - {arm: a_levy}
