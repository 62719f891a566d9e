# Task `planar_lab_mpc` (RL-MPC, reward eq. 16, on the Zero-G lab platform, docs/physics.md sections 6 and 8).
# Every value below is the default of the C++ spec (PlanarLabTaskSpec in
# src/sloshdock/tasks/planar_lab_task.h, PlanarRewardSpec in planar_lab_reward.h,
# PlanarPlatformSpec in src/sloshdock/dynamics/planar/planar_platform.h). Lab frame: origin at the
# target pose in the middle of the floor, x along the long side, angles counter-clockwise.

task:
  mode: train                    # train (60 s from a random start) | test (100 s with pushes)
  actuation: thrusters           # thrusters (PWM on the 8 thrusters) | ideal (the command itself)
  train_duration: 60.0           # training episode length [s] (600 control steps), truncated
  test_duration: 100.0           # test episode length [s]
  start:                         # random start: distance uniform, direction uniform
    max_distance: 1.0            # largest start distance from the target [m]
    max_angle_deg: 45.0          # heading uniform in [-max, max) [deg]
    max_speed: 0.02              # start speed uniform in [0, max), uniform direction [m/s]
    max_rate_deg: 1.0            # start turn rate uniform in [-max, max) [deg/s]
  pushes:                        # test mode only
    count: 4                     # pushes per test episode
    first_time: 20.0             # push i at a control instant uniform in
    period: 18.0                 #   [first_time + i period, first_time + i period + jitter] [s]
    jitter: 6.0                  #   (jitter < period keeps pushes >= period - jitter apart) [s]
    max_speed: 0.3               # velocity jump uniform in [0, max), uniform direction [m/s]
    max_rate_deg: 20.0           # turn-rate jump uniform in [-max, max) [deg/s]

reward:                          # eq. 15 without slosh terms, Table II
  control_weights: [10.0, 10.0, 10.0]  # P on the normalised action (-||u||^2_P)
  psi_rotation: 100.0            # Psi1 of the rotation sigmoid Psi1 / (1 + exp(k delta))
  psi_position: 10.0             # Psi2 of the position sigmoid Psi2 / (1 + exp(k sigma))
  k0_rotation: 4.0               # k(t) = k0 (1 + t / T_episode) for the rotation [1/rad]
  k0_position: 3.0               # the same for the position [1/m]
  tracking_weights: [1.0, 10.0, 5.0]  # M (eq. 16, planar_lab_mpc only): position rate,
                                 # velocity rate, attitude rates
  tracking_scales: [0.02, 0.05, 0.02, 0.5]  # each tracking error is divided by its scale first
                                 # (paper silent; see planar_lab_reward.h): position rate [m/s],
                                 # velocity rate [m/s^2], heading rate [rad/s], turn accel. [rad/s^2]
  failure_penalty: 10000.0       # charged when an episode ends off the floor (paper silent; see
                                 # planar_lab_reward.h)

platform:
  mass: 10.0                     # platform mass [kg]
  inertia: 0.3                   # moment of inertia about the vertical axis [kg m^2]
  floor_length_x: 5.0            # floor extent along lab x, centred on the target [m]
  floor_length_y: 3.0            # floor extent along lab y, centred on the target [m]
  control_step: 0.1              # time between commands [s]
  max_substep: 0.01              # longest RK4 substep [s]
  position_tolerance: 0.05       # stable: distance from the target at most this [m]
  speed_tolerance: 0.1           # stable: speed at most this [m/s]
  angle_tolerance_deg: 5.0       # stable: heading error at most this [deg]
  rate_tolerance_deg: 1.0        # stable: turn rate below this [deg/s]

thrusters:
  max_thrust: 1.0                # thrust of one thruster when on [N]
  arm: 0.15                      # half the side of the square the thrusters sit on [m]
  min_on_time: 0.01              # minimum impulse bit as an on-time [s]
  min_impulse_policy: round      # round | exact

lab_effects:
  measurement_noise: true        # noisy motion-capture pose and fitted velocity
  position_noise_std: 0.001      # std of x and y in one frame [m]
  angle_noise_std_deg: 0.1       # std of the heading in one frame [deg]
  measurement_rate: 240.0        # motion-capture frame rate [Hz]
  actuation_delay: true          # thrust starts `delay` after its control instant
  delay: 0.02                    # actuation delay [s]
  floor_slope: true              # constant residual floor-slope acceleration
  slope_mode: random             # fixed | random (per episode, from the episode seed)
  slope_acceleration: 0.002      # magnitude (fixed) or upper bound (random) [m/s^2]
  slope_direction_deg: 0.0       # direction from lab x (fixed only) [deg]

mpc:                             # planar MPC (src/sloshdock/mpc/planar/planar_mpc.h), PlanarMpcSpec
  horizon: 50                    # stages (plus the LQR terminal cost)
  stage_dt: 0.1                  # stage length [s], = platform.control_step
  replan_period: 0.1             # re-plan from the measured state this often [s]
  position_weight: 1.0           # Q on x, y [1/m^2]
  velocity_weight: 4.0           # Q on vx, vy [s^2/m^2]
  angle_weight: 1.0              # Q on theta [1/rad^2]
  rate_weight: 2.0               # Q on omega [s^2/rad^2]
  force_weight: 0.16             # R on Fx, Fy (floor frame) [1/N^2]
  torque_weight: 10.0            # R on the torque [1/(N m)^2]
  torque_fraction: 0.25          # share of the thrusters' wrench set kept for torque, in (0, 1)
  solver_tolerance: 1.0e-9       # interior-point tolerance
  max_iterations: 50             # interior-point iterations per plan
