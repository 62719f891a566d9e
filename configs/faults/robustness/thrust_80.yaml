# Robustness case (tools/make_robustness): every thruster delivers 80 % of its nominal thrust.
faults:
  thrusters:
    thrust_scale: 0.8
