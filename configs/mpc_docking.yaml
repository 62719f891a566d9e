# MPC-only docking on the coupled slosh simulator: `sloshdock dock --controller mpc` and
# `sloshdock plan` (PHYSICS.md sections 3-5 and 7). Every key is optional; absent keys keep the
# defaults shown. `sloshdock dock --fill` overrides tank.fill.
vehicle: tanker
orbit:
  altitude: 600000          # target circular orbit altitude [m]
  model: cw                 # truth model: cw | two_body | inertial
tanker:
  dry_mass: 250             # [kg]
  dry_inertia: [100, 100, 150]   # [kg m^2]
  tank_offset: [-0.3, 0, 0] # [m, body]
  docking_port: [1.0, 0, 0] # [m, body]
tank:
  radius: 0.5               # [m]
  fill: 0.5                 # volume fraction in (0, 1)
  slosh_model: coupled      # coupled | rigid | frozen
  damping_ratio: auto       # auto = NASA SP-106
thrusters:
  max_thrust: 10            # [N]
  arm: 0.5                  # [m]
  min_on_time: 0.01         # minimum impulse bit [s]
  min_impulse_policy: round # round | exact
simulation:
  control_step: 1.0         # controller and PWM period [s]
  max_substep: 0.1          # RK4 substep [s]
  actuation: thrusters      # thrusters | ideal
scenario:
  target_port: [0, -1.5, 0]       # target docking port [m, RSW]
  chaser_port: [1.0, 0, 0]        # chaser docking port [m, body]
  zone_min: [-60, -100, -10]      # admissible zone [m, RSW]
  zone_max: [60, 100, 10]
  keep_out_radius: 10             # [m]
  corridor_half_angle_deg: 20     # approach cone about -S, apex at the port
  speed_limit_base: 0.05          # inside the keep-out radius: v <= base + slope * distance [m/s]
  speed_limit_slope: 0.01         # [1/s]
  # Contact: the chaser port first reaches the target port plane within contact_face_radius
  # of the port; the tolerances are tested at that instant.
  contact_face_radius: 1.5        # [m]
  success_lateral_misalignment: 0.05  # port offset within the plane [m]
  success_closing_speed: 0.02     # port speed along +S [m/s]
  success_lateral_speed: 0.01     # port speed within the plane [m/s]
  success_attitude_deg: 0.5       # [deg]
  success_rate_deg: 0.05          # relative to RSW [deg/s]
  time_limit: 10000               # [s]
  start_min: [-60, -100, -10]     # random start box [m, RSW]
  start_max: [60, -20, 10]
  start_speed_per_axis: 0.05      # [m/s]
  start_attitude_error_deg: 30    # [deg]
  start_rate_deg: 0.5             # per axis [deg/s]
  start_pendulum_deg: 20          # [deg]
mpc:
  horizon: 50               # stages
  stage_dt: 2.0             # [s]
  replan_period: 2.0        # [s], a multiple of stage_dt
  mode: receding            # receding | shrinking
  docking_time: 1500        # shrinking mode only [s]
  max_force: 10             # per RSW axis [N]
  position_weight: 1.0      # [1/m^2]
  velocity_weight: 0.1      # [s^2/m^2]
  force_weight: 0.1         # [1/N^2]
  terminal_weight_factor: 10
  max_speed: 0.1            # per-axis speed bound [m/s]
  slack_l1: 100000          # exact penalty of soft state rows
  slack_l2: 100
  activation_margin: 5      # speed-limit rows within keep-out radius + margin [m]
  constraint_margin: 0.5    # plan this far inside the zone and outside the keep-out sphere [m]
  speed_margin: 0.1         # plan the speed limit this fraction lower
  contact_speed: 0.01       # target closing speed along +S at the port plane [m/s]
  contact_overshoot: 0.05   # target position this far beyond the port plane [m]
  initial_rounds: 3         # convexification rounds on the first plan
  solver: riccati           # riccati | ipopt
  solver_tolerance: 1.0e-9
  max_iterations: 100
attitude:
  bandwidth: 0.3            # attitude loop natural frequency [rad/s]
  damping: 0.9
  max_torque_fraction: 0.5  # share of the thrusters' torque limit
# For `sloshdock plan` (and `dock --initial-state-from-config`): the initial state; `dock`
# otherwise draws random initial states from --seed.
initial_state:
  position: [30.0, -80.0, 5.0]
  velocity: [0.0, 0.0, 0.0]
  attitude_axis_angle_deg: [0, 0, 1, 90]
  body_rate_deg: [0, 0, 0]
  pendulum_direction: [-1, 0, 0]
