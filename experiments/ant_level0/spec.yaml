name: ant_level0
question: What makes the ant's level 0 alone (1-level HAC, goals 1-3 m away in 50 actions) learn in 20k env steps
  - normalised inputs, more updates, a penalty on the action or its pre-activation, the critic's slack?
tutorial: "09"
sweeps:
  main: {spec: sweep.yaml, runs: data/seed_tasks/ant_level0}
arms:
  raw: main/ddpg.normalise_inputs=false
  normalised: main/ddpg.normalise_inputs=true
  normalised_40_updates: main/ddpg.normalise_inputs=true_updates_per_episode=40
  normalised_action_l2: main/ddpg.normalise_inputs=true_ddpg.action_l2=1.0_ddpg.action_penalty=action
  normalised_preactivation_l2: main/ddpg.normalise_inputs=true_ddpg.action_l2=1.0_ddpg.action_penalty=preactivation
  normalised_q_slack: main/ddpg.normalise_inputs=true_ddpg.q_slack=0.1
instruments: [l0_sat, l0_q_sens, l0_logit_out6]
protocol:
  metric: eval_success_rate
  seeds: 5
  last: 3
  comparisons:
    - [normalised, raw]
    - [normalised_40_updates, normalised]
    - [normalised_action_l2, normalised]
    - [normalised_preactivation_l2, normalised]
    - [normalised_q_slack, normalised]
