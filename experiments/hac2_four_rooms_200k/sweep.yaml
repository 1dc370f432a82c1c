# 2-level HAC on PointFourRooms-v0 with the papers' schedule (HAC's defaults: the settings of data/manifest.json's
# hac2_FourRooms entry), 200k env steps per run, 5 seeds, a greedy evaluation every 10k steps on the 20 fixed goals.
# The experiment hac2_four_rooms_200k (spec.yaml beside this file) judges its runs:
#   hrl-edu run-experiment hac2_four_rooms_200k --workers 1
#   hrl-edu report --compare hac2_four_rooms_200k
name: hac2_four_rooms_200k
algo: hac
env: PointFourRooms-v0
steps: 200000
seeds: 5
overrides: {levels: 2, eval_every: 10000, eval_episodes: 20}
