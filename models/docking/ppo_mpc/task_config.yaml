# docking_mpc task, resolved
task:
  mode: train
  fill: 0
  fill_min: 0.10000000000000001
  fill_max: 0.90000000000000002
  train_time_limit: 5000
  test_time_limit: 10000
  observe_slosh_loads: true
  observe_pendulum: false
  residual_fraction: 0.25
  residual_taper_distance: 10
  residual_off_distance: 3
  residual_deadband: 0.5
  action_mode: wrench
  wrench_exponent: 3
  velocity_speed_limit: 0.20000000000000001
  velocity_exponent: 2
  velocity_gain: 0.20000000000000001
  velocity_governor_margin: 0.69999999999999996
  velocity_governor_ramp: 0.02
  velocity_gate_cone: 0.59999999999999998
  velocity_gate_margin: 3
  velocity_gate_floor: 0.050000000000000003
  velocity_zone_ramp: 0.02
  velocity_zone_margin: 1
  curriculum_fraction: 0
  curriculum_start_scale: 0.050000000000000003
  slosh_mass_scale: [0.80000000000000004, 1.5]
  slosh_length_scale: [0.80000000000000004, 1.25]
  slosh_damping_scale: [0.40000000000000002, 2.5]
orbit:
  altitude: 600000
  mu: 398600441800000
  earth_radius: 6378137
  model: cw
tanker:
  dry_mass: 250
  dry_inertia: [100, 100, 150]
  tank_offset: [-0.3, 0, 0]
  docking_port: [1, 0, 0]
tank:
  radius: 0.5
  fill: 0.5
  liquid_density: 900
  liquid_viscosity: 0.10000000000000001
  surface_tension: 0.029999999999999999
  slosh_model: coupled
  slosh_table: "builtin:cfd"
  damping_ratio: auto
  damping_reference_acceleration: auto
  frozen_direction: [-1, 0, 0]
thrusters:
  max_thrust: 10
  arm: 0.5
  min_on_time: 0.01
  min_impulse_policy: round
simulation:
  control_step: 1
  max_substep: 0.10000000000000001
  actuation: thrusters
scenario:
  target_port: [0, -1.5, 0]
  chaser_port: [1, 0, 0]
  zone_min: [-60, -100, -10]
  zone_max: [60, 100, 10]
  keep_out_radius: 10
  corridor_half_angle_deg: 20
  speed_limit_base: 0.050000000000000003
  speed_limit_slope: 0.01
  contact_face_radius: 1.5
  capture_lateral_misalignment: 0.10000000000000001
  capture_closing_speed: 0.10000000000000001
  capture_lateral_speed: 0.040000000000000001
  capture_attitude_deg: 4
  capture_rate_deg: 0.20000000000000001
  precision_lateral_misalignment: 0.050000000000000003
  precision_closing_speed: 0.02
  precision_lateral_speed: 0.01
  precision_attitude_deg: 0.5
  precision_rate_deg: 0.050000000000000003
  time_limit: 10000
  start_min: [-59, -99, -9]
  start_max: [59, -20, 9]
  start_speed_per_axis: 0.050000000000000003
  start_attitude_error_deg: 30
  start_rate_deg: 0.5
  start_pendulum_deg: 20
mpc:
  horizon: 50
  stage_dt: 2
  replan_period: 2
  mode: receding
  docking_time: 1500
  max_force: 10
  position_weight: 1
  velocity_weight: 0.10000000000000001
  force_weight: 0.10000000000000001
  input_cost: l1
  approach_input_cost: quadratic
  l1_force_weight: 1
  l1_force_quadratic_weight: 0.0001
  transfer_distance: 15
  transfer_speed: 0.10000000000000001
  transfer_stage_dt: 20
  transfer_horizon: 60
  transfer_replan_period: 20
  transfer_max_speed: 0.20000000000000001
  transfer_tube_position: 1
  transfer_tube_speed: 0.01
  gate_speed: 0.080000000000000002
  gate_position_weight: 1000
  gate_velocity_weight: 1000000
  terminal_weight_factor: 10
  max_speed: 0.10000000000000001
  slack_l1: 100000
  slack_l2: 100
  activation_margin: 5
  constraint_margin: 0.5
  speed_margin: 0.10000000000000001
  speed_box_axial_share: 0.80000000000000004
  contact_speed: 0.01
  contact_overshoot: 0.050000000000000003
  initial_rounds: 3
  solver: riccati
  solver_tolerance: 1.0000000000000001e-09
  max_iterations: 100
attitude:
  bandwidth: 0.29999999999999999
  damping: 0.90000000000000002
  max_torque_fraction: 0.5
reward:
  action: [10, 10, 10, 10, 10, 10]
  attitude_bonus: 100
  position_bonus: 10
  attitude_steepness: 5
  position_steepness: 0.03
  slosh_force: 5
  slosh_torque: 10
  tracking_position_rate: 1
  tracking_velocity_rate: 10
  tracking_quaternion_rate: 5
  tracking_angular_acceleration: 50
  tracking_scale_position_rate: 0.05
  tracking_scale_velocity_rate: 0.04
  tracking_scale_quaternion_rate: 0.005
  tracking_scale_angular_acceleration: 0.05
  docking_bonus: 10000
  failure_penalty: 10000
  penalty_saturation: 50
  impulse: 1
  bonus_form: potential
  shaping_discount: 0.99
  docking_time_bonus: 5000
  time_penalty: 1
  approach_potential: 0
  precision_bonus: 5000
