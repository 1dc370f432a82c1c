name: rchac
question: Does HESS's regularised, learned subgoal space improve Curious HAC (the RCHAC report's question), and
  HAC without curiosity, on PointFourRooms-v0, UR5Reacher-v0 and CausalDependency-v0? With a control (is CHAC's
  gain surprise, or the rescaling of its reward?) and the report's ablations (RCHAC's eta, its time scales).
tutorial: "07"
regime: 3 seeds per arm (2 for the ablations), below the 5 a verdict needs, at budgets (30k-50k env steps) where
  HAC learns part of PointFourRooms and UR5Reacher and almost nothing of CausalDependency (these runs predate the
  normalised inputs of its tuned preset). Experiments causal_learned_space and point_hess re-ask the learned space
  with 5 seeds, point_curiosity the control.
sweeps:
  point_chac: {spec: point_chac.yaml, runs: data/rchac/runs/point_chac}
  point_hac: {spec: point_hac.yaml, runs: data/rchac/runs/point_hac}
  point_hac_reg: {spec: point_hac_reg.yaml, runs: data/rchac/runs/point_hac_reg}
  point_rchac: {spec: point_rchac.yaml, runs: data/rchac/runs/point_rchac}
  point_rchac_eta: {spec: point_rchac_eta.yaml, runs: data/rchac/runs/point_rchac_eta}
  ur5_chac: {spec: ur5_chac.yaml, runs: data/rchac/runs/ur5_chac}
  ur5_hac: {spec: ur5_hac.yaml, runs: data/rchac/runs/ur5_hac}
  ur5_hac_reg: {spec: ur5_hac_reg.yaml, runs: data/rchac/runs/ur5_hac_reg}
  ur5_rchac: {spec: ur5_rchac.yaml, runs: data/rchac/runs/ur5_rchac}
  causal_chac: {spec: causal_chac.yaml, runs: data/rchac/runs/causal_chac}
  causal_hac: {spec: causal_hac.yaml, runs: data/rchac/runs/causal_hac}
  causal_hac_reg: {spec: causal_hac_reg.yaml, runs: data/rchac/runs/causal_hac_reg}
  causal_rchac: {spec: causal_rchac.yaml, runs: data/rchac/runs/causal_rchac}
  causal_rchac_h: {spec: causal_rchac_h.yaml, runs: data/rchac/runs/causal_rchac_h}
arms:
  Point_chac-const: point_chac/Point_chac-const
  Point_chac: point_chac/Point_chac
  Point_hac: point_hac/Point_hac
  Point_hac-reg: point_hac_reg/Point_hac-reg
  Point_rchac: point_rchac/Point_rchac
  Point_rchac-eta0.25: point_rchac_eta/Point_rchac-eta0.25
  Point_rchac-eta0.75: point_rchac_eta/Point_rchac-eta0.75
  UR5_chac: ur5_chac/UR5_chac
  UR5_hac: ur5_hac/UR5_hac
  UR5_hac-reg: ur5_hac_reg/UR5_hac-reg
  UR5_rchac: ur5_rchac/UR5_rchac
  Causal_chac: causal_chac/Causal_chac
  Causal_hac: causal_hac/Causal_hac
  Causal_hac-reg: causal_hac_reg/Causal_hac-reg
  Causal_rchac: causal_rchac/Causal_rchac
  Causal_rchac-H10: causal_rchac_h/Causal_rchac-H10
  Causal_rchac-H50: causal_rchac_h/Causal_rchac-H50
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  comparisons:
    - [Point_rchac, Point_chac]         # Point: the report's question
    - [Point_hac-reg, Point_hac]        # Point: the learned space without curiosity
    - [Point_chac, Point_hac]           # Point: curiosity in the hand-designed space
    - [Point_rchac, Point_hac]          # Point: both changes together
    - [Point_chac, Point_chac-const]    # Point: the control: surprise against the rescaling alone
    - [Point_chac-const, Point_hac]     # Point: the rescaling alone
    - [UR5_rchac, UR5_chac]             # UR5: the report's question
    - [UR5_hac-reg, UR5_hac]            # UR5: the learned space without curiosity
    - [UR5_chac, UR5_hac]               # UR5: curiosity in the hand-designed space
    - [UR5_rchac, UR5_hac]              # UR5: both changes together
    - [Causal_rchac, Causal_chac]       # Causal: the report's question
    - [Causal_hac-reg, Causal_hac]      # Causal: the learned space without curiosity
    - [Causal_chac, Causal_hac]         # Causal: curiosity in the hand-designed space
    - [Causal_rchac, Causal_hac]        # Causal: both changes together
notes: "Every rchac arm here ranked the anchored states by the top critic with the goal and the action in each other's
  places: the critic ranking (`HACReg.top_values`) called `critic(s, g, a)` where the critic takes (obs, action, goal), and both
  are 2-D here, so nothing failed. It was found by mutation testing and fixed in rchac.top_values; these runs were
  made before the fix, so their numbers measure a ranking by that swapped value, not by Q. The hac-reg arms rank by
  the triplet loss and are not affected. A rerun at the fixed code would be another arm."
