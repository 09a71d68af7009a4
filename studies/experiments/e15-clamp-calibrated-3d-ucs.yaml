# docs/cutting-experiments.md, E15: the UCS of studies/experiments/cards/x3d-clamp-calibrated.yaml
# on the 6 mm cube of E14 (seeds 1-3, paired with e14-negative-draw-3d-ucs.yaml).
study: e15-clamp-calibrated-3d-ucs
kind: lab
defaults: {dim: 3d, test: ucs, size_mm: 6, material: studies/experiments/cards/x3d-clamp-calibrated.yaml}
replicates: 3
