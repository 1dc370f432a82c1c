# The 7-DoF arm's two actuations side by side: flat SAC+HER on ArmReach7DoF-v0 with Cartesian fingertip control
# through IK (control=ee, the default: 3 actions) and with the 7 joint commands the HSAC-DCL paper's arm takes
# (control=joint: each joint target moves by 0.05 a rad). 5 seeds each, 50k env steps, 64x64 networks (as in
# experiments/hsac_dcl_reach). About 1.5 hours on 2 cores, resumable:
#   nohup hrl-edu sweep experiments/arm_control/sweep.yaml --out data/arm_control --workers 2 &
#   hrl-edu report data/arm_control --threshold 0.5
name: arm_control
algo: sac-her
env: ArmReach7DoF-v0
steps: 50000
seeds: 5
overrides: {hidden: [64, 64], eval_every: 5000, eval_episodes: 20}
configs:
  - {env.control: ee}
  - {env.control: joint}
