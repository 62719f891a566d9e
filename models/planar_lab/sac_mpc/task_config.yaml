task:
  mode: train
  actuation: thrusters
  train_duration: 60
  test_duration: 100
  start:
    max_distance: 1
    max_angle_deg: 45
    max_speed: 0.02
    max_rate_deg: 1
  pushes:
    count: 4
    first_time: 20
    period: 18
    jitter: 6
    max_speed: 0.29999999999999999
    max_rate_deg: 20
reward:
  control_weights: [10, 10, 10]
  psi_rotation: 100
  psi_position: 10
  k0_rotation: 4
  k0_position: 3
  tracking_weights: [1, 10, 5]
  tracking_scales: [0.02, 0.05, 0.02, 0.5]
  failure_penalty: 10000
platform:
  mass: 10
  inertia: 0.29999999999999999
  floor_length_x: 5
  floor_length_y: 3
  control_step: 0.10000000000000001
  max_substep: 0.01
  position_tolerance: 0.050000000000000003
  speed_tolerance: 0.10000000000000001
  angle_tolerance_deg: 5
  rate_tolerance_deg: 1
thrusters:
  max_thrust: 1
  arm: 0.14999999999999999
  min_on_time: 0.01
  min_impulse_policy: round
lab_effects:
  measurement_noise: true
  position_noise_std: 0.001
  angle_noise_std_deg: 0.10000000000000001
  measurement_rate: 240
  actuation_delay: true
  delay: 0.02
  floor_slope: true
  slope_mode: random
  slope_acceleration: 0.002
  slope_direction_deg: 0
mpc:
  horizon: 50
  stage_dt: 0.10000000000000001
  replan_period: 0.10000000000000001
  position_weight: 1
  velocity_weight: 4
  angle_weight: 1
  rate_weight: 2
  force_weight: 0.16
  torque_weight: 10
  torque_fraction: 0.25
  solver_tolerance: 1.0000000000000001e-09
  max_iterations: 50
