what: 2-level HAC walks the ant to a goal in another room (ant_reacher's settings, 14 subgoals of 50 actions)
algo: hac
env: AntFourRooms-v0
steps: 1000000
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [50, 14], subgoal_radius: 2.0, l0_goal_horizon: 100,
            l0_updates_per_episode: 200, eval_every: 25000}
measured: {data: data/seed_tasks/ant_four_rooms, config: default}
