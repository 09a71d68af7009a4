# E20 (docs/cutting-experiments.md): the cutting-vosges target with the debris pile
# wholly above the initial surface letting the mud through to the rock under it, neither
# loaded nor shading (confinement_loads: permeable-pile, E22). Same points, seeds and
# profile as materials/targets/cutting-vosges.yaml; held out likewise: protocol 1 (0, 20,
# 40 MPa at DOC 0.5 and 1.5 mm) and every other row. The range reaches 0.8 because a
# steady cut may ask for more face friction than the drifting one did (a sharp face at
# 15 deg of back rake gives M ~1.5 near a friction of 0.3).
name: cutting-vosges-permeable-pile
kind: cutting
source: "sharp_circular_sr0_br15.csv rows conf 10 and 30 MPa at DOC 1 mm (E 205 / 387 MPa, M 1.52 / 1.61)"
held_out: "protocol 1 (0, 20, 40 MPa at DOC 0.5 and 1.5 mm) and every other row"
cutter:
  shape: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
fidelity: quick
confinement_loads: permeable-pile
seeds: [1, 2, 3]
friction_range: [0, 0.8]
points:
  - {confinement_mpa: 10, doc_mm: 1, e_mpa: 205, m: 1.52}
  - {confinement_mpa: 30, doc_mm: 1, e_mpa: 387, m: 1.61}
