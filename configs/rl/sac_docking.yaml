# SAC on the standalone docking task (the paper's SAC, RL alone: no MPC in its observation,
# guidance or reward): the paper's settings (sac_paper.yaml: Table I networks, Table IV
# hyper-parameters) plus what the paper does not give (issue 20):
#   total_steps 300 000: one update per step at the paper's network size runs at about 140 steps
#     per second on one core (measured on this task), so about 40-50 minutes of the 90-minute
#     budget;
#   gamma 0.999: the task's shaping discount (reward.shaping_discount of `docking`);
#   reward_scale 0.01: returns of -1e4 to +2.5e4 become Bellman targets of a few hundred;
#   validation every 20 000 steps on 10 fixed episodes; checkpoints every 20 000 steps; final
#     evaluation on 20 episodes.
# Use: sloshdock train --task docking --algo sac --config configs/rl/sac_docking.yaml
total_steps: 300000
gamma: 0.999
reward_scale: 0.01
validation_every: 20000
validation_episodes: 10
checkpoint_every: 20000
final_eval_episodes: 20
