what: 2-level HAC walks the ant to a goal >= 8 m away; ant_reacher's arm c (HAC's 25 actions per
  subgoal and 20 subgoals, plus the changes the ant_reacher experiment attributes)
algo: hac
env: AntReacher-v0
steps: 200000
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [25, 20], l0_goal_horizon: 100, l0_updates_per_episode: 200,
            subgoal_radius: 2.0, eval_every: 20000}
measured: {data: data/ant_reacher/attribution, config: c_hac_time_scales}
