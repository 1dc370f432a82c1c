name: arm_control
question: Does flat SAC+HER learn the 7-DoF reach as well with 7 joint commands as with Cartesian fingertip moves?
tutorial: "08"
regime: Both arms reach 1.00 by the budget, so only the mean over evaluations (learning speed) can tell them apart.
sweeps:
  main: {spec: sweep.yaml, runs: data/arm_control}
arms:
  cartesian: main/env.control=ee
  joint: main/env.control=joint
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  comparisons:
    - [joint, cartesian]
