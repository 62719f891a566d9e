# SAC on the standalone docking task (the paper's SAC, RL alone: no MPC in its observation,
# guidance or reward): the paper's settings (sac_paper.yaml: Table I networks, Table IV
# hyper-parameters) plus what the paper does not give:
#   num_envs 4, updates_per_step 0.25: four copies of the task, one gradient step per vector
#     step. A gradient step at the paper's network size takes about 7 ms on one core, so at the
#     paper's rate (one per environment step) a run sees too few episodes in the 90-minute
#     target; at a quarter of the rate it sees four times the episodes in the same time;
#   total_steps 1 600 000: about 500 steps per second on one core, so about 55 minutes;
#   gamma 0.999: the task's shaping discount (reward.shaping_discount of `docking`);
#   reward_scale 0.01: returns of -1e4 to +2.5e4 become Bellman targets of a few hundred;
#   validation every 50 000 steps on 10 fixed episodes (seeds from validation_seed 777, none of
#     them a test seed); keep_best_validation: policy.pt is the policy of the best validation,
#     since the run's validations swing and the last policy is a draw from that swing;
#   checkpoints every 50 000 steps; final evaluation on 20 episodes.
# The measurements behind these settings: docs/rl.md, "Docking and planar training settings".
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
