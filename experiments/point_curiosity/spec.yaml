name: point_curiosity
question: Does CHAC's surprise beat the constant control (the same reward rescaling) on PointFourRooms-v0 at 25k?
tutorial: "05"
regime: At the floor - neither arm learns much at this budget.
sweeps:
  main: {spec: sweep.yaml, runs: data/curiosity/runs}
arms:
  surprise: main/curiosity.signal=surprise
  constant: main/curiosity.signal=constant
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: constant, max_sustained: 0.7, min_mean: 0.05}
  comparisons:
    - [surprise, constant]
