# docs/cutting-experiments.md, E38: is the atmospheric cut's shortfall at the campaign
# profiles (E 0.61 / 0.66 of the reference at the standard profile, protocol 1) the
# grains? E26 measured it on a shortened block; this is the profiles' own 25 mm block and
# 20 mm cut, at 0 MPa and DOC 1 mm (reference E 73 MPa, M 1.49: a row neither protocol 1
# nor the cutter's calibration uses), on the shipped card. The thesis profile, seed 1
# (~35-40 min on 2 cores here):
#   rockcut run studies/experiments/e38-atmospheric-full-block-3d.yaml --jobs 1 --threads-per-job 2
# and the standard profile at the same point, seeds 1-3 (~3 min each on one thread):
#   rockcut run studies/experiments/e38-atmospheric-full-block-3d.yaml --set fidelity=standard \
#     --set replicates=3 --db results/e38-atmospheric-full-block-3d-standard.db
study: e38-atmospheric-full-block-3d
kind: cut
reference: brief sections 2 and 5; shared/reference/sharp_circular_sr0_br15.csv (0 MPa, DOC 1 mm)
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: thesis
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_mpa: 0
factors:
  doc_mm: [1]
replicates: 1
