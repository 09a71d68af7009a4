# Calibration target of the 2D card's pile edge (docs/cutting-experiments.md, E39), fitted
# as E32 fitted the 3D one (rockcut calibrate --target cutting-vosges-2d-pile-edge
# --start vosges-2d): with confinement_loads permeable-pile-centres the chain loads
# the debris on the cutter face up to a height above the rock the pass cuts. The study
# gives no such height, so it is fitted, and only it (the friction stays the card's 0.4),
# on the friction's own subset. Points: ../shared/reference/sharp_circular_sr0_br15.csv,
# DOC 1 mm at 10 and 30 MPa, compared in E and M as the study compared its 2D model.
# Held out: every other row, in particular protocol 1's 0 / 20 / 40 MPa at DOC 0.5 and
# 1.5 mm. At the standard profile, the one the 2D validation reports (grains x1.5). The
# range is wider than the 3D one's: with the pile from one grain radius up the 2D cut under
# pressure is 0.36-0.50 of the reference (E23, docs/validation.md), and a first try over
# [0.25, 4] mm gave E 0.79 / 0.75 of the two points at its first evaluation, 4 mm.
name: cutting-vosges-2d-pile-edge
kind: cutting
source: "sharp_circular_sr0_br15.csv rows conf 10 and 30 MPa at DOC 1 mm (E 205 / 387 MPa, M 1.52 / 1.61)"
held_out: "protocol 1 (0, 20, 40 MPa at DOC 0.5 and 1.5 mm) and every other row"
cutter:
  shape: polyline2d
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
fidelity: standard
confinement_loads: permeable-pile-centres
seeds: [1, 2, 3]
fit: pile_edge
pile_edge_range_mm: [0.25, 8]
points:
  - {confinement_mpa: 10, doc_mm: 1, e_mpa: 205, m: 1.52}
  - {confinement_mpa: 30, doc_mm: 1, e_mpa: 387, m: 1.61}
