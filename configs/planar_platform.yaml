# Planar Zero-G lab scenario for `sloshdock simulate` (docs/physics.md section 6).
# Every value below is the default of the C++ spec (PlanarPlatformSpec in
# src/sloshdock/dynamics/planar_platform.h); the lab frame has its origin at the target pose in
# the middle of the floor, x along the floor's long side, angles counter-clockwise.
vehicle: planar                  # which simulator: tanker | planar

platform:
  mass: 10.0                     # platform mass [kg]
  inertia: 0.3                   # moment of inertia about the vertical axis [kg m^2]
  floor_length_x: 5.0            # floor extent along lab x, centred on the target [m]
  floor_length_y: 3.0            # floor extent along lab y, centred on the target [m]
  control_step: 0.1              # time between commands [s], in (0, 10]
  max_substep: 0.01              # longest RK4 substep [s], in (0, control_step]
  position_tolerance: 0.05       # stable: distance of the centre from the target at most this [m]
  speed_tolerance: 0.1           # stable: speed of the centre at most this [m/s]
  angle_tolerance_deg: 5.0       # stable: heading error at most this [deg], in (0, 180]
  rate_tolerance_deg: 1.0        # stable: turn rate below this [deg/s]

thrusters:
  max_thrust: 1.0                # thrust of one thruster when on [N]
  arm: 0.15                      # half the side of the square the thrusters sit on [m]
  min_on_time: 0.01              # minimum impulse bit as an on-time [s], in [0, control_step]
  min_impulse_policy: round      # pulses below min_on_time: round (to 0 or min_on_time) |
                                 # exact (lengthen with the opposite thruster)

lab_effects:
  measurement_noise: true        # noisy motion-capture pose and fitted velocity (false: true state)
  position_noise_std: 0.001      # std of x and y in one motion-capture frame [m], in [0, 0.1]
  angle_noise_std_deg: 0.1       # std of the heading in one frame [deg], in [0, 10]
  measurement_rate: 240.0        # motion-capture frame rate [Hz], >= 2 frames per control step
  actuation_delay: true          # thrust starts `delay` after its control instant
  delay: 0.02                    # actuation delay [s], in [0, control_step)
  floor_slope: true              # constant residual floor-slope acceleration
  slope_mode: random             # fixed (slope_acceleration towards slope_direction_deg) | random
                                 # (per episode: magnitude uniform in [0, slope_acceleration],
                                 # direction uniform in [0, 360) deg, from the episode seed)
  slope_acceleration: 0.002      # magnitude (fixed) or upper bound (random) [m/s^2], in [0, 0.05]
  slope_direction_deg: 0.0       # direction from lab x (fixed only) [deg], in [-360, 360]

initial_state:
  position: [-1.0, 0.5]          # platform centre [x, y] [m, lab], on the floor
  angle_deg: 20.0                # heading of body x from lab x [deg]
  velocity: [0.0, 0.0]           # velocity of the centre [vx, vy] [m/s, lab]
  rate_deg: 0.0                  # turn rate [deg/s]

simulation:
  duration: 10.0                 # simulated time [s]
  actuation: thrusters           # thrusters (PWM on the 8 thrusters) | ideal (the command itself)
  seed: 1                        # episode seed: measurement noise and random floor slope

# Open-loop command schedule: from `start` to `end` [s], either a normalised action in [-1, 1]^3
# (times the thrusters' wrench limits) or a body wrench [Fx, Fy, Mz] [N, N, N m]; zero elsewhere.
commands:
  - {start: 0.0, end: 2.0, action: [0.3, 0.0, 0.0]}      # push along body x
  - {start: 2.0, end: 4.0, action: [-0.3, 0.0, 0.0]}     # brake
  - {start: 5.0, end: 6.0, wrench: [0.0, 0.0, -0.1]}     # turn clockwise [N m]
  - {start: 6.0, end: 7.0, wrench: [0.0, 0.0, 0.1]}      # stop the turn [N m]
