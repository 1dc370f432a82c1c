name: maze
question: On gymnasium-robotics' PointMaze_UMaze-v3 through the adapter, does 2-level HAC learn like flat SAC+HER?
tutorial: "10"
sweeps:
  hac: {spec: hac.yaml, runs: data/maze/hac}
  sac_her: {spec: sac-her.yaml, runs: data/maze/sac-her}
arms:
  hac: hac/default
  sac_her: sac_her/default
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  comparisons:
    - [hac, sac_her]
