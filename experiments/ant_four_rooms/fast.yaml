# AntFourRooms-v0 with sweep.yaml's set-up and the speed switches of experiments/ant_reacher_fast (the ant's Euler
# physics, batches of 256: 1.88x and 2.14x the env steps per CPU second in two runs of benchmarks/bench_ant_speed.py). Its own arm: the physics differ,
# so its runs are not continuations of sweep.yaml's. Every run trains in one piece to 1M env steps.
#   hrl-edu sweep experiments/ant_four_rooms/fast.yaml --out data/ant_four_rooms_fast --workers 2
name: fast
algo: hac
env: AntFourRooms-v0
steps: 1000000
seeds: 5
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, l0_goal_horizon: 100, eval_every: 50000, time_scales: [25, 28],
            subgoal_radius: 2.0, l0_updates_per_episode: 200}
configs:
  - {arm: hac_plus_fast, env.physics: fast, batch_size: 256}
