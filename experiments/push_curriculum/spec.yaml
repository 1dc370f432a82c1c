name: push_curriculum
question: Does HSAC-DCL's dynamic curriculum help where it has something to choose - three push sub-goals of
  clearly different difficulty on ArmPush7DoF-v0, every training option its pick - as the paper defines it, reversed,
  or driven by learning progress, against uniform practice and flat SAC+HER with the same shaping?
tutorial: "08"
regime: On ArmReach7DoF every run of every arm reached 1.00 by 10k-15k env steps and the curriculum's probabilities
  stayed near uniform, so that task could not test it. Flat SAC+HER on the push is the first arm to pilot.
sweeps:
  dcl: {spec: dcl.yaml, runs: data/push_curriculum/dcl}
  uniform: {spec: uniform.yaml, runs: data/push_curriculum/uniform}
  flat: {spec: flat.yaml, runs: data/push_curriculum/flat}
  pilot: {spec: pilot.yaml, runs: data/push_curriculum/pilot}
arms:
  flat_sac_her: flat/sac_her_ng
  uniform: uniform/uniform
  dcl_paper: dcl/dcl_paper
  dcl_reverse: dcl/dcl_reverse
  dcl_learning_progress: dcl/dcl_learning_progress
  pilot_uniform_normalised: pilot/uniform_normalised
  pilot_uniform_normalised_256: pilot/uniform_normalised_256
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
