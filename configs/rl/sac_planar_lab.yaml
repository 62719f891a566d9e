# SAC (SAC-MPC) on the planar lab tasks: the paper's SAC settings (sac_paper.yaml: Table I
# networks, Table IV hyper-parameters) plus what the paper does not give:
#   total_steps 150 000: 250 training episodes of 60 s; at the paper's network size one update
#     per step costs about 7 ms (docs/rl.md, rl_bench), so about 20-25 minutes, inside the
#     30-minute target for a planar policy;
#   reward_scale 0.1: the planar rewards run up to +55 per step; scaled, the Bellman targets
#     stay within what a fresh critic reaches quickly;
#   validation every 10 000 steps on 20 fixed episodes; final evaluation on 20 episodes.
# Use: sloshdock train --task planar_lab_mpc --algo sac --config configs/rl/sac_planar_lab.yaml
total_steps: 150000
reward_scale: 0.1
validation_every: 10000
validation_episodes: 20
checkpoint_every: 10000
final_eval_episodes: 20
