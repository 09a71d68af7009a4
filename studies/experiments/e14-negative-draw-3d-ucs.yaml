# docs/cutting-experiments.md, E14: the UCS of studies/experiments/cards/x3d-clamp.yaml
# beside the shipped card's (6 mm cube, the nightly's size; seeds 1-3, paired).
study: e14-negative-draw-3d-ucs
kind: lab
factors:
  material: [vosges-3d, studies/experiments/cards/x3d-clamp.yaml]
defaults: {dim: 3d, test: ucs, size_mm: 6}
replicates: 3
