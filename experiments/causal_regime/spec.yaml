name: causal_regime
question: Where does 2-level HAC, the baseline of the curiosity, learned-subgoal-space and RCHAC questions, leave
  room for an idea to show an effect either way (a sustained score of at most about 0.7, and a mean over the
  evaluations above about 0.05)?
tutorial: "05"
regime: On the one-button task (CausalDependency-v0) HAC alone ends at 0.75-1.00 and reaches 0.5 by 15k-30k env
  steps in every seed, so no arm can show a gain there. This pilot runs the same set-up, per env step, on the two-
  and three-button tasks for 1,000 episodes each.
sweeps:
  causal2: {spec: causal2.yaml, runs: data/causal_regime/causal2}
  causal2_late: {spec: causal2_late.yaml, runs: data/causal_regime/causal2_late}
  causal3: {spec: causal3.yaml, runs: data/causal_regime/causal3}
arms:
  hac_2_buttons: [causal2/default, causal2_late/default]
  hac_3_buttons: causal3/default
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: hac_2_buttons, max_sustained: 0.7, min_mean: 0.05}
