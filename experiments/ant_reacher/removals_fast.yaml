# AntReacher-v0, 2-level HAC: the attribution's removals taken from the shipped fast set-up (arm h of
# ant_reacher_fast: arm c with the ant's Euler physics and batches of 256, no difference from c detected over the
# same 5 seeds, any loss at most 0.06 sustained). Taking them from h rather than from c halves each run's cost; each
# arm takes one change out of h and is compared with h's 5 seeds. The cheapest removal (HAC's 40 level-0 updates per
# episode) runs first: it is also the next candidate for speed.
#   hrl-edu sweep experiments/ant_reacher/removals_fast.yaml --out data/ant_reacher/removals_fast --workers 2
name: removals_fast
algo: hac
env: AntReacher-v0
steps: 200000
seeds: 5
env_kwargs: {body: heavy, subgoal: xy}
overrides: {ddpg.normalise_inputs: true, l0_goal_horizon: 100, eval_every: 20000, env.physics: fast, batch_size: 256}
configs:
  - {arm: h_f_40_updates, time_scales: [25, 20], subgoal_radius: 2.0, l0_updates_per_episode: 40}
  - {arm: h_d_absolute_subgoals, time_scales: [25, 20], l0_updates_per_episode: 200}
  - {arm: h_e_light_body, time_scales: [25, 20], subgoal_radius: 2.0, l0_updates_per_episode: 200, env.body: hac}
  - {arm: h_b_time_scales_50_10, time_scales: [50, 10], subgoal_radius: 2.0, l0_updates_per_episode: 200}
