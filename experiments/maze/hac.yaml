# 2-level HAC on gymnasium-robotics' PointMaze_UMaze-v3 (adapted by hrl_edu.envs.GoalEnvAdapter), package defaults.
# hrl-edu sweep experiments/maze/hac.yaml --out data/maze/hac; hrl-edu report --compare maze   (needs pip install -e ".[robotics]")
name: maze-hac
algo: hac
env: PointMaze_UMaze-v3
steps: 20000
seeds: 3
overrides: {levels: 2, eval_every: 2000, eval_episodes: 20}
