# push_curriculum's second pilot of its baseline: HSAC with uniform practice (raw.yaml stayed at the floor) with
# inputs normalised, as in the flat DDPG+HER push that learns by 120k-150k. Seed 0 learns and leaves room above it
# (sustained 0.12, mean over evaluations 0.09), so every arm of the experiment takes this set-up; this run is seed 0 of
# the uniform arm (uniform.yaml runs seeds 1-4 with the same settings).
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
