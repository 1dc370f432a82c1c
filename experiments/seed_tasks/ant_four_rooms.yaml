# 2-level HAC on AntFourRooms-v0 (walk to a goal in another room), up to 1M env steps per run, 3 seeds.
# Long: run it in the background; rerunning the same command continues where it stopped (in a fresh clone,
# from the shipped checkpoints with empty replay buffers: a warm restart, recorded in each config.json).
#   nohup hrl-edu sweep experiments/seed_tasks/ant_four_rooms.yaml --out data/seed_tasks/ant_four_rooms --workers 3 &
#   hrl-edu report data/seed_tasks/ant_four_rooms --threshold 0.5
# Settings: those of experiments/seed_tasks/ant_reacher.yaml (heavy body, x-y subgoals, normalised inputs,
# 50 actions per subgoal, relative subgoals within 2 m, level-0 hindsight goals over 100 steps, 200 level-0
# updates per episode), with 14 subgoals per episode so that 50 x 14 = the task's 700 steps.
name: ant_four_rooms
algo: hac
env: AntFourRooms-v0
steps: 1000000
seeds: 3
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [50, 14], subgoal_radius: 2.0, l0_goal_horizon: 100,
            l0_updates_per_episode: 200, eval_every: 25000}
