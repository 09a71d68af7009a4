# The synthetic rock's failure envelope: UCS and triaxial tests over sigma3 0-70 MPa on
# the calibrated 2D card (the E_opt model takes its Mohr-Coulomb angles from this).
study: lab-envelope-2d
kind: lab
reference: brief section 4; shared/reference/failure_envelope.csv
defaults:
  dim: 2d
  material: vosges-2d
factors:
  sigma3_mpa: [0, 5, 10, 20, 30, 40, 50, 70]
