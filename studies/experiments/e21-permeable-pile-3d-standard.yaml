# docs/cutting-experiments.md, E21: protocol 1 at the standard profile with the debris
# pile wholly above the initial surface letting the mud through to the rock under it
# (confinement_loads: permeable-pile, E22), and the cutter friction refitted with it on
# the calibration subset (E20: studies/experiments/cards/vosges-3d-permeable-pile.yaml,
# written by
#  rockcut calibrate --target studies/experiments/targets/cutting-vosges-permeable-pile.yaml
#    --start vosges-3d --out studies/experiments/cards/vosges-3d-permeable-pile.yaml
#    --name vosges-3d-permeable-pile),
# against studies/validation-protocol-1-3d-standard.yaml (the study's lamp, friction 0.134).
study: e21-permeable-pile-3d-standard
kind: cut
reference: brief sections 2 and 5; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: studies/experiments/cards/vosges-3d-permeable-pile.yaml
  fidelity: standard
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_loads: permeable-pile
factors:
  confinement_mpa: [0, 20, 40]
  doc_mm: [0.5, 1.5]
replicates: 3
