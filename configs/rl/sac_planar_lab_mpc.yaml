# SAC-MPC on planar_lab_mpc: sac_planar_lab.yaml's settings plus MPC guidance [beyond the paper]
# (see sac_docking_mpc.yaml); with eq. 16's reward alone SAC-MPC leaves the floor (docs/rl.md).
#   guide_warmup, guide_noise 0.1: the first learning_starts steps fly the MPC wrench plus noise;
#   guide_bc_weight 1: cloning toward the MPC wrench in the actor loss, relative to mean |Q|;
#   initial_alpha 0.01; total_steps 100 000 (inside the 30-minute planar target).
total_steps: 100000
reward_scale: 0.1
learning_starts: 5000
guide_warmup: true
guide_noise: 0.1
guide_bc_weight: 1
initial_alpha: 0.01
validation_every: 10000
validation_episodes: 20
checkpoint_every: 10000
final_eval_episodes: 20
guide_pretrain_updates: 5000
