# docs/cutting-experiments.md, E33 (next): E32's fitted card at the thesis profile (the
# study's grains), issue 21's thesis point: 20 MPa, DOC 1 mm, seeds 1-3. Does a fixed edge
# of 1.33 mm, fitted at the standard profile, hold at the study's grains (E30's one seed at
# 1 mm gave 0.72 of the reference)? About an hour a cut on 2 cores here: one shard each,
# shard I/3 being seed I+1 (I = 0, 1, 2: the jobs whose position % 3 == I),
#   rockcut run studies/experiments/e33-fitted-pile-edge-thesis-3d.yaml --shard 0/3 \
#       --jobs 1 --threads-per-job 2 --db results/e33-shard0.db
# then rockcut merge the shard databases. Seed 2 (shard 1/3) ran on 2026-12-24.
study: e33-fitted-pile-edge-thesis-3d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: studies/experiments/cards/vosges-3d-pile-edge.yaml
  fidelity: thesis
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_loads: permeable-pile-centres
  confinement_mpa: 20
factors:
  doc_mm: [1]
replicates: 3
