# The hierarchy's remaining switches, one at a time, on 2-level HAC AntReacher-v0: 5 seeds per config, 100k env
# steps (where the full set-up first reaches 0.2-1.0 in ant_reacher.yaml). Each config changes one setting of
# ant_reacher.yaml back: level 0's hindsight goals from its own attempt only (HAC), 25 actions per subgoal with
# 20 subgoals (H0 = 25), HAC's 40 level-0 updates per episode, and HAC's subgoals (x, y, z and the two velocities,
# an env argument) instead of x, y. About 3 hours on 2 cores, resumable:
#   nohup hrl-edu sweep experiments/ant_reacher_ablation/sweep.yaml --out data/seed_tasks/ant_reacher_ablation --workers 3 &
#   hrl-edu report --compare ant_reacher_ablation
name: ant_reacher_ablation
algo: hac
env: AntReacher-v0
steps: 100000
seeds: 5
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [50, 10], l0_goal_horizon: 100, l0_updates_per_episode: 200,
            subgoal_radius: 2.0, eval_every: 20000}
configs:
  - {}
  - {l0_goal_horizon: 0}
  - {time_scales: [25, 20]}
  - {l0_updates_per_episode: 40}
  - {env.subgoal: xyz_v}
