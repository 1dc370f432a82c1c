# ant_reacher_ablation.yaml's full set-up with HAC's subgoals (x, y, z and the two velocities) instead of x, y:
# 5 seeds, 100k env steps, to compare with that sweep's first config.
#   nohup hrl-edu sweep benchmarks/seed_tasks/ant_reacher_subgoal.yaml --out data/seed_tasks/ant_reacher_subgoal --workers 3 &
name: ant_reacher_subgoal
algo: hac
env: AntReacher-v0
steps: 100000
seeds: 5
env_kwargs: {body: heavy, subgoal: xyz_v}
overrides: {ddpg.normalise_inputs: true, time_scales: [50, 10], l0_goal_horizon: 100, l0_updates_per_episode: 200,
            subgoal_radius: 2.0, eval_every: 20000}
