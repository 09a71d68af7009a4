# Lab cases of the nightly regression: UCS and triaxial in 3D (6 mm cube) and 2D.
study: nightly-lab
kind: lab
points:
  - {dim: 3d, test: ucs, size_mm: 6}
  - {dim: 3d, test: triaxial, sigma3_mpa: 20, size_mm: 6}
  - {dim: 2d, test: ucs}
  - {dim: 2d, test: triaxial, sigma3_mpa: 20}
