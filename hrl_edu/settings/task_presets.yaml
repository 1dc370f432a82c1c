# Per-task values of HAC's named presets (hrl_edu.hac.PRESETS), applied on top of PRESETS[preset]:
#   {task: {preset: {hac field: value, ..., ddpg: {ddpg field: value}}}}
# "levy" = Levy's HAC code (design_agent_and_env.py per task), "chac" = CHAC's defaults; both are the papers'
# set-ups (docs/reference.md sections 1-2). "tuned" = hrl-edu's learnability runs (tutorial 04); what each one
# reached is in docs/reference.md section 8, and the set-ups that learn are the recipes (`hrl-edu recipes`).
AntReacher-v0:
  levy: {levels: 2, time_scales: [23, 23], learning_starts_episodes: 25, atomic_noise: 0.2, subgoal_noise: 0.2,
         random_action_prob: 0.3}
  chac: {levels: 2, time_scales: [27, 27], learning_starts_episodes: 30}
  # 20 primitive steps per subgoal, 25 subgoals fill the 500-step episode. It does not learn: the set-up that
  # does needs two env arguments, so it is the recipe ant_reacher, not a preset.
  tuned: {time_scales: [20, 25], updates_per_episode: 100}
AntFourRooms-v0:
  levy: {levels: 2, time_scales: [27, 27], learning_starts_episodes: 30, atomic_noise: 0.2, subgoal_noise: 0.2,
         random_action_prob: 0.3}
  chac: {levels: 2, time_scales: [27, 27], learning_starts_episodes: 30}
UR5Reacher-v0:
  levy: {levels: 2, time_scales: [25, 25], atomic_noise: 0.1, subgoal_noise: 0.03, random_action_prob: 0.2}
  # Levy's time scales (25 x 25 covers the 600-step episode) with more, smaller updates per episode than HAC's.
  tuned: {time_scales: [25, 25], atomic_noise: 0.1, subgoal_noise: 0.1, updates_per_episode: 300}
  chac: {levels: 2, time_scales: [27, 27], learning_starts_episodes: 30}
CausalDependency-v0:
  chac: {levels: 2, time_scales: [27, 27], learning_starts_episodes: 30}
  # 10 rod moves reach a subgoal across the goal area, 5 subgoals fill the 50-step episode (button first, then the
  # goal); normalised inputs because the positions vary little around one point, so raw inputs look constant.
  tuned: {time_scales: [10, 5], updates_per_episode: 20, ddpg: {normalise_inputs: true}}
GoalPendulum-v0:
  levy: {levels: 2, time_scales: [32, 32], atomic_noise: 0.1, subgoal_noise: 0.1, random_action_prob: 0.2}
