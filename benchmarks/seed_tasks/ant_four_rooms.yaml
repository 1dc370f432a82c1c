# 2-level HAC on AntFourRooms-v0 (walk to a goal in another room), up to 1M env steps per run, 3 seeds.
# Long: run it in the background; rerunning the same command continues where it stopped (in a fresh clone,
# from the shipped checkpoints with empty replay buffers: a warm restart, recorded in each config.json).
#   nohup hrl-edu sweep benchmarks/seed_tasks/ant_four_rooms.yaml --out data/seed_tasks/ant_four_rooms --workers 1 &
#   hrl-edu report data/seed_tasks/ant_four_rooms --threshold 0.5
# Settings: those of benchmarks/seed_tasks/ant_reacher.yaml (heavy body, x-y subgoals, normalised inputs,
# relative subgoals within 1 m, level-0 hindsight goals over 60 steps, 200 level-0 updates per episode),
# with 35 subgoals per episode so that 20 x 35 = the task's 700 steps.
name: ant_four_rooms
algo: hac
env: AntFourRooms-v0
steps: 1000000
seeds: 3
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, time_scales: [20, 35], subgoal_radius: 1.0, l0_goal_horizon: 60,
            l0_updates_per_episode: 200, eval_every: 25000}
