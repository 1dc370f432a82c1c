name: sac_her_vs_sb3_early
question: Before the fast update and the change of the last-layer init, did hrl-edu's SAC+HER (64,64, last layers
  at U(+-3e-3)) learn PointReach-v0 and FetchReach-v4 as Stable-Baselines3's did at matched settings (3 seeds)?
regime: 3 seeds per arm, below the 5 a verdict needs; kept because these runs found the FetchReach gap that
  experiment sac_her_defaults traces to the last-layer init.
sweeps:
  point_6k: {runs: data/sac_her_vs_sb3/PointReach-v0_20261212-093034, made_by: "nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py"}
  point_6k_repeat: {runs: data/sac_her_vs_sb3/PointReach-v0_20261212-082937, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py"}
  point_4k_fast_update: {runs: data/sac_her_vs_sb3/PointReach-v0_20261216-195142, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --steps 4000 --eval-every 1000 --seeds 3"}
  fetch_15k: {runs: data/sac_her_vs_sb3/FetchReach-v4_20261212-085233, made_by: "nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4"}
  fetch_10k: {runs: data/sac_her_vs_sb3/FetchReach-v4_20261212-083616, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4 --steps 10000 --eval-every 2000"}
  fetch_sb3_obs_goal: {runs: data/sac_her_vs_sb3/FetchReach-v4_sb3-obs+goal_SB3_20261212-091251, made_by: "nice -n 5 python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4 --libs SB3 --sb3-inputs obs+goal --steps 12500"}
arms:
  point_6k_hrl_edu: point_6k/hrl-edu
  point_6k_sb3: point_6k/SB3
  point_6k_repeat_hrl_edu: point_6k_repeat/hrl-edu
  point_6k_repeat_sb3: point_6k_repeat/SB3
  point_4k_hrl_edu: point_4k_fast_update/hrl-edu
  point_4k_hrl_edu_readable: point_4k_fast_update/hrl-edu-readable
  point_4k_sb3: point_4k_fast_update/SB3
  fetch_15k_hrl_edu: fetch_15k/hrl-edu
  fetch_15k_sb3: fetch_15k/SB3
  fetch_10k_hrl_edu: fetch_10k/hrl-edu
  fetch_10k_sb3: fetch_10k/SB3
  fetch_12k_sb3_obs_goal: fetch_sb3_obs_goal/SB3
protocol:
  metric: eval_success_rate
  budget: {point_6k: 6000, point_6k_repeat: 6000, point_4k_fast_update: 4000, fetch_15k: 15000, fetch_10k: 10000,
           fetch_sb3_obs_goal: 12500}
  seeds: 5
  last: 3
  comparisons:
    - [point_6k_hrl_edu, point_6k_sb3]
    - [point_4k_hrl_edu, point_4k_sb3]
    - [point_4k_hrl_edu_readable, point_4k_hrl_edu]
    - [fetch_15k_hrl_edu, fetch_15k_sb3]
notes: The fast and the readable update are bit-identical, so point_4k_hrl_edu_readable repeats point_4k_hrl_edu's
  scores; point_6k_repeat ran the same command earlier with uncommitted changes and gave the same success values.
  fetch_12k_sb3_obs_goal gives SB3 exactly hrl-edu's network inputs ([observation, desired_goal]); its 12.5k budget
  matches no other arm, so it is shown, not compared. Rerunning these commands today runs today's defaults, not the
  code of their commits. The recorded commands name the script's earlier place, benchmarks/.
