what: one level of HAC (level 0 alone) walks the ant 1-3 m in 50 steps (tutorial 09)
algo: hac
env: AntReacher-v0
steps: 20000
env_kwargs: {goal_distance: [1.0, 3.0], max_episode_steps: 50}
overrides: {levels: 1, time_scales: [50], hindsight_goal: future, updates_per_episode: 40, ddpg.normalise_inputs: true,
            eval_every: 2500}
measured: {data: data/seed_tasks/ant_level0, config: ddpg.normalise_inputs=true_updates_per_episode=40}
