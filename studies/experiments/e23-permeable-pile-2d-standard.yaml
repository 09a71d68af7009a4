# docs/cutting-experiments.md, E23: the 2D protocol-1 study (studies/validation-protocol-1-2d.yaml)
# with the chain kept off the debris wholly above the initial surface (confinement_loads:
# permeable-pile), the shipped 2D card otherwise.
study: e23-permeable-pile-2d-standard
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 2d
  material: vosges-2d
  confinement_loads: permeable-pile
  fidelity: standard  # thesis blows up under pressure here (docs/validation.md)
  cutter: polyline2d
  edge: sharp
  back_rake_deg: 15
  velocity_m_s: 1
factors:
  confinement_mpa: [0, 20, 40]
  doc_mm: [0.5, 1.5]
replicates: 3
