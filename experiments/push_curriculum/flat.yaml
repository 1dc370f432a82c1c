# The flat control of push_curriculum: SAC+HER with the sub-controllers' Ng shaping, 64x64 networks, normalised inputs.
#   hrl-edu sweep experiments/push_curriculum/flat.yaml --out data/push_curriculum/flat --workers 2
name: flat
algo: sac-her
env: ArmPush7DoF-v0
steps: 150000
seeds: 5
overrides: {eval_every: 10000, eval_episodes: 20, hidden: [64, 64], shaping: ng, sac.normalise_inputs: true}
configs:
  - {arm: sac_her_ng}
