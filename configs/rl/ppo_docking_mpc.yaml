# PPO-MPC on the docking_mpc task (the paper's PPO-MPC): the paper's settings (ppo_paper.yaml:
# Table I networks, Table IV hyper-parameters) plus what the paper does not give, and MPC
# guidance [beyond the paper] (ppo_args.h, Task::guide_action_offset), without which eq. 16's
# reward alone does not teach PPO-MPC to dock:
#   guide_pretrain_steps 20 000, guide_pretrain_epochs 30, guide_noise 0.1: before the first
#     rollout, fly the MPC-only wrench plus N(0, 0.1) (these episodes dock) and fit the
#     actor's mean to the MPC-only wrench on those states; the steps are not counted in
#     total_steps (results/training.md adds them);
#   guide_bc_weight 100: the loss adds 100 times the mean squared distance of the mean to the
#     MPC-only wrench on the rollout's own states (as sac_docking_mpc.yaml);
#   log_std_init -4: exploration noise 0.018. With more noise (0.1) the guide plus the noise
#     turns too fast at contact for the capture envelope (the torque noise), so for the
#     stochastic policy PPO optimises every contact is a failure, and it learns to hover;
#   gamma 0.99: the reward's shaping discount (reward.shaping_discount), for which the shaped
#     bonuses leave the optimal policy unchanged (the paper's 0.98 is PPO's Table IV value);
#   target_kl 0 (off; the clipping alone bounds the update): with a standard deviation of 0.018
#     a mean shift of 0.01 is a KL of 0.9, so any KL target stops every update after its first
#     minibatch;
#   total_steps 500 000, normalize_rewards true (as ppo_docking.yaml);
#   validation every 50 000 steps on 10 fixed episodes; final evaluation on 20 episodes.
# The measurements behind these settings: docs/rl.md, "Docking and planar training settings".
# Use: sloshdock train --task docking_mpc --algo ppo --config configs/rl/ppo_docking_mpc.yaml
total_steps: 500000
gamma: 0.99
normalize_rewards: true
guide_pretrain_steps: 20000
guide_pretrain_epochs: 30
guide_noise: 0.1
guide_bc_weight: 100
log_std_init: -4
target_kl: 0
validation_every: 50000
validation_episodes: 10
final_eval_episodes: 20
