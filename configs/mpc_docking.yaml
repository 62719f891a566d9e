# MPC-only docking on the coupled slosh simulator: `sloshdock dock --controller mpc` and
# `sloshdock plan` (docs/physics.md sections 3-5 and 7). Every key is optional; absent keys keep the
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
  # Equivalent-pendulum table: builtin:cfd (the CFD-calibrated one, results/cfd/validation.md;
  # the docking default), builtin:sp106 (the SP-106 / literature table) or a CSV file.
  slosh_table: builtin:cfd
  damping_ratio: auto       # auto = the table's damping_ratio column, else NASA SP-106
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
  # of the port; the two envelopes are tested at that instant (docs/physics.md 5).
  contact_face_radius: 1.5        # [m]
  # Capture envelope = success ("docked"): the IDSS initial-contact bounds.
  capture_lateral_misalignment: 0.10  # port offset within the plane [m]
  capture_closing_speed: 0.10     # port speed along +S [m/s]
  capture_lateral_speed: 0.04     # port speed within the plane [m/s]
  capture_attitude_deg: 4.0       # [deg]
  capture_rate_deg: 0.2           # relative to RSW [deg/s]
  # Precision envelope = "docked precisely" (reported beside success).
  precision_lateral_misalignment: 0.05  # [m]
  precision_closing_speed: 0.02   # [m/s]
  precision_lateral_speed: 0.01   # [m/s]
  precision_attitude_deg: 0.5     # [deg]
  precision_rate_deg: 0.05        # [deg/s]
  time_limit: 10000               # [s]
  start_min: [-59, -99, -9]       # random start box, 1 m inside the zone [m, RSW]
  start_max: [59, -20, 9]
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
  force_weight: 0.1         # [1/N^2], the quadratic input cost's R
  # Input cost: quadratic (||u||^2_R all the way, paper eq. 5) or l1, the fuel-optimal guidance:
  # a 1-norm transfer (bang-coast-bang burns) to the approach gate, then the final approach
  # to contact with approach_input_cost (docs/mpc.md; results/mpc_fuel.md).
  input_cost: l1
  approach_input_cost: quadratic  # quadratic | l1, the final approach's input cost
  l1_force_weight: 1.0      # price of the planned impulse [1/(N s)]
  l1_force_quadratic_weight: 1.0e-4  # quadratic term kept for conditioning [1/N^2]
  transfer_distance: 15     # gate this far behind the docked position on the V-bar [m]; 0 = no transfer
  transfer_speed: 0.1       # mean speed of the transfer [m/s]: sets its arrival time (time against fuel)
  transfer_stage_dt: 20     # [s]
  transfer_horizon: 60      # stages (1200 s)
  transfer_replan_period: 20  # [s]
  transfer_max_speed: 0.2   # per-axis speed bound of the transfer [m/s]
  transfer_tube_position: 1.0  # re-plan the transfer early when this far from its plan [m]
  transfer_tube_speed: 0.01    # ... or this far in speed on any axis [m/s]
  gate_speed: 0.08          # closing speed at the gate, and the final approach's speed bound [m/s]
  gate_position_weight: 1000  # [1/m^2]
  gate_velocity_weight: 1.0e+6  # [s^2/m^2]
  terminal_weight_factor: 10
  max_speed: 0.1            # per-axis speed bound [m/s]
  slack_l1: 100000          # exact penalty of soft state rows
  slack_l2: 100
  activation_margin: 5      # speed-limit rows within keep-out radius + margin [m]
  constraint_margin: 0.5    # plan this far inside the zone and outside the keep-out sphere [m]
  speed_margin: 0.1         # plan the speed limit this fraction lower
  speed_box_axial_share: 0.8  # speed box: 0.8 of the limit along S, 0.42 along R and W (0: 1/sqrt(3) each)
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
