name: causal2_learned_space
question: Does HESS's learned subgoal space, as HESS defines it, let 2-level HAC learn as well as the hand-designed
  space where HAC has room above it (CausalDependency2-v0), and does it help curious HAC (RCHAC's question, as a 2x2
  of {hand-designed, learned space} x {no curiosity, curiosity})?
tutorial: "07"
regime: The baseline is causal_regime's two-button HAC arm; CHAC is causal2_curiosity's surprise_minmax arm (same
  set-up, budget and seeds).
sweeps:
  hess: {spec: hess.yaml, runs: data/causal2_learned_space/hess}
  rchac: {spec: rchac.yaml, runs: data/causal2_learned_space/rchac}
  hac: {runs: data/causal_regime/causal2, from: causal_regime}
  hac_late: {runs: data/causal_regime/causal2_late, from: causal_regime}
  chac: {runs: data/causal2_curiosity, from: causal2_curiosity}
arms:
  hac: [hac/default, hac_late/default]
  chac: chac/surprise_minmax
  hess: hess/hess
  rchac_hess: rchac/rchac_hess
  hess_sparse_low_level: hess/hess_sparse_low_level
  hess_no_active: hess/hess_no_active
  hess_critic_anchors: hess/hess_critic_anchors
instruments: [l1_subgoal_success, eval_l1_hit_policy, l1_hit_active, l1_hit_policy, phi_drift]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: hac, max_sustained: 0.7, min_mean: 0.05}
  comparisons:
    - [hess, hac]
    - [rchac_hess, chac]
    - [rchac_hess, hess]
    - [chac, hac]
    - [hess, hess_sparse_low_level]
    - [hess, hess_no_active]
    - [hess, hess_critic_anchors]
