# Issue 3's cost and convergence case: the 13 mm sharp circular cutter, DOC 1 mm, back
# rake 15 deg, 20 MPa, at each fidelity profile on one specimen seed. Run it one job at a
# time so each wall time is the whole machine's:
#   rockcut run studies/profile-convergence-3d.yaml --jobs 1
# (docs/cutting.md quotes the particles, steps, wall times and E it gave).
study: profile-convergence-3d
kind: cut
reference: issue 3 (fidelity and cost); brief sections 2-5
defaults:
  dim: 3d
  material: vosges-3d
  cutter: circular
  edge: sharp
  doc_mm: 1
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_mpa: 20
factors:
  fidelity: [quick, standard, thesis]
