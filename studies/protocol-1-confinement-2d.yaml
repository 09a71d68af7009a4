# Brief section 7, protocol 1 (2D): the sharp polyline cutter (plane strain) under mud pressure.
# Thesis resolution is hours per job here; try it first with --set fidelity=quick.
study: protocol-1-confinement-2d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 2d
  material: vosges-2d
  fidelity: thesis
  cutter: polyline2d
  edge: sharp
  back_rake_deg: 15
  velocity_m_s: 1
factors:
  confinement_mpa: [0, 10, 20, 30, 40]
  doc_mm: [0.5, 1.5]
