what: 2-level HAC walks the ant to a goal >= 8 m away; the ablation's best set-up (25 actions per subgoal, 20 subgoals)
algo: hac
env: AntReacher-v0
steps: 100000
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [25, 20], l0_goal_horizon: 100, l0_updates_per_episode: 200,
            subgoal_radius: 2.0, eval_every: 20000}
measured: {data: data/seed_tasks/ant_reacher_ablation, config: time_scales=25-20}
