# SAC on Pendulum-v1 with the paper's Table I networks (the Pendulum learning check,
# pendulum_learning_long_test.cc): actor and twin critics 256-128-64 tanh, softplus standard
# deviations, batch 256; otherwise the settings of configs/rl/sac_pendulum.yaml.
total_steps: 20000
batch_size: 256
actor_lr: 0.001
critic_lr: 0.001
alpha_lr: 0.001
learning_starts: 100
actor_hidden: [256, 128, 64]
critic_hidden: [256, 128, 64]
activation: tanh
normalize_observations: false
log_every: 1000
checkpoint_every: 5000
final_eval_episodes: 100
