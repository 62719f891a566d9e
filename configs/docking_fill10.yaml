# Default docking tanker at 10 % fill (docs/physics.md sections 3-5): an open-loop example for
# `sloshdock simulate --config configs/docking_fill10.yaml`. Every key is optional; absent keys
# keep the defaults shown here. Units are SI unless the key says _deg.
vehicle: tanker
orbit:
  altitude: 600000          # target circular orbit altitude [m]
  model: cw                 # cw (Clohessy-Wiltshire) | two_body (nonlinear) | inertial (n = 0)
tanker:
  dry_mass: 250             # M [kg]
  dry_inertia: [100, 100, 150]   # principal moments about the dry CoM [kg m^2]
  tank_offset: [-0.3, 0, 0] # tank centre from the dry CoM [m, body]
  docking_port: [1.0, 0, 0] # chaser docking port [m, body]
tank:
  radius: 0.5               # spherical tank radius [m]
  fill: 0.10                # liquid volume fraction, in (0, 1)
  liquid_density: 900       # [kg/m^3]
  liquid_viscosity: 0.1     # dynamic viscosity [Pa s]
  surface_tension: 0.03     # [N/m]
  slosh_model: coupled      # coupled | rigid | frozen
  damping_ratio: auto       # auto = NASA SP-106 correlation, or a number in [0, 1]
  damping_reference_acceleration: auto   # auto = single-axis full-thrust acceleration [m/s^2]
thrusters:
  max_thrust: 10            # one thruster [N]
  arm: 0.5                  # offset of each thruster from its firing axis [m]
  min_on_time: 0.01         # minimum impulse bit [s]
  min_impulse_policy: round # round | exact
simulation:
  duration: 600             # [s]
  control_step: 1.0         # PWM period [s]
  max_substep: 0.1          # RK4 substep [s]
  actuation: thrusters      # thrusters | ideal
initial_state:
  position: [0.0, -60.0, 0.0]         # dry CoM on V-bar behind the target [m, RSW]
  velocity: [0.0, 0.0, 0.0]           # relative to RSW [m/s]
  attitude_axis_angle_deg: [0.1, 0.05, 1.0, 100.0]  # body -> RSW: body +x near +S, 10 deg off
  body_rate_deg: [0.01, -0.01, 0.02]   # inertial rate [deg/s, body]
  pendulum_direction: [-0.94, 0.34, 0.0]   # slosh mass from the tank centre (20 deg off -x)
  pendulum_relative_rate_deg: [0, 0, 0]    # relative to the tank [deg/s, body]
# Open-loop schedule: active entries add; action in [-1, 1]^6 scales the wrench limits
# [Fx, Fy, Fz, Mx, My, Mz] = [20 N, 20 N, 20 N, 10 N m, 10 N m, 10 N m]; wrench is in N, N m.
commands:
  - {start: 0, end: 10, action: [0.25, 0, 0, 0, 0, 0]}     # push toward the target
  - {start: 20, end: 24, action: [0, 0, 0, 0, 0, -0.1]}    # small yaw correction
  - {start: 300, end: 310, action: [-0.25, 0, 0, 0, 0, 0]} # brake
