# docs/cutting-experiments.md, E29: under pressure E falls as the grains get finer
# (quick > standard > thesis at the thesis point, E28). The pile the mud flows through is
# counted from a grain's bottom ("wholly above the initial surface"), so its lower edge
# lies one grain radius above the surface and rises with the grain size. Counted by the
# grains' centres (permeable-pile-centres) it does not. The thesis point (20 MPa, DOC 1 mm)
# at the quick and standard profiles with both counts, three seeds each; run into E28's
# database, whose standard permeable-pile jobs are the same jobs:
#   rockcut run studies/experiments/e29-pile-by-centres-3d.yaml --db results/e28-thesis-point-3d-standard.db
study: e29-pile-by-centres-3d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: vosges-3d
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_mpa: 20
  doc_mm: 1
factors:
  fidelity: [quick, standard]
  confinement_loads: [permeable-pile, permeable-pile-centres]
replicates: 3
