name: causal_regime
question: Where does 2-level HAC, the baseline of the curiosity, learned-subgoal-space and RCHAC questions, leave
  room for an idea to show an effect either way (a sustained score of at most about 0.7, and a mean over the
  evaluations above about 0.05)?
tutorial: "05"
regime: On the one-button task (CausalDependency-v0) HAC alone ends at 0.75-1.00 and reaches 0.5 by 15k-30k env
  steps in every seed, so no arm can show a gain there. This pilot runs the same set-up, per env step, on the two-button
  task for 1,000 episodes of up to 100 steps (100k env steps).
sweeps:
  causal2: {spec: causal2.yaml, runs: data/causal_regime/causal2}
  causal2_late: {spec: causal2_late.yaml, runs: data/causal_regime/causal2_late}
arms:
  hac_2_buttons: [causal2/default, causal2_late/default]
notes: A three-button pilot (150k env steps) was started beside it and stopped after 15k steps to give its core
  to the two-button seeds; it has no result. The first sweep (causal2.yaml) was launched for seeds 0-4 and stopped
  once seed 2 had finished, while causal2_late.yaml trained seeds 3 and 4 in a second process with the same settings.
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: hac_2_buttons, max_sustained: 0.7, min_mean: 0.05}
