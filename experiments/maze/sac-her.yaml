# Flat SAC+HER (future, k=4) on the same adapted maze, 64x64 networks, otherwise package defaults.
# hrl-edu sweep experiments/maze/sac-her.yaml --out data/maze/sac-her; hrl-edu report --compare maze
name: maze-sac-her
algo: sac-her
env: PointMaze_UMaze-v3
steps: 20000
seeds: 3
overrides: {hidden: [64, 64], eval_every: 2000, eval_episodes: 20}
