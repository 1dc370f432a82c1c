name: ant_reacher_ablation
question: On 2-level HAC AntReacher-v0 (the heavy body, x-y subgoals, relative subgoals within 2 m, normalised
  inputs, H = (50, 10), level-0 hindsight goals over 100 steps, 200 level-0 updates per episode), what does putting
  back each of HAC's own settings, one at a time, do at 100k env steps?
tutorial: "09"
sweeps:
  main: {spec: sweep.yaml, runs: data/seed_tasks/ant_reacher_ablation}
arms:
  full: main/default
  hac_time_scales: main/time_scales=25-20
  l0_goals_within_attempt: main/l0_goal_horizon=0
  l0_40_updates: main/l0_updates_per_episode=40
  hac_subgoals_xyz_v: main/env.subgoal=xyz_v
instruments: [l1_subgoal_success, l0_sat, l0_r0_hg]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  comparisons:
    - [hac_time_scales, full]
    - [l0_goals_within_attempt, full]
    - [l0_40_updates, full]
    - [hac_subgoals_xyz_v, full]
