# Robustness case (tools/make_robustness): nonlinear relative two-body motion as the truth (the
# MPC plans on CW, the policies were trained on CW).
faults:
  orbit_model: two_body
