# Thruster 5 (+y, docs/physics.md 3) fails off at a time drawn per episode in [100, 500] s, from
# the episode's own stream: mid-approach for most starts (the nominal flights dock after
# 360-1100 s). The vehicle's fault detection isolates it and flies on with the other eleven.
faults:
  thrusters:
    failed_off: [{thruster: 5, from: [100, 500]}]
