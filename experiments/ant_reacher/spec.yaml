name: ant_reacher
question: Which of the changes from HAC as published make 2-level HAC learn AntReacher-v0, each measured at one
  fixed budget over 5 seeds, and does the best set-up hold success >= 0.8 in 4 of 5 seeds?
tutorial: "09"
regime: HAC as published (a) is the floor; the removals (d)-(f) start from (c), the best of (b)/(c) over the
  evaluations in the earlier 100k ablation (ant_reacher_ablation).
sweeps:
  attribution: {spec: attribution.yaml, runs: data/ant_reacher/attribution}
  levy: {spec: levy.yaml, runs: data/ant_reacher/levy}
arms:
  a_levy: levy/a_levy
  b_today: attribution/b_today
  c_hac_time_scales: attribution/c_hac_time_scales
  d_absolute_subgoals: attribution/d_absolute_subgoals
  e_light_body: attribution/e_light_body
  f_40_updates: attribution/f_40_updates
instruments: [l1_subgoal_success, l0_sat, l0_q_sens, l0_r0_hg]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  target: {arm: c_hac_time_scales, score: 0.8, seeds: 4}
  comparisons:
    - [c_hac_time_scales, b_today]
    - [c_hac_time_scales, a_levy]
    - [c_hac_time_scales, d_absolute_subgoals]
    - [c_hac_time_scales, e_light_body]
    - [c_hac_time_scales, f_40_updates]
