# docs/cutting-experiments.md, E24: this section-8 study on E21's lamp and friction
# (confinement_loads: permeable-pile, card vosges-3d-permeable-pile), three seeds a point.
# Brief section 8: E increases and M decreases with back rake (sharp circular, DOC 1 mm).
study: e24-back-rake
kind: cut
defaults: {dim: 3d, material: studies/experiments/cards/vosges-3d-permeable-pile.yaml, confinement_loads: permeable-pile, fidelity: quick, cutter: circular, edge: sharp,
           doc_mm: 1, side_rake_deg: 0, velocity_m_s: 1}
factors:
  confinement_mpa: [0, 20]
  back_rake_deg: [15, 30, 45]
# Six specimens a point, chosen from the scatter of the first three: at that count a 5 % test
# finds most of the section-8 changes the first three showed, at their measured size, with
# 80 % power (docs/experiments/section8.py, last column; docs/validation.md).
replicates: 3
