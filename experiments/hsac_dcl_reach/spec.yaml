name: hsac_dcl_reach
question: On the 7-DoF reach (ArmReach7DoF-v0) at 100k env steps, do HSAC-DCL's pieces - Ng shaping, the
  decomposition into sub-controllers, the dynamic curriculum - each make the arm reach its goals sooner?
tutorial: "08"
regime: Every run ends at greedy success 1.00, so success cannot tell the arms apart; the score is an evaluation's
  return on the paper's +1/0 scale (eval_return + 50, the steps spent at the goal per 50-step episode), whose mean
  over evaluations is the paper's "average reward" and credits reaching the goal sooner.
sweeps:
  sac_her: {spec: sac_her.yaml, runs: data/hsac_dcl/arm_reach_100k/runs/sac_her}
  hsac: {spec: hsac.yaml, runs: data/hsac_dcl/arm_reach_100k/runs/hsac}
  hsac_dcl: {spec: hsac_dcl.yaml, runs: data/hsac_dcl/arm_reach_100k/runs/hsac_dcl}
arms:
  sac-her: sac_her/sac-her_ArmReach7DoF
  sac-her-ng: sac_her/sac-her-ng_ArmReach7DoF
  hsac-ng: hsac/hsac-ng_ArmReach7DoF
  dcl-paper-ng: hsac_dcl/dcl-paper-ng_ArmReach7DoF
protocol:
  metric: eval_return
  offset: 50
  seeds: 5
  last: 3
  comparisons:
    - [sac-her-ng, sac-her]       # Ng shaping in flat SAC + HER
    - [hsac-ng, sac-her-ng]       # the decomposition, same shaping
    - [dcl-paper-ng, hsac-ng]     # the paper's curriculum against uniform practice
    - [dcl-paper-ng, sac-her]     # HSAC-DCL against the practitioner's baseline
