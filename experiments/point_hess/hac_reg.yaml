# hac-reg (HAC in HESS's learned subgoal space phi) on PointFourRooms-v0, with the stability term (lambda = 0.1).
# phi is learned every 20 episodes (regularisation.interval; HESS: 100) so that a 25k-step run has several rounds.
# HESS raises lambda from 0.001 to 0.1 after episode 500, which a 25k-step run never reaches: stable_switch=0 gives
# the stability term its final weight 0.1 from the second round on, so this sweep and spec_hac_reg_nostab.yaml differ in that term alone.
#   hrl-edu sweep experiments/point_hess/hac_reg.yaml --out data/hess/hac-reg --workers 1
name: hess-hac-reg
algo: hac-reg
env: PointFourRooms-v0
steps: 25000
seeds: 5
overrides: {eval_every: 2500, eval_episodes: 20, regularisation.interval: 20, regularisation.stable_switch: 0,
            regularisation.stable_coeff: 0.1}
