# CHAC's question on its own task, now that 2-level HAC learns it (causal.yaml: 0.80-0.90 at 60k with normalised
# inputs): does curiosity help where the agent must first find the button? CausalDependency-v0, --preset tuned,
# 40k env steps, 5 seeds per config: CHAC's surprise (eta 0.5), the constant control (r_c = -1: the same reward
# rescaling without the surprise) and eta 1 (the extrinsic reward alone: HAC, with the forward models trained
# beside it and unused). Forward models 64x64x64, as in tutorial 05's PointFourRooms sweep (experiments/point_curiosity/sweep.yaml):
# on this task's 16-D state a 256x256x256 model costs 10x more per batch (25 against 2.5 ms). Resumable:
#   nohup hrl-edu sweep experiments/causal_curiosity/sweep.yaml --out data/seed_tasks/causal_curiosity --workers 2 &
#   hrl-edu report --compare causal_curiosity
name: causal_curiosity
algo: chac
env: CausalDependency-v0
preset: tuned
steps: 40000
seeds: 5
overrides: {eval_every: 5000, curiosity.hidden: [64, 64, 64]}
configs:
  - {curiosity.signal: surprise}
  - {curiosity.signal: constant}
  - {curiosity.eta: 1.0}
