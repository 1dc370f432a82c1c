what: flat SAC + HER reaches a 3-D target with the 7-joint arm, Cartesian fingertip moves (tutorial 08)
algo: sac-her
env: ArmReach7DoF-v0
steps: 50000
env_kwargs: {control: ee}
# its runs predate PyTorch's init as the flat default: they started the last layers at the DDPG paper's small init
overrides: {eval_every: 5000, sac.final_init: 0.003}
measured: {data: data/arm_control, config: env.control=ee}
