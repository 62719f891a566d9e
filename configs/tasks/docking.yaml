# Task 'docking': standalone RL (paper eq. 15).
# `sloshdock train --task docking --task-config configs/tasks/docking.yaml --algo ppo|sac`.
# Every key is optional; absent keys keep the defaults shown. The vehicle and scenario sections of
# configs/mpc_docking.yaml (orbit, tanker, tank, thrusters, simulation, scenario, mpc, attitude)
# may be added here too (tank.fill is replaced by task.fill or the per-episode draw, and
# scenario.time_limit by the mode's limit).
task:
  mode: train               # train (5000 s episodes) | test (10000 s)
  fill: 0                   # fixed fill fraction in (0, 1); 0 = uniform in [fill_min, fill_max] per episode
  fill_min: 0.1
  fill_max: 0.9
  train_time_limit: 5000    # [s]
  test_time_limit: 10000    # [s]
  observe_slosh_loads: true # last step's slosh force and torque in the observation
  observe_pendulum: false   # the pendulum's true state in the observation (a real tanker cannot see it)
  residual_fraction: 0.25   # docking_residual only: correction bound, share of each axis limit
  residual_taper_distance: 10 # docking_residual only: the bound shrinks linearly inside this [m] (0 = no taper)
  residual_off_distance: 3  # docking_residual only: ... to 0 at this port distance, and stays 0 inside it [m]
  residual_deadband: 0.5    # docking_residual only: |a| below this corrects nothing (on/off thrusters; docking_task.h)
  action_mode: velocity  # docking only: velocity = the agent commands a velocity that a fixed inner loop tracks (velocity_command_loop.h); wrench = the paper's normalised body wrench
  wrench_exponent: 1        # docking, docking_mpc (wrench action): the applied normalised wrench is sign(a) |a|^p, finer near zero (1 = the paper's linear map; docking_task.h)
  velocity_speed_limit: 0.2 # action_mode velocity: commanded speed per axis at |a| = 1 [m/s]
  velocity_exponent: 2      # action_mode velocity: v = limit sign(a) |a|^exponent (finer near zero)
  velocity_gain: 0.2        # action_mode velocity: velocity loop gain [1/s]
  velocity_governor_margin: 0.7 # action_mode velocity: |v_cmd| <= margin x the scenario's speed limit (0 = off; velocity_command_loop.h)
  velocity_governor_ramp: 0.02  # action_mode velocity: the cap's rise per metre outside the keep-out radius [1/s]
  velocity_gate_cone: 0.6   # action_mode velocity: approach gate: closing only inside a cone of this share of the corridor's tan(half-angle) (0 = off)
  velocity_gate_margin: 3   # action_mode velocity: the gate acts within the keep-out radius + this [m]
  velocity_gate_floor: 0.05 # action_mode velocity: the gate cone's radius at the docked position [m]
  velocity_zone_ramp: 0.02  # action_mode velocity: zone keeper, outward speed per metre from a zone wall [1/s] (0 = off)
  velocity_zone_margin: 1   # action_mode velocity: the zone keeper stops the chaser this far inside a wall [m]
  curriculum_fraction: 0.5  # train mode: starts move out from the port to the full region over this fraction of training (0 = off; docking_curriculum.h)
  curriculum_start_scale: 0.05 # the first starts' scale of their offset from the docked position
reward:                     # paper eqs. 15-16, Table IV weights, plus the scales and end terms below
  action: [10, 10, 10, 10, 10, 10]  # P on the normalised wrench
  attitude_bonus: 100       # Psi1
  position_bonus: 10        # Psi2
  attitude_steepness: 5     # k0 of the attitude sigmoid [1/rad] (paper silent; see docs/tasks.md)
  position_steepness: 0.03  # k0 of the position sigmoid [1/m] (paper silent; see docs/tasks.md)
  slosh_force: 5            # Phi [1/N^2]
  slosh_torque: 10          # eta [1/(N m)^2]
  tracking_position_rate: 1         # M, position rate group [s^2/m^2] (docking_mpc, docking_residual)
  tracking_velocity_rate: 10        # M, acceleration group [s^4/m^2]
  tracking_quaternion_rate: 5       # M, quaternion-vector rate group [s^2]
  tracking_angular_acceleration: 50 # M, angular acceleration group [s^4/rad^2]
  # Each tracking group's error is divided by its scale before M weighs it (paper silent; in SI
  # units the tracking terms were below 1e-3 of the return; see docs/tasks.md). 1 = literal.
  tracking_scale_position_rate: 0.05        # [m/s]
  tracking_scale_velocity_rate: 0.04        # [m/s^2]
  tracking_scale_quaternion_rate: 0.005     # [1/s]
  tracking_scale_angular_acceleration: 0.05 # [rad/s^2]
  # Episode ends (paper silent; without them not docking pays best; see docs/tasks.md).
  # 0 and 0 restore the paper's eqs. 15-16.
  docking_bonus: 10000      # added on a successful contact
  failure_penalty: 10000    # subtracted on a failed end (not on the time limit)
  penalty_saturation: 50    # the step's penalties enter as -S tanh(-P / S) (0 = off; paper silent; see docs/tasks.md)
  impulse: 1                # fuel: penalty per N s of thruster impulse in the step (0 = off; beyond the paper; see docs/tasks.md)
  # No income for loitering (docs/tasks.md); per_step and the last four keys at 0: literal eq. 15.
  bonus_form: potential     # potential = the bonuses as shaping gamma Phi(s') - Phi(s); per_step = paid every step
  shaping_discount: 0.999    # gamma of the shaping: the learner's discount
  docking_time_bonus: 5000  # B (1 - t / T_episode) added on a successful contact
  time_penalty: 1           # cost per control step
  approach_potential: 100   # docking: shaping w per metre of approach (port distance + 2 x lateral offset; 0 = off)
  precision_bonus: 5000     # added on a contact inside the precision envelope as well ("docked precisely")
