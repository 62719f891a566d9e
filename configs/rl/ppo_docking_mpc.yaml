# PPO-MPC on the docking_mpc task (the paper's PPO-MPC): the paper's settings (ppo_paper.yaml:
# Table I networks, Table IV hyper-parameters) plus what the paper does not give:
#   total_steps 1 500 000: about 300 training episodes of up to 5000 s; a docking_mpc step
#     costs about 1 ms with its re-planning (task_step_bench), so about 40 minutes with the
#     updates, inside issue 9's 90-minute budget;
#   normalize_rewards true: as in ppo_docking.yaml;
#   validation every 100 000 steps on 10 fixed episodes; final evaluation on 20 episodes.
# Use: sloshdock train --task docking_mpc --algo ppo --config configs/rl/ppo_docking_mpc.yaml
total_steps: 1500000
normalize_rewards: true
validation_every: 100000
validation_episodes: 10
final_eval_episodes: 20
