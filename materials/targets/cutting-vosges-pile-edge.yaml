# Calibration target of the pile's edge (rockcut calibrate --target cutting-vosges-pile-edge
# --start vosges-3d): with confinement_loads permeable-pile-centres the mud loads the debris
# on the cutter face up to a height above the initial surface (docs/cutting-experiments.md,
# E30-E32). The study gives no such height, so it is fitted, and only it (the friction stays
# the card's), on the same two reference cuts as the friction (cutting-vosges).
# Points: ../shared/reference/sharp_circular_sr0_br15.csv, sharp 13 mm circular cutter,
# back rake 15, side rake 0, DOC 1 mm at 10 and 30 MPa. Held out for validation: every
# other row, in particular protocol 1's 0 / 20 / 40 MPa at DOC 0.5 and 1.5 mm.
# At the standard profile, the one protocol 1 is checked at: the edge is a length, and the
# quick profile's coarser grains cut dearer at every edge (E30). The range ends at 2 mm:
# at 2.25 mm both points cut dearer than the reference (E 223 / 456 MPa, M 1.61 / 1.81;
# E32's first try).
name: cutting-vosges-pile-edge
kind: cutting
source: "sharp_circular_sr0_br15.csv rows conf 10 and 30 MPa at DOC 1 mm (E 205 / 387 MPa, M 1.52 / 1.61)"
held_out: "protocol 1 (0, 20, 40 MPa at DOC 0.5 and 1.5 mm) and every other row"
cutter:
  shape: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
fidelity: standard
confinement_loads: permeable-pile-centres
seeds: [1, 2, 3]
fit: pile_edge
pile_edge_range_mm: [0.25, 2]
points:
  - {confinement_mpa: 10, doc_mm: 1, e_mpa: 205, m: 1.52}
  - {confinement_mpa: 30, doc_mm: 1, e_mpa: 387, m: 1.61}
