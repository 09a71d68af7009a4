# docs/cutting-experiments.md, E35: the pile counted from the rock the pass cuts. A second
# pass at 50 % overlap under 20 MPa cut dearer than the first (section 8: 299 against 245
# MPa, six seeds), where the study says it needs much less energy. Until E35 the pile the
# mud flows through was counted from the block's initial top, so the first pass's debris
# left in its groove, below that top, was loaded and held down like rock. The same six
# specimens are cut with the builds before and after (the job identities are the same):
#   rockcut run studies/experiments/e35-groove-pile-surface-3d.yaml --db results/e35-BUILD.db
# and with the fitted edge (E32's card, the centres rule):
#   ... --set material=studies/experiments/cards/vosges-3d-pile-edge.yaml \
#       --set confinement_loads=permeable-pile-centres
study: e35-groove-pile-surface-3d
kind: cut
defaults: {dim: 3d, material: vosges-3d, fidelity: quick, cutter: circular, edge: sharp,
           back_rake_deg: 15, side_rake_deg: 0, velocity_m_s: 1, confinement_mpa: 20}
factors:
  passes:
    - [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 50}]
replicates: 6
