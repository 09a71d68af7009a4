# Deterministic lab case of the CI regression: one small 2D UCS test (servo walls, bonds,
# the brittle stop), exact on the portable build.
study: nightly-ci-short-lab
kind: lab
points:
  - {dim: 2d, test: ucs, size_mm: 6, seed: 101}
