# 2-level HAC on AntReacher-v0 (walk the torso to a goal >= 8 m away), 300k env steps per run, 3 seeds.
#   hrl-edu sweep experiments/seed_tasks/ant_reacher.yaml --out data/seed_tasks/ant_reacher --workers 3
#   hrl-edu report data/seed_tasks/ant_reacher --threshold 0.8
# What differs from HAC's code, and why (each measured; see experiments/seed_tasks/README.md and tutorial 09):
#   body heavy            HAC's light body flips onto its back under random torques and stays there
#   subgoal xy            level 0 is sent to positions; HAC's subgoals also ask for a velocity
#   normalise_inputs      running mean/std of obs and goal (OpenAI HER): level 0 alone learns with it only
#   time_scales 50, 10    level 0 gets 50 actions per subgoal (it walks ~1-2 m in 50), 10 subgoals fill 500
#   subgoal_radius 2      relative subgoals within 2 m (HIRO): absolute ones fell out of level 0's reach
#   l0_goal_horizon 100   level 0's hindsight goals up to 100 steps ahead, not only within its attempt
#   l0_updates 200        200 updates of level 0 per episode (HAC: 40 for every level)
name: ant_reacher
algo: hac
env: AntReacher-v0
steps: 300000
seeds: 3
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [50, 10], l0_goal_horizon: 100, l0_updates_per_episode: 200,
            subgoal_radius: 2.0, eval_every: 20000}
