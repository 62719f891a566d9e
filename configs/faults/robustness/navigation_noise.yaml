# Robustness case (tools/make_robustness): navigation errors, 1-sigma per axis, of a relative
# GNSS/lidar and star-tracker/gyro class navigation at 10-100 m: noise every 1 s step, bias per episode.
faults:
  navigation:
    position_noise: 0.01      # [m]
    velocity_noise: 0.001     # [m/s]
    attitude_noise_deg: 0.05  # [deg]
    rate_noise_deg_s: 0.005   # [deg/s]
    position_bias: 0.01       # [m]
    velocity_bias: 0.0005     # [m/s]
    attitude_bias_deg: 0.05   # [deg]
    rate_bias_deg_s: 0.002    # [deg/s]
