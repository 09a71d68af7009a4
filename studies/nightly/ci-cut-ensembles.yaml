# Statistical cut cases of the CI regression: whole 2D test-profile cuts, 8 specimens each.
study: nightly-ci-cut-ensembles
kind: cut
replicates: 8
defaults: {dim: 2d, fidelity: test, back_rake_deg: 15, velocity_m_s: 1, cut_length_mm: 3, doc_mm: 1.0}
points:
  - {edge: sharp, confinement_mpa: 10}
