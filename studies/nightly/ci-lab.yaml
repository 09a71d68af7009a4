# Lab case of the CI regression subset: a small 2D UCS test.
study: nightly-ci-lab
kind: lab
points:
  - {dim: 2d, test: ucs, size_mm: 6}
