name: causal_learned_space
question: Does the hybrid learned subgoal space (HESS's representation and stability term, with HAC's sparse
  low-level hit test) help 2-level HAC and curious HAC on CausalDependency-v0, and do the stability term and longer
  representation rounds matter?
tutorial: "07"
regime: At the ceiling for HAC (see causal_curiosity). hac-reg here is a hybrid, not HESS - its low level is trained
  on HAC's sparse hit test, not HESS's dense reward in the learned space, and RCHAC's anchors are ranked by the
  critic, not by the triplet loss.
sweeps:
  hess: {spec: hess.yaml, runs: data/seed_tasks/causal_hess}
  hess_long: {spec: hess_long.yaml, runs: data/seed_tasks/causal_hess_long}
  rchac: {spec: rchac.yaml, runs: data/seed_tasks/causal_rchac}
  curiosity: {runs: data/seed_tasks/causal_curiosity, from: causal_curiosity}
arms:
  hac: curiosity/curiosity.eta=1.0
  chac: curiosity/curiosity.signal=surprise
  hac_reg: hess/default
  hac_reg_5000_steps: hess_long/regularisation.steps_per_update=5000
  rchac: rchac/regularisation.stable_coeff=0.1
  rchac_no_stability: rchac/regularisation.stable_coeff=0
instruments: [l1_subgoal_success, phi_drift]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: hac, max_sustained: 0.7, min_mean: 0.05}
  comparisons:
    - [hac_reg, hac]
    - [rchac, chac]
    - [rchac, rchac_no_stability]
    - [hac_reg_5000_steps, hac_reg]
notes: "Every rchac arm here ranked the anchored states by the top critic with the goal and the action in each other's
  places: the critic ranking (`HACReg.top_values`) called `critic(s, g, a)` where the critic takes (obs, action, goal), and both
  are 2-D here, so nothing failed. It was found by mutation testing and fixed in rchac.top_values; these runs were
  made before the fix, so their numbers measure a ranking by that swapped value, not by Q. The hac-reg arms rank by
  the triplet loss and are not affected. A rerun at the fixed code would be another arm."
