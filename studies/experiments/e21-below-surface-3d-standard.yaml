# docs/cutting-experiments.md, E21: protocol 1 at the standard profile with the mud
# loading the rock and the crushed zone but not the debris pile wholly above the initial
# surface (confinement_loads: below-surface, E6 and E19), and the cutter friction refitted
# with it on the calibration subset (E20: studies/experiments/cards/vosges-3d-below-surface.yaml,
# written by
#  rockcut calibrate --target studies/experiments/targets/cutting-vosges-below-surface.yaml
#    --start vosges-3d --out studies/experiments/cards/vosges-3d-below-surface.yaml
#    --name vosges-3d-below-surface),
# against studies/validation-protocol-1-3d-standard.yaml (the study's lamp, friction 0.134).
study: e21-below-surface-3d-standard
kind: cut
reference: brief sections 2 and 5; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: studies/experiments/cards/vosges-3d-below-surface.yaml
  fidelity: standard
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_loads: below-surface
factors:
  confinement_mpa: [0, 20, 40]
  doc_mm: [0.5, 1.5]
replicates: 3
