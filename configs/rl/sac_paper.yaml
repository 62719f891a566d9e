# SAC with the paper's settings (Table I networks, Table IV hyper-parameters): exactly the
# defaults of sloshdock::rl::SacArgs (src/sloshdock/rl/algorithms/sac_args.h), as written by ArgsToYaml.
# A test keeps the two identical. Use: sloshdock train --algo sac --config configs/rl/sac_paper.yaml
# Field docs and ranges: sloshdock train --help

seed: 1  # random seed of the run (networks, sampling, envs)
total_steps: 100000  # environment steps to train for (all copies)
num_envs: 1  # environment copies stepped together
num_threads: 1  # worker threads of the vector env (results do not depend on it)
buffer_size: 1000000  # replay buffer capacity [transitions]
batch_size: 256  # transitions per gradient step
gamma: 0.99  # discount factor
reward_scale: 1  # factor on every reward in the Bellman target (the logged returns stay unscaled)
tau: 0.005  # Polyak factor of the target critics (eq. 14)
actor_lr: 1e-04  # Adam step size of the actor
critic_lr: 1e-04  # Adam step size of the critics
alpha_lr: 1e-04  # Adam step size of log(alpha)
learning_starts: 1000  # steps of uniformly random actions before learning starts
updates_per_step: 1  # gradient steps per environment step
policy_frequency: 1  # critic updates per actor (and alpha) update
autotune_entropy: true  # tune alpha to reach the target entropy (otherwise alpha = initial_alpha)
initial_alpha: 1  # entropy coefficient alpha at the start
target_entropy_per_action: -1  # target entropy divided by dim(A) (-1 gives the usual -dim(A))
actor_hidden: [256, 128, 64]  # hidden layer widths of the actor
critic_hidden: [256, 128, 64]  # hidden layer widths of each of the two critics
activation: tanh  # hidden-layer activation
min_std: 1e-04  # floor added to the softplus standard deviation
normalize_observations: true  # running mean/std observation normalisation
observation_clip: 10  # clip normalised observations to +-this
checkpoint_replay_buffer: true  # store the replay buffer in checkpoints (needed for an exact resume)
checkpoint_every: 10000  # environment steps between checkpoints (and at the end)
log_every: 1000  # environment steps between log rows
final_eval_episodes: 100  # deterministic evaluation episodes after training (0 = none)
validation_every: 0  # environment steps between validations of the deterministic policy, logged in progress.csv (0 = none)
validation_episodes: 10  # episodes per validation
validation_seed: 777  # episode k of every validation starts from seed DeriveSeed(validation_seed, k)
