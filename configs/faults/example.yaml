# Faults and dispersions of the truth (src/sloshdock/dynamics/tanker/tanker_faults.h, docs/robustness.md).
# `sloshdock dock --faults FILE` and `sloshdock eval --faults FILE` fly every controller on this
# truth; the controller keeps its nominal model. Every key is optional, and an absent key takes
# its neutral default (no error). In this example the navigation section has errors of a good
# relative navigation (non-zero; their defaults are 0); every other value is its neutral default.
faults:
  orbit_model: ""         # the truth's relative orbit: "" = the model's, cw, two_body (nonlinear) or inertial; the MPC keeps CW
  navigation:               # 1-sigma; noise afresh every control step, bias once per episode (from its seed)
    position_noise: 0.005     # [m, RSW, per axis]
    velocity_noise: 0.0005    # [m/s]
    attitude_noise_deg: 0.02  # [deg, body]
    rate_noise_deg_s: 0.002   # [deg/s, body]
    position_bias: 0.005      # [m]
    velocity_bias: 0          # [m/s]
    attitude_bias_deg: 0.02   # [deg]
    rate_bias_deg_s: 0        # [deg/s]
  thrusters:
    thrust_scale: 1         # truth thrust / nominal: one number for all, or a list of 12, each in [0, 2]
    misalignment_deg: 0     # firing direction tilt [deg]: one number or 12, each in [0, 30]
    failed_off: []          # e.g. [{thruster: 0, from: 0}]: fires nothing from `from` [s];
                            # from: [200, 600] draws the time per episode
    stuck_on: []            # e.g. [{thruster: 3, start: 100, end: 110}]: on over [start, end) [s];
                            # no end: stuck for good; start: [200, 600] with duration: 60 draws the start
  mass:                     # truth = model x (1 + fraction)
    dry_mass: 0             # in (-0.5, 1]
    inertia: 0              # every principal moment, in (-0.5, 1]
    tank_offset: 0          # the tank centre's offset from the dry CoM, in [-1, 1]
  slosh:
    damping_scale: 1        # multiplies the truth's damping ratio, in [0.05, 20]
    table: ""               # the truth's equivalent-pendulum table (file or builtin:sp106 / builtin:cfd); "" = the model's
