# Deterministic lab cases of the nightly regression: one 3D UCS and triaxial test (6 mm
# cube) and one 2D triaxial test, each run once (seed 101, apart from the ensembles').
study: nightly-short-lab
kind: lab
defaults: {seed: 101}
points:
  - {dim: 3d, test: ucs, size_mm: 6}
  - {dim: 3d, test: triaxial, sigma3_mpa: 20, size_mm: 6}
  - {dim: 2d, test: triaxial, sigma3_mpa: 20}
