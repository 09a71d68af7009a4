# Brief section 7, protocol 2: back rake, side rake, pressure and depth of cut for the
# sharp 13 mm circular cutter. Back rakes 30 and 45 deg were cut at DOC 1 and 2 mm
# only; side rake 60 deg is an extra point. 242 jobs: plan before you run.
study: protocol-2-cutting-parameters
kind: cut
reference: brief section 7.2
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: thesis
  cutter: circular
  edge: sharp
  velocity_m_s: 1
factors:
  back_rake_deg: [15, 30, 45]
  side_rake_deg: [0, 5, 10, 20, 40]
  confinement_mpa: [0, 5, 10, 20, 30, 40]
  doc_mm: [0.5, 1.0, 1.5, 2.0]
exclude:
  - {back_rake_deg: [30, 45], doc_mm: [0.5, 1.5]}
points:
  - {back_rake_deg: 15, side_rake_deg: 60, confinement_mpa: 0, doc_mm: 1.0}
  - {back_rake_deg: 15, side_rake_deg: 60, confinement_mpa: 20, doc_mm: 1.0}
