name: ant_reacher_fast
question: Do the speed switches of benchmarks/bench_ant_speed.py (the ant's Euler physics, batches of 256 or 128) keep
  what the chosen AntReacher set-up learns at its fixed budget, over the same 5 seeds?
tutorial: "09"
regime: The reference is ant_reacher's arm c (HAC's time scales, 200k), whose seeds end near 1.0, so the sustained
  score can show a loss but not a gain; the mean over evaluations (how soon it learns) has room both ways.
sweeps:
  fast: {spec: fast.yaml, runs: data/ant_reacher_fast/fast}
  attribution: {runs: data/ant_reacher/attribution, from: ant_reacher}
arms:
  c_hac_time_scales: attribution/c_hac_time_scales
  h_fast_physics_batch256: fast/h_fast_physics_batch256
  i_fast_physics_batch128: fast/i_fast_physics_batch128
  g_fast_physics: fast/g_fast_physics
instruments: [l1_subgoal_success, l0_sat, l0_q_sens]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  comparisons:
    - [h_fast_physics_batch256, c_hac_time_scales]
    - [i_fast_physics_batch128, c_hac_time_scales]
    - [g_fast_physics, c_hac_time_scales]
