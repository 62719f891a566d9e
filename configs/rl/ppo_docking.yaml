# PPO on the standalone docking task (the paper's PPO, RL alone: no MPC in its observation,
# guidance or reward): the paper's settings (ppo_paper.yaml: Table I networks, Table IV
# hyper-parameters) plus what the paper does not give, chosen for a 2-core machine:
#   total_steps 10 000 000: PPO's update and the velocity-action task together run at 8 000-
#     15 000 steps per second on one core, so 11-21 minutes of the 90-minute target;
#   gamma 0.999: the task's shaping discount (reward.shaping_discount of `docking`); a flight
#     from 100 m takes 700-1000 steps of 1 s, which 0.99 (a 100-step horizon) cannot see;
#   normalize_rewards true: the returns span -1e4 (a failure) to +2.5e4 (a docking from 100 m
#     with the approach shaping); scaled by the running std of the discounted return;
#   learning_rate 3e-4, rollout_steps 512 (x 8 environments), gae_lambda 0.95;
#   log_std_init -1: exploration noise 0.37 on the [-1, 1] action (the velocity is 0.2 |a|^2);
#   target_kl 0 (off; the clipping alone bounds the update): a KL target of 0.02 stops most
#     iterations after their first minibatch, and learning stalls;
#   validation every 1 000 000 steps on 10 fixed episodes, for the training curves and the
#     steps to 90 % success; final evaluation on 20 episodes.
# The measurements behind these settings: docs/rl.md, "Docking and planar training settings".
# Use: sloshdock train --task docking --algo ppo --config configs/rl/ppo_docking.yaml
total_steps: 10000000
gamma: 0.999
gae_lambda: 0.95
normalize_rewards: true
target_kl: 0
learning_rate: 3e-4
rollout_steps: 512
log_std_init: -1
validation_every: 1000000
validation_episodes: 10
final_eval_episodes: 20
