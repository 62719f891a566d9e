# PPO-MPC on the docking_mpc task (the paper's PPO-MPC): the paper's settings (ppo_paper.yaml:
# Table I networks, Table IV hyper-parameters) plus what the paper does not give, and MPC
# guidance [beyond the paper] (ppo_args.h, Task::guide_action_offset):
#   Measured without guidance: 1 500 000 steps (56.6 minutes) of eq. 16's reward alone left
#     the validation success at 0 throughout; the agent learned to loiter about 20 m from the
#     port until the time limit.
#   guide_pretrain_steps 20 000, guide_pretrain_epochs 30, guide_noise 0.1: before the first
#     rollout, fly the MPC-only wrench plus N(0, 0.1) (these episodes dock) and fit the
#     actor's mean to the MPC-only wrench on those states; the steps are not counted in
#     total_steps (results/training.md adds them);
#   guide_bc_weight 100: the loss adds 100 times the mean squared distance of the mean to the
#     MPC-only wrench on the rollout's own states (as sac_docking_mpc.yaml);
#   log_std_init -2.3: exploration noise 0.1, the noise with which the guide still docks;
#   target_kl 0.02: with a standard deviation of 0.1 the paper's 0.001 stops every epoch after
#     its first minibatch (a mean shift of 0.01 is a KL of 0.03);
#   total_steps 500 000, normalize_rewards true (as ppo_docking.yaml);
#   validation every 50 000 steps on 10 fixed episodes; final evaluation on 20 episodes.
# Use: sloshdock train --task docking_mpc --algo ppo --config configs/rl/ppo_docking_mpc.yaml
total_steps: 500000
normalize_rewards: true
guide_pretrain_steps: 20000
guide_pretrain_epochs: 30
guide_noise: 0.1
guide_bc_weight: 100
log_std_init: -2.3
target_kl: 0.02
validation_every: 50000
validation_episodes: 10
final_eval_episodes: 20
