# push_curriculum's pilot of its baseline: HSAC with uniform practice at 64x64 and raw inputs (uniform.yaml's
# seed 0) stayed at the floor, so two cheaper-to-learn set-ups of the same baseline are tried on one seed each before
# any arm runs 5 seeds: inputs normalised (as the flat DDPG+HER push that learns by 120k-150k), then normalised with
# 256x256 networks (that push's size). The curriculum's arms then take the first set-up whose baseline learns.
#   hrl-edu sweep experiments/push_curriculum/pilot.yaml --out data/push_curriculum/pilot --workers 1
name: pilot
algo: hsac
env: ArmPush7DoF-v0
steps: 150000
seeds: 1
overrides: {eval_every: 10000, eval_episodes: 20, sac.hidden: [64, 64], meta.hidden: [64, 64], shaping: ng,
            hsac.subgoals: graded, curriculum_prob: 1.0}
configs:
  - {arm: uniform_normalised, sac.normalise_inputs: true}
  - {arm: uniform_normalised_256, sac.normalise_inputs: true, sac.hidden: [256, 256]}
