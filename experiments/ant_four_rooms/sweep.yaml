# AntFourRooms-v0, 2-level HAC with AntReacher's best measured set-up (experiments/ant_reacher, arm c: HAC plus the
# heavy body, x-y subgoals, normalised inputs, relative subgoals within 2 m, level-0 hindsight goals over 100 steps
# and 200 level-0 updates per episode), at 25 actions per subgoal and 28 subgoals for the 700-step episode. Every
# run trains in one piece to 1M env steps (about 2.6 hours of a core each at the published physics).
#   hrl-edu sweep experiments/ant_four_rooms/sweep.yaml --out data/ant_four_rooms --workers 2
name: ant_four_rooms
algo: hac
env: AntFourRooms-v0
steps: 1000000
seeds: 5
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, l0_goal_horizon: 100, eval_every: 50000, time_scales: [25, 28],
            subgoal_radius: 2.0, l0_updates_per_episode: 200}
configs:
  - {arm: hac_plus}
