what: '2-level HAC walks the ant to a goal >= 8 m away: HAC plus the heavy body, x-y subgoals, normalised inputs,
  relative subgoals within 2 m, level-0 hindsight goals over 100 steps and 200 level-0 updates per episode, at
  HAC''s time scales (25, 20) (ant_reacher''s arm c; the ant_reacher changes measured on its fast twin h, which
  adds the Euler physics and batches of 256)'
algo: hac
env: AntReacher-v0
steps: 200000
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [25, 20], l0_goal_horizon: 100, l0_updates_per_episode: 200,
            subgoal_radius: 2.0, eval_every: 20000}
measured: {data: data/ant_reacher/attribution, config: c_hac_time_scales}
attributed:
  - {change: 200 level-0 updates per episode (HAC 40), experiment: ant_reacher,
     with: h_fast_physics_batch256, without: h_f_40_updates}
  - {change: relative subgoals within 2 m (HAC absolute), experiment: ant_reacher,
     with: h_fast_physics_batch256, without: h_d_absolute_subgoals}
  - {change: the heavy body (HAC its light one), experiment: ant_reacher,
     with: h_fast_physics_batch256, without: h_e_light_body}
  - {change: 'H = (25, 20), HAC''s, over the earlier (50, 10)', experiment: ant_reacher,
     with: h_fast_physics_batch256, without: h_b_time_scales_50_10}
  - {change: 'x-y subgoals (HAC x, y, z, two velocities), at H = (50, 10)', experiment: ant_reacher_ablation,
     with: full, without: hac_subgoals_xyz_v}
  - {change: 'level-0 hindsight goals over 100 steps (HAC within the attempt), at H = (50, 10)',
     experiment: ant_reacher_ablation, with: full, without: l0_goals_within_attempt}
  - {change: 'normalised inputs (level 0 alone, goals 1-3 m)', experiment: ant_level0, with: normalised, without: raw}
