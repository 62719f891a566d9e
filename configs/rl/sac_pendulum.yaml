# SAC on Pendulum-v1 with Stable-Baselines3-zoo-style settings (the Pendulum learning check,
# pendulum_learning_long_test.cc): 64-64 ReLU networks, batch 256, learning rate 1e-3, 20 000
# steps. Other fields keep the paper defaults of configs/rl/sac_paper.yaml.
total_steps: 20000
batch_size: 256
actor_lr: 0.001
critic_lr: 0.001
alpha_lr: 0.001
learning_starts: 100
actor_hidden: [64, 64]
critic_hidden: [64, 64]
activation: relu
normalize_observations: false
log_every: 1000
checkpoint_every: 5000
final_eval_episodes: 100
