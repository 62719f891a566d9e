# PPO on Pendulum-v1 (the Pendulum learning check, pendulum_learning_long_test.cc): 8 copies x
# 512 steps per rollout, 10 epochs of minibatches of 256, short-horizon discount 0.9 as in the
# rl-baselines3-zoo setting, learning rate 1e-3, observation and reward normalisation, 64-64
# tanh networks, no KL early stop.
# Other fields keep the paper defaults of configs/rl/ppo_paper.yaml.
total_steps: 999424  # 244 rollouts of 8 x 512 steps: within 1 000 000
num_envs: 8
num_threads: 2
rollout_steps: 512
gamma: 0.9
gae_lambda: 0.95
learning_rate: 0.001
minibatch_size: 256
update_epochs: 10
target_kl: 0
normalize_observations: true
normalize_rewards: true
actor_hidden: [64, 64]
critic_hidden: [64, 64]
checkpoint_every: 10
final_eval_episodes: 100
