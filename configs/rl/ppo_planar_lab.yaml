# PPO (and PPO-MPC) on the planar lab tasks: the paper's settings (ppo_paper.yaml; Table II's
# gamma 0.98 and KL target 0.001 are the same numbers) plus what the paper does not give:
#   total_steps 3 000 000: about 5 000 training episodes of 60 s (the CI check,
#     planar_learning_test.cc, already sees learning after 204 800, but PPO-MPC at 1 000 000
#     is still far from the MPC it tracks); about 17 minutes for planar_lab_mpc, inside the
#     30-minute target for a planar policy (docs/rl.md);
#   validation every 51 200 steps (25 iterations) on 20 fixed episodes; final evaluation on 100.
# Use: sloshdock train --task planar_lab_mpc --algo ppo --config configs/rl/ppo_planar_lab.yaml
total_steps: 3000000
validation_every: 51200
validation_episodes: 20
