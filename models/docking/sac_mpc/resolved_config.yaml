# sloshdock train --algo sac --task docking_mpc
seed: 1  # random seed of the run (networks, sampling, envs)
total_steps: 120000  # environment steps to train for (all copies)
num_envs: 1  # environment copies stepped together
num_threads: 1  # worker threads of the vector env (results do not depend on it)
buffer_size: 1000000  # replay buffer capacity [transitions]
batch_size: 256  # transitions per gradient step
gamma: 0.99  # discount factor
reward_scale: 0.01  # factor on every reward in the Bellman target (the logged returns stay unscaled)
tau: 0.005  # Polyak factor of the target critics (eq. 14)
actor_lr: 1e-04  # Adam step size of the actor
critic_lr: 1e-04  # Adam step size of the critics
alpha_lr: 1e-04  # Adam step size of log(alpha)
learning_starts: 20000  # steps of uniformly random actions before learning starts
updates_per_step: 1  # gradient steps per environment step (below 1: one step every 1/value environment steps, for example 0.25 with num_envs 4 is one gradient step per vector step)
policy_frequency: 1  # critic updates per actor (and alpha) update
autotune_entropy: true  # tune alpha to reach the target entropy (otherwise alpha = initial_alpha)
initial_alpha: 0.001  # entropy coefficient alpha at the start
target_entropy_per_action: -1  # target entropy divided by dim(A) (-1 gives the usual -dim(A))
guide_warmup: true  # the learning_starts warm-up flies the task's guide action plus noise instead of uniform random actions (docking_mpc, planar_lab_mpc)
guide_noise: 0.1  # std of the Gaussian noise on the guide action in the warm-up [-]
guide_bc_weight: 100  # weight of the behaviour-cloning term toward the guide action in the actor loss, relative to mean |Q| (0 = off)
guide_bc_decay_steps: 0  # the cloning weight falls linearly to 0 at this step (0 = constant)
guide_pretrain_updates: 30000  # extra gradient steps on the warm-up's transitions when learning starts, before the actor first flies (with the cloning term: the actor starts near the guide)
actor_hidden: [256, 128, 64]  # hidden layer widths of the actor
critic_hidden: [256, 128, 64]  # hidden layer widths of each of the two critics
activation: tanh  # hidden-layer activation
min_std: 1e-04  # floor added to the softplus standard deviation
normalize_observations: true  # running mean/std observation normalisation
observation_clip: 10  # clip normalised observations to +-this
checkpoint_replay_buffer: true  # store the replay buffer in checkpoints (needed for an exact resume)
checkpoint_every: 10000  # environment steps between checkpoints (and at the end)
log_every: 1000  # environment steps between log rows
final_eval_episodes: 20  # deterministic evaluation episodes after training (0 = none)
validation_every: 10000  # environment steps between validations of the deterministic policy, logged in progress.csv (0 = none)
validation_episodes: 10  # episodes per validation
validation_seed: 777  # episode k of every validation starts from seed DeriveSeed(validation_seed, k)
keep_best_validation: false  # policy.pt is the deterministic policy of the best validation (highest success ratio, then highest mean return, the earliest on a tie) instead of the last one; needs validation_every > 0
