"""The docking methods' names as the results tables print them (tools/robustness_table.py,
tools/fdir_table.py)."""

METHOD_NAMES = {
    "mpc": "MPC-only",
    "ppo": "PPO",
    "sac": "SAC",
    "ppo_mpc": "PPO-MPC",
    "sac_mpc": "SAC-MPC",
    "residual_sac_mpc": "residual SAC-MPC",
}
