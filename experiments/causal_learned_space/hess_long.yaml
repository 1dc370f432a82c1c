# The caveat of tutorial 07's section 4c: is hac-reg's learned space hard to reach because phi is trained 100 times
# less than HESS trains it? causal_hess.yaml with HESS's own round: 50,000 gradient steps of batch 100 at learning
# rate 1e-4 (this package's default is 500 at 1e-3, for a CPU budget), and 5,000 at 1e-3 between the two.
# CausalDependency-v0, --preset tuned, 40k env steps, 5 seeds per config; compare the hit rate
# (l1_subgoal_success) and the success with data/seed_tasks/causal_hess. The 5,000-step config has run (5 seeds; the
# README's research-questions table); HESS's 50,000 has not. Resumable:
#   nohup hrl-edu sweep experiments/causal_learned_space/hess_long.yaml --out data/seed_tasks/causal_hess_long --workers 2 &
name: causal_hess_long
algo: hac-reg
env: CausalDependency-v0
preset: tuned
steps: 40000
seeds: 5
overrides: {eval_every: 5000, regularisation.c: 10}
configs:
  - {regularisation.steps_per_update: 5000}
  - {regularisation.steps_per_update: 50000, regularisation.lr: 0.0001}
