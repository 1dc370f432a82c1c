# RCHAC's question as a 2x2 with HESS's learned space (hess.yaml's first arm) and CHAC's curiosity as CHAC defines
# it (min-max normalisation, eta 0.5, forward models 64x64x64, as causal2_curiosity's surprise_minmax arm).
#   hrl-edu sweep experiments/causal2_learned_space/rchac.yaml --out data/causal2_learned_space/rchac --workers 2
name: rchac
algo: rchac
env: CausalDependency2-v0
preset: tuned
steps: 100000
seeds: 5
overrides: {time_scales: [10, 10], updates_per_episode: 40, ddpg.normalise_inputs: true, eval_every: 5000,
            regularisation.c: 10, hac_reg.low_reward: dense, hac_reg.dense_scale: 0.1, hac_reg.ranking: loss,
            hac_reg.active: true, hac_reg.offsets: measured, regularisation.lr: 0.0001,
            regularisation.steps_per_update: 50000, curiosity.hidden: [64, 64, 64], curiosity.eta: 0.5,
            curiosity.normalisation: minmax, curiosity.freeze_minmax: true}
configs:
  - {arm: rchac_hess}
