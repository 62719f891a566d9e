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
#   log_std_init -4: exploration noise 0.018 (issue 20). At -2.3 (0.1) the guide plus the noise
#     never docked (contact rates of 0.6-1.2 deg/s against the 0.2 deg/s of the capture
#     envelope: the torque noise), so for the stochastic policy PPO optimises every contact was
#     a failure, and it learned to hover short of the port (validation success 1.0 at 100 000 and
#     150 000 steps, then 0 with 5000 s episodes; measured);
#   gamma 0.99: the reward's shaping discount (reward.shaping_discount), for which the shaped
#     bonuses leave the optimal policy unchanged (the paper's 0.98 is PPO's Table IV value);
#   target_kl 0 (off; the clipping alone bounds the update): with a standard deviation of 0.018
#     a mean shift of 0.01 is a KL of 0.9, so any KL target stops every update after its first
#     minibatch (measured at 0.02: no update in 80 iterations);
#   total_steps 500 000, normalize_rewards true (as ppo_docking.yaml);
#   validation every 50 000 steps on 10 fixed episodes; final evaluation on 20 episodes.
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
