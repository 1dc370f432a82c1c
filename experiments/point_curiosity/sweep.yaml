# Does CHAC's surprise beat the constant control (r_c = -1, the same reward rescaling) once r_c is informative?
# PointFourRooms-v0 (HAC's four rooms for a point mass: reaching another room is the exploration problem),
# CHAC with the windowed normalisation (curiosity.normalisation=window, the default), forward models 64x64x64
# (CHAC's config default, for a CPU budget), eta 0.5, 5 seeds.
#   hrl-edu sweep experiments/point_curiosity/sweep.yaml --out data/curiosity/runs --workers 1
name: curiosity-vs-constant
algo: chac
env: PointFourRooms-v0
steps: 25000
seeds: 5
overrides: {eval_every: 2500, eval_episodes: 20, curiosity.hidden: [64, 64, 64]}
grid:
  curiosity.signal: [surprise, constant]
