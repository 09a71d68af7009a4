# Statistical cases of the CI regression: small 2D UCS tests and 2D test-profile cuts,
# each point as an ensemble of replicate specimens (seeds 1..n), judged by Welch's t and
# Brown-Forsythe against the baseline's ensemble (docs/regression.md).
study: nightly-ci-ensembles
kind: lab
replicates: 16
points:
  - {dim: 2d, test: ucs, size_mm: 6}
