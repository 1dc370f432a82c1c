# Level 0 of the ant alone: 1-level HAC (DDPG + HER, bounded critic) walking the torso to a goal 1-3 m
# from the start within 50 actions (HAC body). Each config adds one fix to raw or to normalised inputs: an action
# penalty (on the pre-activation or on the action), a critic bound with slack, 4x the updates; standing still scores 0.
#   hrl-edu sweep experiments/ant_level0/sweep.yaml --out data/seed_tasks/ant_level0
#   hrl-edu report data/seed_tasks/ant_level0
name: ant-level0
algo: hac
env: AntReacher-v0
steps: 20000
seeds: 5
env_kwargs: {goal_distance: [1.0, 3.0], max_episode_steps: 50}
overrides: {levels: 1, time_scales: [50], hindsight_goal: future, updates_per_episode: 10, eval_every: 2500}
configs:
  - {ddpg.normalise_inputs: false}
  - {ddpg.normalise_inputs: true}
  - {ddpg.normalise_inputs: true, ddpg.action_l2: 1.0, ddpg.action_penalty: preactivation}
  - {ddpg.normalise_inputs: true, ddpg.action_l2: 1.0, ddpg.action_penalty: action}
  - {ddpg.normalise_inputs: true, ddpg.q_slack: 0.1}
  - {ddpg.normalise_inputs: true, updates_per_episode: 40}
