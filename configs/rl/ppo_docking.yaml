# PPO (and PPO-MPC) on the docking tasks: the paper's settings (ppo_paper.yaml: Table I networks,
# Table IV hyper-parameters) plus what the paper does not give, chosen for a 2-core machine:
#   total_steps 1 000 000: 200 training episodes of the full 5000 s (a starting point; issue 9
#     measures what the methods need);
#   validation every 50 000 steps on 10 fixed episodes, for the training curves and the steps
#     to 90 % success (issue 9); final evaluation on 20 episodes (each up to 5000 steps).
# Use: sloshdock train --task docking_mpc --algo ppo --config configs/rl/ppo_docking.yaml
total_steps: 1000000
validation_every: 50000
validation_episodes: 10
final_eval_episodes: 20
