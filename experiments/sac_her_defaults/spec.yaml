name: sac_her_defaults
question: Which defaults should flat SAC+HER have - PyTorch's last-layer init or U(+-3e-3), learning starts 100 or
  1000, hidden 256,256,256 or 64,64 - judged on PointReach-v0 (4k env steps) and FetchReach-v4 (15k), each change
  against the set-up it changes?
regime: The base is the matched set-up of experiment sac_her_vs_sb3 (64,64, learning starts 1000, last layers at
  U(+-3e-3) as the default was then); each variant changes one thing, the fetch_torch_init_* arms on top of
  PyTorch's init. On PointReach the last 3 of its 4 evaluations include the climb, so there both endpoints measure
  how soon an arm learns.
sweeps:
  point_matched: {runs: data/sac_her_vs_sb3/PointReach-v0_hrl-edu+SB3_variants_20261218-153406, from: sac_her_vs_sb3}
  fetch_matched: {runs: data/sac_her_vs_sb3/FetchReach-v4_hrl-edu+SB3_variants_20261218-200543, from: sac_her_vs_sb3}
  fetch_torch_init_a: {runs: data/sac_her_vs_sb3/FetchReach-v4_hrl-edu_variants_20261218-210014, from: sac_her_vs_sb3}
  fetch_torch_init_b: {runs: data/sac_her_vs_sb3/FetchReach-v4_hrl-edu_variants_20261218-210330, from: sac_her_vs_sb3}
arms:
  point_base: point_matched/hrl-edu
  point_torch_init: point_matched/init-torch
  point_ls100: point_matched/ls100
  point_w256x3: point_matched/w256x3
  fetch_base: fetch_matched/hrl-edu
  fetch_torch_init: fetch_matched/init-torch
  fetch_ls100: fetch_matched/ls100
  fetch_torch_init_ls100: [fetch_torch_init_a/ti-ls100, fetch_torch_init_b/ti-ls100]
  fetch_torch_init_w256x3: [fetch_torch_init_a/ti-w256x3, fetch_torch_init_b/ti-w256x3]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  comparisons:
    - [point_torch_init, point_base]
    - [point_ls100, point_base]
    - [point_w256x3, point_base]
    - [fetch_torch_init, fetch_base]
    - [fetch_ls100, fetch_base]
    - [fetch_torch_init_ls100, fetch_torch_init]
    - [fetch_torch_init_w256x3, fetch_torch_init]
notes: The variants ran in the same invocations as experiment sac_her_vs_sb3's matched runs (its README has the
  commands), each seed's runs one after the other. The 256,256,256 networks cost about 4-5x the time per env step
  (benchmarks/README.md has the speeds); `hrl_edu.flat.FLAT_SAC` holds the defaults chosen and their reasons.
