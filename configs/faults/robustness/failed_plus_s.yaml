# Robustness case (tools/make_robustness): thruster 0 (fires along body +x, which is RSW +S in the
# docking attitude: the one that pushes the chaser toward the target) fails off at the start.
faults:
  thrusters:
    failed_off: [{thruster: 0, from: 0}]
