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
instruments: [l0_curiosity_p10, l0_curiosity_p90, l1_curiosity_p10, l1_curiosity_p90, l1_subgoal_success]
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
