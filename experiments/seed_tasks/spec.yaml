name: seed_tasks
question: Do the seed papers' tasks learn with the set-ups of this package, judged on what each run holds at its
  fixed budget (the sustained score) rather than on its best single evaluation?
tutorial: "09"
regime: The first set-ups that learned each task. The AntReacher runs stopped at their first evaluation >= 0.8 and
  the AntFourRooms runs between 575k and 625k of their 1M budget, so under this protocol they are cut short; the
  ant_reacher experiment re-measures AntReacher with every run to its budget.
sweeps:
  ant_reacher: {spec: ant_reacher.yaml, runs: data/seed_tasks/ant_reacher}
  ant_four_rooms: {spec: ant_four_rooms.yaml, runs: data/seed_tasks/ant_four_rooms}
  causal: {spec: causal.yaml, runs: data/seed_tasks/causal}
  push: {spec: push.yaml, runs: data/seed_tasks/push}
arms:
  ant_reacher: ant_reacher/default
  ant_four_rooms: ant_four_rooms/default
  causal_normalised: causal/ddpg.normalise_inputs=true
  causal_raw: causal/ddpg.normalise_inputs=false
  push: push/default
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  target:
    - {arm: ant_reacher, score: 0.8, seeds: 2}
    - {arm: ant_four_rooms, score: 0.5, seeds: 2}
    - {arm: causal_normalised, score: 0.5, seeds: 2}
    - {arm: push, score: 0.5, seeds: 2}
  comparisons:
    - [causal_normalised, causal_raw]
