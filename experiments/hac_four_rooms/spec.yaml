name: hac_four_rooms
question: On PointFourRooms-v0 at 60k env steps (HAC's defaults, the papers' schedule), does a third level help
  2-level HAC, does HAC need its subgoal testing, and does 2-level HAC beat flat SAC+HER at the same budget?
tutorial: "03"
regime: The reference runs of data/manifest.json (tools/make_data.py), 5 seeds of each HAC with levels, 3 without
  subgoal testing and 2 of flat SAC+HER (about 3x HAC's wall time per env step); the arms with fewer than 5 seeds
  cannot reach a verdict.
sweeps:
  reference: {runs: data/runs, made_by: "python tools/make_data.py --only hac2_FourRooms hac3_FourRooms hac2-notest_FourRooms sac-her_FourRooms --jobs 2"}
arms:
  hac2: reference/hac2_FourRooms
  hac3: reference/hac3_FourRooms
  hac2_no_subgoal_test: reference/hac2-notest_FourRooms
  sac_her: reference/sac-her_FourRooms
protocol:
  metric: eval_success_rate
  budget: 60000
  seeds: 5
  last: 3
  comparisons:
    - [hac3, hac2]
    - [hac2_no_subgoal_test, hac2]
    - [hac2, sac_her]
notes: Every run evaluates 20 fixed greedy goals every 5k env steps; HAC's evaluations fall at the first episode
  end at or past each multiple, so seeds evaluate at slightly different steps. `python benchmarks/bench_hac.py`
  measures the same 2-level set-up's training-loop speed. Experiment hac2_four_rooms_200k runs 2-level HAC to 200k.
