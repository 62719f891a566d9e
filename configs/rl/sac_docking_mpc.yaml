# SAC-MPC on docking_mpc: sac_docking_residual.yaml's settings plus MPC guidance [beyond the paper]. With
# eq. 16's reward alone SAC never docked (docs/tasks.md): its uniformly random warm-up thrashed
# out of the approach zone within ~110 s, and the tracking signal never pulled it back. Guidance
# uses the MPC-only wrench that the observation already carries (Task::guide_action_offset):
#   guide_warmup, learning_starts 20 000: the first 20 000 steps fly the MPC-only wrench plus
#     N(0, guide_noise 0.1) instead of uniform random actions (these episodes dock), so the
#     replay buffer starts with dockings;
#   guide_pretrain_updates 30 000: gradient steps on those transitions before the actor flies;
#   guide_bc_weight 100: the actor's loss adds 100 max(1, mean |Q|) times the mean squared
#     distance of tanh(mean) to the MPC-only wrench of the same (replayed, so also the agent's
#     own) states. Measured: at a weight of 1 the Q term won, the cloning error stayed at an RMS
#     of 0.15 and the agent learned to loiter (140 000 steps, validation success 0 throughout,
#     validation episodes of 1 450-5 000 s from 40 000 steps on); a pure clone (RMS 0.002)
#     contacts with 0.8-1.1 deg attitude error against the 0.5 deg tolerance. The RL term was to correct what the clone misses;
#     it did not: the agent learned to hover 2-7 cm short of the port, paid by eq. 15's per-step
#     bonuses. With issue 20's reward (no income for loitering, docking_reward.h) the same settings
#     dock: validation success 0.9 at 40 000 steps and 1.0 from 60 000 on (models/docking/sac_mpc);
#     at a cloning weight of 10 the agent hovered again (0 at 40 000 steps, 5000 s episodes);
#   initial_alpha 0.001: at the default 1 the entropy bonus outweighs the scaled rewards (about
#     +0.5 per step) for tens of thousands of updates and drives thrashing;
#   total_steps 120 000 (about 25 minutes).
# On configs/tasks/docking_mpc.yaml's task.wrench_exponent 3 (the wrench finer near zero, issue 20)
# the same settings dock precisely at every fill (validation success 1.0 from 20 000 steps on;
# at 1 the clone's bias of a few thousandths of each axis limit left contacts 0.07 m off at 10 %).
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
