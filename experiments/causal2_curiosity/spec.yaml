name: causal2_curiosity
question: Does CHAC's surprise help 2-level HAC where HAC has room above it (CausalDependency2-v0), as CHAC defines
  it (min-max normalisation, eta 0.5) and with the window normalisation, against controls matched in the intrinsic
  reward's mean and spread and with the surprise shuffled?
tutorial: "05"
regime: The baseline is causal_regime's two-button HAC arm (same set-up, budget and seeds).
sweeps:
  main: {spec: sweep.yaml, runs: data/causal2_curiosity}
  hac: {runs: data/causal_regime/causal2, from: causal_regime}
  hac_late: {runs: data/causal_regime/causal2_late, from: causal_regime}
arms:
  hac: [hac/default, hac_late/default]
  surprise_minmax: main/surprise_minmax
  surprise_window: main/surprise_window
  matched_window: main/matched_window
  shuffled_window: main/shuffled_window
notes: "CHAC's min-max range freezes once a level's buffer has been filled, while the forward model is still young
  and its errors large; later errors sit far below that maximum, so r_c = (e - e_min) / (e_max - e_min) - 1 is -1 in
  practically every batch at the end (the instruments: the 10% and 90% quantiles of r_c are both -1.00 at level 0 in
  every seed). The reward the levels learn from is then r = 0.5 r_e - 0.5: -1 on a step that misses, as for HAC, but
  -0.5 instead of 0 on the step that reaches the goal, so a success is worth half as much against a miss. Level 0
  reaches the top level's subgoals as often as under HAC (l1_subgoal_success 0.77-0.82 against 0.74-0.82), so the
  loss is in what the levels learn about reaching the goal, a candidate reason this sweep does not test on its own.
  With the window normalisation r_c keeps moving (level 0's 10%-90% at the end about -0.98 to -0.57) but its mean
  is about -0.82, so most of it is again a constant offset and a success still earns half of HAC's gap over a miss;
  worse than HAC before Holm's adjustment and inconclusive after it over the family of 8 (adjusted p 0.050 and
  0.077); both controls, matched and shuffled, are inconclusive against it. Seeds of one arm may come from different commits of the same code path; each run's config.json names its commit."
instruments: [l0_curiosity_p10, l0_curiosity_mean, l0_curiosity_p90, l1_curiosity_p10, l1_curiosity_p90, l1_subgoal_success]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: hac, max_sustained: 0.7, min_mean: 0.05}
  comparisons:
    - [surprise_minmax, hac]
    - [surprise_window, hac]
    - [surprise_window, matched_window]
    - [surprise_window, shuffled_window]
