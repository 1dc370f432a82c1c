name: sac_her_vs_sb3
question: Does hrl-edu's SAC+HER learn PointReach-v0 and FetchReach-v4 as Stable-Baselines3's SAC with its
  HerReplayBuffer does, at matched settings (64,64 networks, the same batch, learning starts, learning rate, gamma,
  HER) and with each library at its own defaults?
regime: Both libraries learn each task within its budget (PointReach 4k, FetchReach 15k env steps) and neither
  sits at the ceiling over the last 3 evaluations, which on PointReach's 4 evaluations include the climb, so both
  endpoints measure how soon a library learns. The matched hrl-edu runs of 2026-12-18 before commit 7880fd5 started their last layers at
  U(+-3e-3), then the default; the arm fetch_hrl_edu_torch_init has PyTorch's init, SB3's and today's default.
sweeps:
  point_matched: {runs: data/sac_her_vs_sb3/PointReach-v0_hrl-edu+SB3_variants_20261218-153406, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --seeds 6 --steps 4000 --eval-every 1000 --libs hrl-edu,SB3 --variant ls100:learning_starts=100 --variant init-torch:final_init=none --variant 'w256x3:hidden=256;256;256'"}
  fetch_matched: {runs: data/sac_her_vs_sb3/FetchReach-v4_hrl-edu+SB3_variants_20261218-200543, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4 --seeds 6 --steps 15000 --eval-every 2500 --libs hrl-edu,SB3 --variant init-torch:final_init=none --variant ls100:learning_starts=100"}
  fetch_torch_init_a: {runs: data/sac_her_vs_sb3/FetchReach-v4_hrl-edu_variants_20261218-210014, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4 --seeds 0,1,2 --steps 15000 --eval-every 2500 --libs hrl-edu --variant ti-ls100:final_init=none,learning_starts=100 --variant 'ti-w256x3:final_init=none,hidden=256;256;256'"}
  fetch_torch_init_b: {runs: data/sac_her_vs_sb3/FetchReach-v4_hrl-edu_variants_20261218-210330, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4 --seeds 3,4,5 --steps 15000 --eval-every 2500 --libs hrl-edu --variant ti-ls100:final_init=none,learning_starts=100 --variant 'ti-w256x3:final_init=none,hidden=256;256;256'"}
  point_own: {runs: data/sac_her_vs_sb3/PointReach-v0_hrl-edu+SB3_own-defaults_20261218-213116, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env PointReach-v0 --seeds 6 --steps 4000 --eval-every 1000 --libs hrl-edu,SB3 --defaults own"}
  fetch_own: {runs: data/sac_her_vs_sb3/FetchReach-v4_hrl-edu+SB3_own-defaults_20261218-213116, made_by: "python experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py --env FetchReach-v4 --seeds 6 --steps 15000 --eval-every 2500 --libs hrl-edu,SB3 --defaults own"}
arms:
  point_sb3_matched: point_matched/SB3
  point_hrl_edu_matched: point_matched/hrl-edu
  fetch_sb3_matched: fetch_matched/SB3
  fetch_hrl_edu_matched: fetch_matched/hrl-edu
  fetch_hrl_edu_torch_init: fetch_matched/init-torch
  point_sb3_own: point_own/SB3
  point_hrl_edu_own: point_own/hrl-edu
  fetch_sb3_own: fetch_own/SB3
  fetch_hrl_edu_own: fetch_own/hrl-edu
protocol:
  metric: eval_success_rate
  budget: {point_matched: 4000, fetch_matched: 15000, fetch_torch_init_a: 15000, fetch_torch_init_b: 15000,
           point_own: 4000, fetch_own: 15000}
  seeds: 5
  last: 3
  comparisons:
    - [point_hrl_edu_matched, point_sb3_matched]
    - [fetch_hrl_edu_matched, fetch_sb3_matched]
    - [fetch_hrl_edu_torch_init, fetch_sb3_matched]
    - [point_hrl_edu_own, point_sb3_own]
    - [fetch_hrl_edu_own, fetch_sb3_own]
notes: The runs come from `experiments/sac_her_vs_sb3/bench_sac_her_vs_sb3.py`, which drives Stable-Baselines3 (the
  `bench` extra, `pip install stable-baselines3`) and hrl-edu in turn, one training at a time in a fresh process,
  and writes every run as a run directory (config.json with the invocation's command and commit, metrics.csv with
  one row per greedy evaluation of 20 fixed episodes). Each invocation writes a new directory stamped with its
  start, beside its JSON (speeds, load averages, the settings of both libraries) and CSV; these run directories were
  written from the JSON of their invocations (`--to-runs`), whose recorded commands name the script's earlier
  place, benchmarks/. The speed side of the same runs (env steps/s, peak memory) is in benchmarks/README.md.
  Experiment sac_her_defaults judges the variants of the same invocations, sac_her_vs_sb3_early the 3-seed runs
  that came before.
