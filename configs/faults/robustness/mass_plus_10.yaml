# Robustness case (tools/make_robustness): the truth's dry mass and inertia are 10 % above the model's.
faults:
  mass:
    dry_mass: 0.1
    inertia: 0.1
