# AntReacher-v0, 2-level HAC: each change from the published set-up attributed at one fixed budget. Every run goes
# to 200k env steps (no early stop); 10 evaluations of 20 episodes, the sustained score is the mean of the last 3.
# The set-up that learned ("today's", b) is HAC plus relative subgoals within 2 m, x-y subgoals, the heavy body,
# 200 level-0 updates per episode and level-0 hindsight goals over 100 steps, with H = (50, 10). (c) is (b) with
# HAC's time scales (25, 20), which beat (50, 10) over the evaluations at 100k. The removals (absolute subgoals,
# HAC's light body, HAC's 40 level-0 updates per episode, and the time scales) are taken out of c's fast twin h
# instead, at half the cost: removals_fast.yaml.
# (a), HAC as published (--preset levy), is its own sweep: levy.yaml.
#   hrl-edu sweep experiments/ant_reacher/attribution.yaml --out data/ant_reacher/attribution --workers 2
name: attribution
algo: hac
env: AntReacher-v0
steps: 200000
seeds: 5
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, l0_goal_horizon: 100, eval_every: 20000}
configs:
  - {arm: c_hac_time_scales, time_scales: [25, 20], subgoal_radius: 2.0, l0_updates_per_episode: 200}
  - {arm: b_today, time_scales: [50, 10], subgoal_radius: 2.0, l0_updates_per_episode: 200}
