# Deterministic cases of the CI regression: each run once, over short horizons (1 mm of
# cut at the test profile, a small UCS test), compared bit for bit on the portable build
# and within round-off on any other (docs/regression.md).
study: nightly-ci-short
kind: cut
defaults: {fidelity: test, back_rake_deg: 15, velocity_m_s: 1, seed: 1, cut_length_mm: 1}
points:
  - {dim: 3d, cutter: circular, edge: sharp, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 3d, cutter: rectangular, edge: blunt, wearflat_mm: 0.5, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 2d, edge: sharp, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 2d, edge: chamfered, doc_mm: 1.0, confinement_mpa: 0, passes: [{doc_mm: 1}, {doc_mm: 1.5}]}
