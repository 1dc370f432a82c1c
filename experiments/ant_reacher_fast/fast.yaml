# AntReacher-v0, the learning check of the speed switches (benchmarks/bench_ant_speed.py).
# Arm c_hac_time_scales of attribution.yaml (the chosen set-up) with the fast physics (Euler at HAC's 0.02 s
# x 15 steps per action) with batches of 256 instead of 1024 (the candidate for twice the speed, so it runs
# first), then with batches of 128 (the next candidate: the benchmark's 1.88x at 256 is short of 2x), then the
# fast physics alone. The comparison: each arm against
# attribution.yaml's c_hac_time_scales over the same 5 seeds, sustained score (mean of the last 3 of 10
# evaluations) with Welch intervals, Holm over the two arms; and wall time (one core each) to the first
# evaluation >= 0.8, which is what the speed is for.
#   hrl-edu sweep experiments/ant_reacher_fast/fast.yaml --out data/ant_reacher_fast/fast --workers 2
name: fast
algo: hac
env: AntReacher-v0
steps: 200000
seeds: 5
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, l0_goal_horizon: 100, eval_every: 20000}
configs:
  - {arm: h_fast_physics_batch256, time_scales: [25, 20], subgoal_radius: 2.0, l0_updates_per_episode: 200, env.physics: fast, batch_size: 256}
  - {arm: i_fast_physics_batch128, time_scales: [25, 20], subgoal_radius: 2.0, l0_updates_per_episode: 200, env.physics: fast, batch_size: 128}
  - {arm: g_fast_physics, time_scales: [25, 20], subgoal_radius: 2.0, l0_updates_per_episode: 200, env.physics: fast}
