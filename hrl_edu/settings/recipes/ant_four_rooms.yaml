what: 2-level HAC walks the ant to a goal in another room (ant_reacher's set-up with 28 subgoals of 25 actions, the
  Euler physics and batches of 256; experiments/ant_four_rooms, arm hac_plus_fast, every run to 1M in one piece)
algo: hac
env: AntFourRooms-v0
steps: 1000000
env_kwargs: {body: heavy, subgoal: xy, physics: fast}
overrides: {ddpg.normalise_inputs: true, l0_goal_horizon: 100, eval_every: 50000, time_scales: [25, 28],
            subgoal_radius: 2.0, l0_updates_per_episode: 200, batch_size: 256}
measured: {data: data/ant_four_rooms_fast, config: hac_plus_fast}
