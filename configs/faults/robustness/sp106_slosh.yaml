# Robustness case (tools/make_robustness): the other slosh model as the truth. Every controller
# was built and trained on the CFD-calibrated pendulum (builtin:cfd); here the liquid
# follows the SP-106 correlation (builtin:sp106).
faults:
  slosh:
    table: builtin:sp106
