# docs/cutting-experiments.md, E18: the UCS of a denser, better-connected packing
# (studies/experiments/cards/x3d-gap0.02.yaml: pairs up to 0.02 mm apart bonded and kept,
# then calibrated on the lab targets) against the shipped card, on the 6 mm cube of E14
# (seeds 1-3, paired).
study: e18-packing-3d-ucs
kind: lab
defaults: {dim: 3d, test: ucs, size_mm: 6}
factors:
  material: [vosges-3d, studies/experiments/cards/x3d-gap0.02.yaml]
replicates: 3
