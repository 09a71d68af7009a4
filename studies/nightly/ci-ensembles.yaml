# Statistical lab case of the CI regression: the 2D UCS test on its default 15 mm square,
# 12 specimens (seeds 1..12), judged by a paired t-test (same seeds) and Brown-Forsythe
# against the baseline's ensemble (docs/regression.md).
study: nightly-ci-ensembles
kind: lab
replicates: 12
points:
  - {dim: 2d, test: ucs}
