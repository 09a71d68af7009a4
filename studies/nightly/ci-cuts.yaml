# Cutting cases of the CI regression subset (test profile, a few seconds each).
study: nightly-ci-cuts
kind: cut
defaults: {fidelity: test, back_rake_deg: 15, velocity_m_s: 1, seed: 1, cut_length_mm: 3}
points:
  - {dim: 3d, cutter: circular, edge: sharp, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 3d, cutter: rectangular, edge: blunt, wearflat_mm: 0.5, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 2d, edge: sharp, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 2d, edge: chamfered, doc_mm: 1.0, confinement_mpa: 0, passes: [{doc_mm: 1}, {doc_mm: 1.5}]}
