name: tuned_preset
question: Does 2-level HAC with `--preset tuned` (before its normalised inputs for CausalDependency-v0) learn
  UR5Reacher-v0 and CausalDependency-v0 in 100k env steps, and AntReacher-v0 with the heavy body in 180k?
tutorial: "04"
regime: The reference runs of data/manifest.json (entries learn_ur5, learn_causal_raw, learn_ant), 2 seeds of UR5
  and one of each other task, sized to fit one working session on one core; no arm reaches the 5 seeds of a
  verdict, so the table shows where each task stands, not an answer. Tutorial 09 diagnoses the two that fail, and
  experiment seed_tasks re-measures the tasks with the set-ups that came of it.
sweeps:
  ur5: {runs: data/runs, made_by: "python tools/make_data.py --only learn_ur5"}
  causal: {runs: data/runs, made_by: "python tools/make_data.py --only learn_causal"}
  ant: {runs: data/runs, made_by: "python tools/make_data.py --only learn_ant"}
arms:
  ur5: ur5/learn_ur5
  causal_raw: causal/learn_causal
  ant: ant/learn_ant
protocol:
  metric: eval_success_rate
  budget: {ur5: 100000, causal: 100000, ant: 180000}
  seeds: 5
  last: 3
notes: Each run's config.json records its command and commit. `--preset tuned` has changed since these runs (it now
  normalises CausalDependency-v0's inputs), so the make_data commands above make today's set-up, not these runs';
  the manifest keeps these as learn_causal_raw. Tutorial 04 traces their greedy episodes.
