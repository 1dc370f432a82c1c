# push_curriculum's first pilot of its baseline: HSAC with uniform practice over the three graded sub-goals (every
# training option drawn uniformly: curriculum_prob 1 with no curriculum), Ng shaping, 64x64 networks, raw inputs.
# Seed 0 stayed at the floor (sustained 0.03, mean over evaluations 0.03), so the arms use normalised inputs
# (pilot.yaml, uniform.yaml); the other seeds are not run.
#   hrl-edu sweep experiments/push_curriculum/raw.yaml --out data/push_curriculum/raw --workers 1
name: uniform
algo: hsac
env: ArmPush7DoF-v0
steps: 150000
seeds: [0]
overrides: {eval_every: 10000, eval_episodes: 20, sac.hidden: [64, 64], meta.hidden: [64, 64], shaping: ng,
            hsac.subgoals: graded, curriculum_prob: 1.0}
configs:
  - {arm: uniform}
