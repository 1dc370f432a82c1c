name: push_curriculum
question: Does HSAC-DCL's dynamic curriculum help where it has something to choose - three push sub-goals of
  clearly different difficulty on ArmPush7DoF-v0, every training option its pick - as the paper defines it, reversed,
  or driven by learning progress, against uniform practice and flat SAC+HER with the same shaping?
tutorial: "08"
regime: On ArmReach7DoF every run of every arm reached 1.00 by 10k-15k env steps and the curriculum's probabilities
  stayed near uniform, so that task could not test it. On the push, the baseline (HSAC, uniform practice) was piloted
  first, one seed at the budget. With raw inputs it stayed at the floor (sustained 0.03, mean over evaluations 0.03);
  with normalised inputs it learns and leaves room above it (sustained 0.12, mean 0.09), so every arm normalises its
  inputs, and that pilot run is seed 0 of the uniform arm. A baseline this low leaves little room for a harmful
  curriculum to show.
sweeps:
  dcl: {spec: dcl.yaml, runs: data/push_curriculum/dcl}
  uniform: {spec: uniform.yaml, runs: data/push_curriculum/uniform}
  flat: {spec: flat.yaml, runs: data/push_curriculum/flat}
  pilot: {spec: pilot.yaml, runs: data/push_curriculum/pilot}
  raw: {spec: raw.yaml, runs: data/push_curriculum/raw}
arms:
  flat_sac_her: flat/sac_her_ng
  uniform: [pilot/uniform_normalised, uniform/uniform]
  dcl_paper: dcl/dcl_paper
  dcl_reverse: dcl/dcl_reverse
  dcl_learning_progress: dcl/dcl_learning_progress
  pilot_uniform_raw: raw/uniform
instruments: [p_behind, p_nudge, p_push]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  baseline: {arm: uniform, max_sustained: 0.7, min_mean: 0.05}
  comparisons:
    - [dcl_paper, uniform]
    - [dcl_reverse, uniform]
    - [dcl_learning_progress, uniform]
    - [uniform, flat_sac_her]
