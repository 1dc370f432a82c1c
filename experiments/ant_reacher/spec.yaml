name: ant_reacher
question: Which of the changes from HAC as published make 2-level HAC learn AntReacher-v0, each measured at one
  fixed budget over 5 seeds, and does the best set-up hold success >= 0.8 in 4 of 5 seeds?
tutorial: "09"
regime: HAC as published (a) is the floor. (c), the best of (b)/(c) over the evaluations in the earlier 100k
  ablation (ant_reacher_ablation), ends near 1.0; its fast twin h (ant_reacher_fast, no difference detected) is the
  base the removals start from, at half the cost, so each removal's sustained score can show a loss, and its mean
  over evaluations (how soon it learns) an effect either way.
sweeps:
  attribution: {spec: attribution.yaml, runs: data/ant_reacher/attribution}
  removals_fast: {spec: removals_fast.yaml, runs: data/ant_reacher/removals_fast}
  levy: {spec: levy.yaml, runs: data/ant_reacher/levy}
  fast: {runs: data/ant_reacher_fast/fast, from: ant_reacher_fast}
arms:
  a_levy: levy/a_levy
  b_today: attribution/b_today
  c_hac_time_scales: attribution/c_hac_time_scales
  h_fast_physics_batch256: fast/h_fast_physics_batch256
  h_b_time_scales_50_10: removals_fast/h_b_time_scales_50_10
  h_d_absolute_subgoals: removals_fast/h_d_absolute_subgoals
  h_e_light_body: removals_fast/h_e_light_body
  h_f_40_updates: removals_fast/h_f_40_updates
instruments: [l1_subgoal_success, l0_sat, l0_q_sens, l0_r0_hg]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  target:
    - {arm: c_hac_time_scales, score: 0.8, seeds: 4}
    - {arm: h_fast_physics_batch256, score: 0.8, seeds: 4}
  comparisons:
    - [h_fast_physics_batch256, a_levy]
    - [h_fast_physics_batch256, h_b_time_scales_50_10]
    - [h_fast_physics_batch256, h_d_absolute_subgoals]
    - [h_fast_physics_batch256, h_e_light_body]
    - [h_fast_physics_batch256, h_f_40_updates]
