name: hsac_dcl_reach_10k
question: On the 7-DoF reach (ArmReach7DoF-v0) at 10k env steps, how do HSAC-DCL's variants (curriculum off, the
  paper's, reversed, learning progress; Ng or the paper's shaping) compare with flat SAC, with and without HER?
tutorial: "08"
regime: A first look with 3 seeds per variant, below the 5 a verdict needs; flat SAC + HER solves the task in some
  seeds by the budget and SAC without HER in none. Scored like hsac_dcl_reach, on eval_return + 50 (steps at the goal
  per 50-step episode).
sweeps:
  sac: {spec: sac.yaml, runs: data/hsac_dcl/runs/sac}
  sac_her: {spec: sac_her.yaml, runs: data/hsac_dcl/runs/sac_her}
  hsac: {spec: hsac.yaml, runs: data/hsac_dcl/runs/hsac}
  hsac_dcl: {spec: hsac_dcl.yaml, runs: data/hsac_dcl/runs/hsac_dcl}
arms:
  sac: sac/sac_ArmReach7DoF
  sac-her: sac_her/sac-her_ArmReach7DoF
  hsac-ng: hsac/hsac-ng_ArmReach7DoF
  hsac-paper: hsac/hsac-paper_ArmReach7DoF
  dcl-paper-ng: hsac_dcl/dcl-paper-ng_ArmReach7DoF
  dcl-reverse-ng: hsac_dcl/dcl-reverse-ng_ArmReach7DoF
  dcl-lp-ng: hsac_dcl/dcl-lp-ng_ArmReach7DoF
  dcl-paper-paper: hsac_dcl/dcl-paper-paper_ArmReach7DoF
  dcl-reverse-paper: hsac_dcl/dcl-reverse-paper_ArmReach7DoF
  dcl-lp-paper: hsac_dcl/dcl-lp-paper_ArmReach7DoF
protocol:
  metric: eval_return
  offset: 50
  seeds: 5
  last: 3
  comparisons:
    - [hsac-ng, sac]              # the hierarchy with Ng shaping against flat SAC without HER (the paper's baseline)
    - [dcl-paper-ng, hsac-ng]     # the paper's curriculum against uniform practice
    - [dcl-reverse-ng, hsac-ng]   # the reversed curriculum
    - [dcl-lp-ng, hsac-ng]        # learning progress
    - [hsac-paper, hsac-ng]       # the paper's shaping against Ng's
    - [dcl-paper-ng, sac-her]     # HSAC-DCL against SAC + HER
