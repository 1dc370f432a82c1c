name: causal_curiosity
question: Does CHAC's surprise help 2-level HAC on CHAC's own task (CausalDependency-v0), against the constant
  control (the same reward rescaling without the surprise) and HAC alone (eta = 1)?
tutorial: "05"
regime: At the ceiling - HAC alone ends at 0.75-1.00 and reaches 0.5 by 15k-30k env steps in every seed, so this
  task cannot show a gain; the causal_regime pilot looks for a task that can.
sweeps:
  main: {spec: sweep.yaml, runs: data/seed_tasks/causal_curiosity}
arms:
  surprise: main/curiosity.signal=surprise
  constant: main/curiosity.signal=constant
  hac: main/curiosity.eta=1.0
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: hac, max_sustained: 0.7, min_mean: 0.05}
  comparisons:
    - [surprise, constant]
    - [surprise, hac]
    - [constant, hac]
