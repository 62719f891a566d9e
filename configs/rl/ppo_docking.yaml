# PPO on the standalone docking task (the paper's PPO): the paper's settings (ppo_paper.yaml:
# Table I networks, Table IV hyper-parameters) plus what the paper does not give, chosen for a
# 2-core machine:
#   total_steps 5 000 000: about 1 000 training episodes of up to 5000 s; a docking step costs
#     about 13 us (task_step_bench) and PPO's update about as much per sample, so well inside
#     issue 9's 90-minute budget;
#   normalize_rewards true: the docking returns span -1e5 (tumbling) to +5e4, and +-1e4 at the
#     end; scaled by the running std of the discounted return the critic can follow them;
#   validation every 100 000 steps on 10 fixed episodes, for the training curves and the steps
#     to 90 % success; final evaluation on 20 episodes.
# Use: sloshdock train --task docking --algo ppo --config configs/rl/ppo_docking.yaml
total_steps: 5000000
normalize_rewards: true
validation_every: 100000
validation_episodes: 10
final_eval_episodes: 20
