# SAC-MPC on docking_mpc: sac_docking_residual.yaml's settings plus MPC guidance [beyond the
# paper]. With eq. 16's reward alone SAC does not dock: its uniformly random warm-up thrashes out
# of the approach zone, and the tracking signal never pulls it back. Guidance uses the MPC-only
# wrench that the observation already carries (Task::guide_action_offset):
#   guide_warmup, learning_starts 20 000: the first 20 000 steps fly the MPC-only wrench plus
#     N(0, guide_noise 0.1) instead of uniform random actions (these episodes dock), so the
#     replay buffer starts with dockings;
#   guide_pretrain_updates 30 000: gradient steps on those transitions before the actor flies;
#   guide_bc_weight 100: the actor's loss adds 100 max(1, mean |Q|) times the mean squared
#     distance of tanh(mean) to the MPC-only wrench of the same (replayed, so also the agent's
#     own) states. At lower weights the Q term wins and the agent learns to hover short of the
#     port; a pure clone contacts outside the attitude tolerance; the RL term corrects what the
#     clone misses;
#   initial_alpha 0.001: at the default 1 the entropy bonus outweighs the scaled rewards (about
#     +0.5 per step) for tens of thousands of updates and drives thrashing;
#   total_steps 120 000 (about 20 minutes).
# The settings dock on configs/tasks/docking_mpc.yaml's task (the shaped reward, the wrench
# finer near zero: task.wrench_exponent 3). The measurements behind them: docs/rl.md, "Docking
# and planar training settings".
# Use: sloshdock train --task docking_mpc --algo sac --config configs/rl/sac_docking_mpc.yaml
total_steps: 120000
reward_scale: 0.01
learning_starts: 20000
guide_warmup: true
guide_noise: 0.1
guide_bc_weight: 100
guide_pretrain_updates: 30000
initial_alpha: 0.001
validation_every: 10000
validation_episodes: 10
checkpoint_every: 10000
final_eval_episodes: 20
