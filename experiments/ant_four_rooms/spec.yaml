name: ant_four_rooms
question: Does AntReacher's best set-up (at HAC's physics, and with the speed switches) hold greedy success >= 0.5 on AntFourRooms-v0 in 3 of 5 seeds within 1M env
  steps, each run trained in one piece?
tutorial: "09"
regime: The earlier runs (experiments/seed_tasks, H = (50, 14)) were each restarted twice from a checkpoint with
  an empty replay buffer and stopped at 575k-625k, so they are cut short and not one experiment.
sweeps:
  main: {spec: sweep.yaml, runs: data/ant_four_rooms}
  fast: {spec: fast.yaml, runs: data/ant_four_rooms_fast}
arms:
  hac_plus: main/hac_plus
  hac_plus_fast: fast/hac_plus_fast
instruments: [l1_subgoal_success, l0_sat]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  target:
    - {arm: hac_plus, score: 0.5, seeds: 3}
    - {arm: hac_plus_fast, score: 0.5, seeds: 3}
