# push_curriculum's baseline: HSAC with uniform practice over the three graded sub-goals (every training option drawn
# uniformly: curriculum_prob 1 with no curriculum), Ng shaping, 64x64 networks, normalised inputs. Seed 0 is the
# pilot's run (pilot.yaml, the same settings); this sweep runs seeds 1-4.
#   hrl-edu sweep experiments/push_curriculum/uniform.yaml --out data/push_curriculum/uniform --workers 2
name: uniform
algo: hsac
env: ArmPush7DoF-v0
steps: 150000
seeds: [1, 2, 3, 4]
overrides: {eval_every: 10000, eval_episodes: 20, sac.hidden: [64, 64], meta.hidden: [64, 64], shaping: ng,
            hsac.subgoals: graded, curriculum_prob: 1.0, sac.normalise_inputs: true}
configs:
  - {arm: uniform}
