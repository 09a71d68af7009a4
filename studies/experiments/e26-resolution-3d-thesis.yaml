# docs/cutting-experiments.md, E26: does the atmospheric cut's shortfall (E0 ~0.6 of the
# reference at the standard profile, E21) come from the grain size? The same cut at the
# thesis profile (the study's grains, x1), on a shortened block (16 mm, a 10 mm
# cut, as the quick profile's) so that a thesis cut costs half an hour, not an hour; the
# two files differ only in the profile. Seeds 1-3, ~30-37 min each on 2 cores here (seed 1
# ran on 2026-12-22, seeds 2 and 3 on 2026-12-24, one shard each: --shard 1/3, --shard 2/3).
study: e26-resolution-3d-thesis
kind: cut
reference: brief sections 2 and 5; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: studies/experiments/cards/vosges-3d-permeable-pile.yaml
  fidelity: thesis
  block_length_mm: 16
  cut_length_mm: 10
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_mpa: 0
factors:
  doc_mm: [1.5]
replicates: 3
