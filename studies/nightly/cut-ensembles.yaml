# Statistical cut cases of the nightly regression: whole quick-profile cuts, 6 specimens
# each: E, S, M, forces and cracks only have a distribution.
study: nightly-cut-ensembles
kind: cut
replicates: 6
defaults: {fidelity: quick, back_rake_deg: 15, velocity_m_s: 1, doc_mm: 1.0}
points:
  - {dim: 3d, cutter: circular, edge: sharp, confinement_mpa: 20, cut_length_mm: 5}
  - {dim: 2d, edge: sharp, confinement_mpa: 10}
