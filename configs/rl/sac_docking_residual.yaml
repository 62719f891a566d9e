# SAC for the residual SAC-MPC (docking_residual; SAC-MPC reads sac_docking_mpc.yaml, which
# builds on these): the paper's settings (sac_paper.yaml: Table I networks, Table IV
# hyper-parameters) plus what the paper does not give:
#   total_steps 200 000: 40 full training episodes; at the paper's network size one update per
#     step costs about 7 ms (docs/rl.md, rl_bench) and a docking_residual step about 0.2 ms
#     (task_step_bench), so about 25 minutes (the shipped run: 29), inside the 90-minute target;
#   reward_scale 0.01: the docking rewards run from about +55 per step (attitude held, near
#     the port) to -2 000 per step (a tumbling start) with +-10 000 at the end; scaled by 0.01
#     the Bellman targets stay within the range a freshly initialised critic reaches quickly;
#   validation every 10 000 steps on 10 fixed episodes; final evaluation on 20 episodes;
#   keep_best_validation: policy.pt is the policy of the best validation. With the fuel term at
#     10 per N s the validation return is highest early and then falls while the agent still
#     docks: the critic learns corrections that cost more fuel than they earn.
# The measurements behind these settings: docs/rl.md, "Docking and planar training settings".
# Use: sloshdock train --task docking_residual --algo sac --config configs/rl/sac_docking_residual.yaml
total_steps: 200000
reward_scale: 0.01
validation_every: 10000
validation_episodes: 10
checkpoint_every: 10000
final_eval_episodes: 20
keep_best_validation: true
