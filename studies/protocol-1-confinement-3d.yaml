# Brief section 7, protocol 1 (3D): the sharp 13 mm circular cutter under mud pressure.
# Thesis resolution is hours per job here; try it first with --set fidelity=quick.
study: protocol-1-confinement-3d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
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
  confinement_mpa: [0, 10, 20, 30, 40]
  doc_mm: [0.5, 1.5]
