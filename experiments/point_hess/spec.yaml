name: point_hess
question: Does the hybrid learned subgoal space (hac-reg) help 2-level HAC on PointFourRooms-v0 at 25k, and does
  its stability term matter?
tutorial: "06"
regime: At the floor - neither arm learns much at this budget.
sweeps:
  hac: {spec: hac.yaml, runs: data/hess/hac}
  hac_reg: {spec: hac_reg.yaml, runs: data/hess/hac-reg}
  hac_reg_nostab: {spec: hac_reg_nostab.yaml, runs: data/hess/hac-reg-nostab}
arms:
  hac: hac/default
  hac_reg: hac_reg/default
  hac_reg_no_stability: hac_reg_nostab/default
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: hac, max_sustained: 0.7, min_mean: 0.05}
  comparisons:
    - [hac_reg, hac]
    - [hac_reg, hac_reg_no_stability]
