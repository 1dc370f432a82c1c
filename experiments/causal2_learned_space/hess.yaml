# HESS as HESS defines it, on the two-button Causal Dependency task (causal_regime: HAC has room above it there),
# with the pilot's HAC settings: level 0 trained on HESS's dense reward in the learned space, anchors ranked by the
# triplet loss, active subgoal choice, offsets sized to one attempt's latent reach, phi trained 50,000 gradient steps
# at lr 1e-4 per round (hrl_edu.rchac.HESS_SETUP). Then one change at a time: HAC's sparse hit test instead of the
# dense reward, active choice off, anchors ranked by the critic (RCHAC's, a hybrid).
#   hrl-edu sweep experiments/causal2_learned_space/hess.yaml --out data/causal2_learned_space/hess --workers 2
name: hess
algo: hac-reg
env: CausalDependency2-v0
preset: tuned
steps: 100000
seeds: 5
overrides: {time_scales: [10, 10], updates_per_episode: 40, ddpg.normalise_inputs: true, eval_every: 5000,
            regularisation.c: 10, hac_reg.low_reward: dense, hac_reg.dense_scale: 0.1, hac_reg.ranking: loss,
            hac_reg.active: true, hac_reg.offsets: measured, regularisation.lr: 0.0001,
            regularisation.steps_per_update: 50000}
# (arms run in this order, every seed of one before the next: the switches the question needs first)
configs:
  - {arm: hess}
  - {arm: hess_no_active, hac_reg.active: false}
  - {arm: hess_critic_anchors, hac_reg.ranking: critic}
  - {arm: hess_sparse_low_level, hac_reg.low_reward: sparse}
