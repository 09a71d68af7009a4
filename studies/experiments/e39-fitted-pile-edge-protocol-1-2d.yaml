# docs/cutting-experiments.md, E39: protocol 1's pressurised points in 2D, held out, with the
# 2D card's pile edge fitted on 10 and 30 MPa at DOC 1 mm
# (materials/targets/cutting-vosges-2d-pile-edge.yaml; the card it wrote is
# studies/experiments/cards/vosges-2d-pile-edge.yaml, vosges-2d with the edge and its
# provenance). The jobs name no edge, so they cut with the card's and the centres rule.
# The specimens of studies/validation-protocol-1-2d.yaml, seeds 1-3; 12 cuts, ~25 s each.
study: e39-fitted-pile-edge-protocol-1-2d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 2d
  material: studies/experiments/cards/vosges-2d-pile-edge.yaml
  fidelity: standard
  cutter: polyline2d
  edge: sharp
  back_rake_deg: 15
  velocity_m_s: 1
  confinement_loads: permeable-pile-centres
factors:
  confinement_mpa: [20, 40]
  doc_mm: [0.5, 1.5]
replicates: 3
