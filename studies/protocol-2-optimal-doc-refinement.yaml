# Brief section 7, protocol 2 refinement: the extra depths of cut that locate the
# optimal DOC at each pressure (the atmospheric runs at 0.1 MPa, as the study did).
# With protocol 2's DOC 0.5-2 mm at side rake 0 they give `rockcut summary --optimal-doc`.
study: protocol-2-optimal-doc-refinement
kind: cut
reference: brief sections 6 and 7.2; shared/reference/optimal_doc.csv
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: thesis
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
factors:
  confinement_mpa: [0.1, 5, 10, 20, 30, 40]
  doc_mm: [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5]
