# PPO with the paper's settings (Table I networks, Table II/IV hyper-parameters): exactly the
# defaults of sloshdock::rl::PpoArgs (src/sloshdock/rl/algorithms/ppo_args.h), as written by ArgsToYaml.
# A test keeps the two identical. Use: sloshdock train --algo ppo --config configs/rl/ppo_paper.yaml
# Field docs and ranges: sloshdock train --help

seed: 1  # random seed of the run (networks, sampling, envs)
total_steps: 1000000  # environment steps to train for (all copies)
num_envs: 8  # environment copies stepped together
num_threads: 2  # worker threads of the vector env (results do not depend on it)
rollout_steps: 256  # steps per copy in one rollout
gamma: 0.98  # discount factor
gae_lambda: 0.95  # GAE(lambda) parameter (eq. 9)
learning_rate: 1e-04  # Adam step size of actor and critic
anneal_lr: false  # decay the learning rate linearly to zero over the run
minibatch_size: 200  # samples per gradient step
update_epochs: 10  # passes over each rollout
clip_coef: 0.2  # surrogate clipping epsilon (eq. 7)
clip_value_loss: false  # clip the value update around the old value
value_coef: 0.5  # weight of the value loss (eq. 10)
entropy_coef: 0  # weight of the entropy bonus (eq. 10)
max_grad_norm: 0.5  # gradient-norm clipping threshold (0 = no clipping)
target_kl: 0.001  # stop the epochs when the approximate KL of a minibatch exceeds it (0 = never)
normalize_advantages: true  # standardise advantages per minibatch
normalize_observations: true  # running mean/std observation normalisation
normalize_rewards: false  # divide rewards by the running std of the discounted return
observation_clip: 10  # clip normalised observations (and scaled rewards) to +-this
actor_hidden: [128, 64]  # hidden layer widths of the actor
critic_hidden: [128, 64, 8]  # hidden layer widths of the critic
activation: tanh  # hidden-layer activation
log_std_init: 0  # initial log standard deviation of the Gaussian policy (state-independent)
action_squash: clip  # map Gaussian samples to [-1, 1] by clipping or by tanh (with its log-det)
checkpoint_every: 10  # iterations between checkpoints (and at the end)
final_eval_episodes: 100  # deterministic evaluation episodes after training (0 = none)
validation_every: 0  # environment steps between validations of the deterministic policy, logged in progress.csv (0 = none)
validation_episodes: 10  # episodes per validation
validation_seed: 777  # episode k of every validation starts from seed DeriveSeed(validation_seed, k)
