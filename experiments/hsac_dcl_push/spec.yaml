name: hsac_dcl_push
question: On the 7-DoF push (ArmPush7DoF-v0) at 10k env steps, does the paper's curriculum change what the
  hierarchy achieves against uniform practice?
tutorial: "08"
regime: At the floor - no variant pushes the block to its goal at this budget (flat DDPG + HER in the HER paper's
  recipe does from 120k steps, experiment seed_tasks). Scored on eval_return + 100 (steps with the block at the goal
  per 100-step episode); 3 seeds, below the 5 a verdict needs.
sweeps:
  sac_her: {spec: sac_her.yaml, runs: data/hsac_dcl/push/runs/sac_her}
  hsac: {spec: hsac.yaml, runs: data/hsac_dcl/push/runs/hsac}
  hsac_dcl: {spec: hsac_dcl.yaml, runs: data/hsac_dcl/push/runs/hsac_dcl}
arms:
  sac-her: sac_her/sac-her_ArmPush7DoF
  hsac-ng: hsac/hsac-ng_ArmPush7DoF
  dcl-paper-ng: hsac_dcl/dcl-paper-ng_ArmPush7DoF
protocol:
  metric: eval_return
  offset: 100
  seeds: 5
  last: 3
  comparisons:
    - [dcl-paper-ng, hsac-ng]
