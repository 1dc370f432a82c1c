# hac-reg (HAC in HESS's learned subgoal space phi) on PointFourRooms-v0, with the stability term switched off (stable_coeff = 0).
# phi is learned every 20 episodes (regularisation.interval; HESS: 100) so that a 25k-step run has several rounds.
# Everything as in spec_hac_reg.yaml except stable_coeff: the two differ in the stability term alone.
#   hrl-edu sweep experiments/point_hess/hac_reg_nostab.yaml --out data/hess/hac-reg-nostab --workers 1
name: hess-hac-reg-nostab
algo: hac-reg
env: PointFourRooms-v0
steps: 25000
seeds: 5
overrides: {eval_every: 2500, eval_episodes: 20, regularisation.interval: 20, regularisation.stable_switch: 0,
            regularisation.stable_coeff: 0.0}
