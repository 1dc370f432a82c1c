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
notes: The two sweeps were first run at commit db9e869 (3 seeds, 2 runs at once on 2 shared cores) without keeping
  their run directories, so the protocol cannot judge that look. What it recorded, the final greedy success per seed
  at 20k env steps (HAC 0.25, 0.65, 0.70; SAC+HER 0.80, 0.80, 0.75; a random policy scores about 0.05), is no
  verdict; `hrl-edu run-experiment maze` makes the runs this README judges. HAC took less than half of SAC+HER's
  wall time per run (114-120 s against 190-308 s).
