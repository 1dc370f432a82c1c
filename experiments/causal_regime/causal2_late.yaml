# Seeds 3 and 4 of causal2.yaml in a second process (the same settings), so that the pilot's five seeds finish sooner.
# The regime pilot for the seed-idea questions (curiosity, learned subgoal space, RCHAC): 2-level HAC, the
# baseline every idea is compared with, on the two-button Causal Dependency task. The one-button task is at the
# ceiling (HAC alone ends at 0.75-1.00 by 40k), so it cannot show a gain. The same settings as the one-button
# task's tuned preset, per env step: 10 rod moves per subgoal, 10 subgoals fill the 100-step episode, 0.4 updates
# per env step, normalised inputs. Every seed runs to the budget.
#   hrl-edu sweep experiments/causal_regime/causal2.yaml --out data/causal_regime/causal2_late --workers 1
name: causal2_late
algo: hac
env: CausalDependency2-v0
preset: tuned
steps: 100000
seeds: [3, 4]
overrides: {time_scales: [10, 10], updates_per_episode: 40, ddpg.normalise_inputs: true, eval_every: 5000}
