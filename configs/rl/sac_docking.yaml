# SAC on the standalone docking task (the paper's SAC, RL alone: no MPC in its observation,
# guidance or reward): the paper's settings (sac_paper.yaml: Table I networks, Table IV
# hyper-parameters) plus what the paper does not give (issue 20):
#   num_envs 4, updates_per_step 0.25: four copies of the task, one gradient step per vector
#     step. A gradient step at the paper's network size takes about 7 ms on one core, so one
#     update per environment step (the paper's rate) reached only 300 000 steps (90 episodes of
#     up to 5000 steps) in 46 minutes, and docked 16 % of 500 test episodes. At a quarter of
#     the rate the run sees four times the episodes in the same time;
#   total_steps 1 600 000: about 500 steps per second on one core, so about 55 minutes of the
#     90-minute budget;
#   gamma 0.999: the task's shaping discount (reward.shaping_discount of `docking`);
#   reward_scale 0.01: returns of -1e4 to +2.5e4 become Bellman targets of a few hundred;
#   validation every 50 000 steps on 10 fixed episodes (seeds from validation_seed 777, none of
#     them a test seed); keep_best_validation: policy.pt is the policy of the best validation.
#     The run's validations swing (measured: 0.9 at 300 000 steps, then between 0 and 0.8), so
#     the last policy is a draw from that swing;
#   checkpoints every 50 000 steps; final evaluation on 20 episodes.
# Use: sloshdock train --task docking --algo sac --config configs/rl/sac_docking.yaml
total_steps: 1600000
num_envs: 4
updates_per_step: 0.25
gamma: 0.999
reward_scale: 0.01
validation_every: 50000
validation_episodes: 10
keep_best_validation: true
checkpoint_every: 50000
final_eval_episodes: 20
