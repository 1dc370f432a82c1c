# Tutorial 06's question on a task where 2-level HAC learns: does HESS's learned subgoal space help HAC without
# curiosity? hac-reg (HAC in phi, stability term on) against causal_curiosity.yaml's eta = 1 config (HAC in the raw
# subgoal space: the extrinsic reward alone). With causal_rchac.yaml this completes the two-by-two design
# {raw, learned subgoals} x {no curiosity, curiosity} on one task, preset, budget and seed set.
# CausalDependency-v0, --preset tuned, 40k env steps (800 episodes), 5 seeds; HESS's schedule as in
# causal_rchac.yaml (phi every 100 episodes, lambda 0.001 -> 0.1 after episode 500, c = H0 = 10). Resumable:
#   nohup hrl-edu sweep experiments/causal_learned_space/hess.yaml --out data/seed_tasks/causal_hess --workers 2 &
#   hrl-edu report --compare causal_learned_space
name: causal_hess
algo: hac-reg
env: CausalDependency-v0
preset: tuned
steps: 40000
seeds: 5
overrides: {eval_every: 5000, regularisation.c: 10}
