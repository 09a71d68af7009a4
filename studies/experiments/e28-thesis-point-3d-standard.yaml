# docs/cutting-experiments.md, E28: the thesis cut of issue 21's check (20 MPa, DOC 1 mm,
# back rake 15 deg, the shipped vosges-3d card, the profile's 25 mm block and 20 mm cut)
# at the standard profile (grains x2), three seeds, to set beside the one thesis cut
# `rockcut cut ... --fidelity thesis` of the same point: the two differ only in the grains.
study: e28-thesis-point-3d-standard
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
  confinement_mpa: 20
factors:
  doc_mm: [1]
replicates: 3
