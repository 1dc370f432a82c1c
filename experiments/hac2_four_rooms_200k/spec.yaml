name: hac2_four_rooms_200k
question: Does 2-level HAC with HAC's defaults (the papers' schedule of 40 updates of 1024 per level per episode)
  hold greedy success >= 0.9 on PointFourRooms-v0 in 4 of 5 seeds at 200k env steps?
tutorial: "03"
regime: HAC's own task and schedule at the target's budget; experiment hac_four_rooms has the same settings at 60k
  env steps.
sweeps:
  main: {spec: sweep.yaml, runs: data/hac2_four_rooms_200k}
arms:
  hac2: main/default
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  target: {arm: hac2, score: 0.9, seeds: 4}
notes: Seeds 2, 3 and 4 were stopped at the first evaluation at or after their first success >= 0.9, short of
  the budget, so the protocol counts them as cut short; their checkpoints were not kept, so `hrl-edu
  run-experiment hac2_four_rooms_200k` trains them again from the start. Each seed's first evaluation >= 0.9 (a
  first-passage instrument, not the protocol's score) is in `data/hac2_four_rooms_200k/summary.json`, written by
  `python experiments/hac2_four_rooms_200k/summarise.py data/hac2_four_rooms_200k`. The runs were trained one at a
  time on 2 shared cores; their wall times are in each run's metrics.csv.
