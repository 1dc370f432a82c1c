# HAC on PointFourRooms-v0 with the env's hand-designed subgoal space: the baseline of the learned-space question.
#   hrl-edu sweep experiments/point_hess/hac.yaml --out data/hess/hac --workers 1
name: hess-baseline-hac
algo: hac
env: PointFourRooms-v0
steps: 25000
seeds: 5
overrides: {eval_every: 2500, eval_episodes: 20}
