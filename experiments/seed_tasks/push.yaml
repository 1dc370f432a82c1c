# ArmPush7DoF-v0 (push a block to a goal on the table, fingertip in Cartesian space through IK) with DDPG + HER
# in the recipe of the HER paper's Fetch experiments (OpenAI baselines' defaults): three hidden layers of 256,
# inputs normalised and clipped, an action penalty of 1.0, 30% random actions plus Gaussian noise 0.2, and
# 40 updates of 256 after every 100 env steps (0.4 updates per step); gamma 0.98 (baselines: 1 - 1/T = 0.99 at
# this task's T = 100). Facts of that recipe: docs/reference.md section 6. 3 seeds, 150k env steps (the shipped
# runs were started for 300k, as their config.json says, and stopped at 150k once the target was met).
#   nohup hrl-edu sweep experiments/seed_tasks/push.yaml --out data/seed_tasks/push --workers 3 &
#   hrl-edu report data/seed_tasks/push --threshold 0.5
name: push
algo: ddpg-her
env: ArmPush7DoF-v0
steps: 150000
seeds: 3
overrides: {hidden: [256, 256, 256], normalise_inputs: true, action_l2: 1.0, train_freq: 100,
            gradient_steps: 40, eval_every: 10000}
