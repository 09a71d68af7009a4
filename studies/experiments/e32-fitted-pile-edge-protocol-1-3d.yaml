# docs/cutting-experiments.md, E32: protocol 1's pressurised points, held out, with the pile's
# edge fitted on the calibration subset alone (rockcut calibrate --target
# cutting-vosges-pile-edge --start vosges-3d: 10 and 30 MPa at DOC 1 mm, standard profile,
# seeds 1-3). The card is vosges-3d with the fitted cutter_contact.pile_edge_mm and nothing
# else changed; the jobs set no pile_edge_mm, so they cut with the card's. The standard
# profile at 20 and 40 MPa, DOC 0.5 and 1.5 mm, seeds 1-3 (the specimens of the shipped
# protocol-1 standard study); at 0 MPa the lamp is off and the edge changes nothing.
study: e32-fitted-pile-edge-protocol-1-3d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: studies/experiments/cards/vosges-3d-pile-edge.yaml
  fidelity: standard
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_loads: permeable-pile-centres
factors:
  confinement_mpa: [20, 40]
  doc_mm: [0.5, 1.5]
replicates: 3
