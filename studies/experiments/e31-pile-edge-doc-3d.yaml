# docs/cutting-experiments.md, E31: does E30's pile edge of 1 mm, measured at the thesis
# point (20 MPa, DOC 1 mm), carry to the other points of protocol 1 under pressure? The
# standard profile at 20 and 40 MPa, DOC 0.5 and 1.5 mm, seeds 1-3: the specimens of the shipped
# protocol-1 standard study (studies/validation-protocol-1-3d-standard.yaml), whose rows
# (the bottom rule) are docs/validation.md's standard table. ~4 min a cut on one thread.
study: e31-pile-edge-doc-3d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: standard
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_loads: permeable-pile-centres
  pile_edge_mm: 1
factors:
  confinement_mpa: [20, 40]
  doc_mm: [0.5, 1.5]
replicates: 3
