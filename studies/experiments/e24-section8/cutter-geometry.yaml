# docs/cutting-experiments.md, E24: this section-8 study on E21's lamp and friction
# (confinement_loads: permeable-pile, card vosges-3d-permeable-pile), three seeds a point.
# Brief section 8: a chamfer lowers M strongly and raises E mildly; a wear flat raises Fn
# more than Ft (M falls with wear) and the (Ft, Fn) points of growing wear line up.
# Back rake 15, side rake 0, DOC 1 mm.
study: e24-cutter-geometry
kind: cut
defaults: {dim: 3d, material: studies/experiments/cards/vosges-3d-permeable-pile.yaml, confinement_loads: permeable-pile, fidelity: quick, doc_mm: 1, back_rake_deg: 15,
           side_rake_deg: 0, velocity_m_s: 1}
cutters:
  circ-sharp: {cutter: circular, edge: sharp}
  circ-45x0.5: {cutter: circular, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5}
  rect-sharp: {cutter: rectangular, edge: sharp}
  rect-worn-1: {cutter: rectangular, edge: blunt, wearflat_mm: 1.0}
  rect-worn-2: {cutter: rectangular, edge: blunt, wearflat_mm: 2.0}
factors:
  confinement_mpa: [0, 20]
  cutter: [circ-sharp, circ-45x0.5, rect-sharp, rect-worn-1, rect-worn-2]
# Six specimens a point, chosen from the scatter of the first three: at that count a 5 % test
# finds most of the section-8 changes the first three showed, at their measured size, with
# 80 % power (docs/experiments/section8.py, last column; docs/validation.md).
replicates: 3
