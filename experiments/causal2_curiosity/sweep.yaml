# CHAC's curiosity on the two-button Causal Dependency task, below HAC's ceiling (causal_regime's pilot). The same
# HAC set-up as the pilot (experiments/causal_regime/causal2.yaml), with CHAC's forward models (64x64x64) and
# eta = 0.5 (CHAC's). Arms: CHAC's surprise with CHAC's min-max normalisation (frozen once the buffer is full, as in
# CHAC's code) and with this package's window normalisation; two controls on the window arm: `matched` (r_c drawn
# with the mean and spread of the batch's surprise, independent of the transition) and `shuffled` (the batch's
# surprise values in random order). HAC alone is the pilot's arm.
#   hrl-edu sweep experiments/causal2_curiosity/sweep.yaml --out data/causal2_curiosity --workers 2
name: causal2_curiosity
algo: chac
env: CausalDependency2-v0
preset: tuned
steps: 100000
seeds: 5
overrides: {time_scales: [10, 10], updates_per_episode: 40, ddpg.normalise_inputs: true, eval_every: 5000,
            curiosity.hidden: [64, 64, 64], curiosity.eta: 0.5}
configs:
  - {arm: surprise_minmax, curiosity.normalisation: minmax, curiosity.freeze_minmax: true}
  - {arm: surprise_window, curiosity.normalisation: window}
  - {arm: matched_window, curiosity.normalisation: window, curiosity.signal: matched}
  - {arm: shuffled_window, curiosity.normalisation: window, curiosity.signal: shuffled}
