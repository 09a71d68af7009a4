# docs/cutting-experiments.md, experiment 4: the UCS of the cards of
# e4-bond-strengths-3d.yaml (6 mm cube, the nightly's size; seeds 1-3, paired).
study: e4-bond-strengths-3d-ucs
kind: lab
factors:
  material: [vosges-3d, studies/experiments/cards/x3d-tensile1.5.yaml, studies/experiments/cards/x3d-shear1.5.yaml]
defaults: {dim: 3d, test: ucs, size_mm: 6}
replicates: 3
