# HSAC-DCL's curriculum where it has something to choose: ArmPush7DoF-v0 with three sub-goals of growing difficulty
# (hsac.subgoals=graded: get behind the block, nudge it 8 cm, push it to the target), every training option chosen
# by the curriculum (curriculum_prob 1): the paper's variant, its reverse and a learning-progress variant (uniform.yaml:
# HSAC with uniform practice). Ng's potential-based shaping throughout; 64x64 SAC networks as in the reach benchmark;
# inputs normalised (the baseline's pilot: with raw inputs it stayed at the floor).
#   hrl-edu sweep experiments/push_curriculum/dcl.yaml --out data/push_curriculum/dcl --workers 2
name: dcl
algo: hsac-dcl
env: ArmPush7DoF-v0
steps: 150000
seeds: 5
overrides: {eval_every: 10000, eval_episodes: 20, sac.hidden: [64, 64], meta.hidden: [64, 64], shaping: ng,
            hsac.subgoals: graded, curriculum_prob: 1.0, sac.normalise_inputs: true}
configs:
  - {arm: dcl_paper, curriculum.variant: paper}
  - {arm: dcl_reverse, curriculum.variant: reverse}
  - {arm: dcl_learning_progress, curriculum.variant: learning_progress}
