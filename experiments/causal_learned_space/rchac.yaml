# Tutorial 07's question on a task where 2-level HAC learns (causal.yaml: 0.80-0.90 at 60k with normalised inputs):
# does HESS's stability regulariser help curious HAC? RCHAC (CHAC's surprise in HESS's learned subgoal space phi)
# with and without the stability term (regularisation.stable_coeff=0), so the two arms differ in that term alone;
# CHAC in the raw subgoal space is causal_curiosity.yaml's first config (same task, preset, budget, seeds and
# forward models), which makes rchac - chac the question "does the learned space help curious HAC?".
# CausalDependency-v0, --preset tuned, 40k env steps (800 episodes of 50 steps), 5 seeds per config.
# HESS's schedule is reached at this budget: phi is learned every 100 episodes (8 rounds), lambda rises from 0.001
# to 0.1 after episode 500. regularisation.c = 10: HESS's triplet interval is the high level's interval, here
# H0 = 10 primitive steps per subgoal. Forward models 64x64x64, as in causal_curiosity.yaml. Resumable:
#   nohup hrl-edu sweep experiments/causal_learned_space/rchac.yaml --out data/seed_tasks/causal_rchac --workers 2 &
#   hrl-edu report --compare causal_learned_space
name: causal_rchac
algo: rchac
env: CausalDependency-v0
preset: tuned
steps: 40000
seeds: 5
overrides: {eval_every: 5000, curiosity.hidden: [64, 64, 64], regularisation.c: 10}
configs:
  - {regularisation.stable_coeff: 0.1}
  - {regularisation.stable_coeff: 0}
