# Ablation of the loitering remedy (tools/make_ablation): docking_mpc with eq. 15's two sigmoid
# bonuses paid the paper's literal way, every step, instead of as potential-based shaping.
# Everything else is the default docking_mpc task (configs/tasks/docking_mpc.yaml): the same
# terminal, time, fuel and precision terms, so the run differs from the shipped SAC-MPC's in
# this key alone.
reward:
  bonus_form: per_step
