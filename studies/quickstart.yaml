# A first campaign that runs in a few minutes on a 2-core machine: 2D sharp and worn
# cutters at four depths of cut, with and without mud pressure. Enough for an E-S
# diagram per (DOC, pressure) group and an optimal-DOC fit per pressure.
#   rockcut plan studies/quickstart.yaml
#   rockcut run studies/quickstart.yaml            # into results/quickstart.db
#   rockcut query results/quickstart.db --columns doc_mm,confinement_mpa,cutter_name,e_mpa,s_mpa,m
study: quickstart
kind: cut
description: 2D quick-profile cuts, sharp and 1 mm wear flat, DOC 0.5-2 mm, 0 and 10 MPa
defaults:
  dim: 2d
  material: vosges-2d
  fidelity: quick
  back_rake_deg: 15
  velocity_m_s: 1
  cut_length_mm: 12
  seed: 1
cutters:
  sharp: {cutter: polyline2d, edge: sharp}
  worn-1mm: {cutter: polyline2d, edge: blunt, wearflat_mm: 1.0}
factors:
  confinement_mpa: [0, 10]
  doc_mm: [0.5, 1.0, 1.5, 2.0]
  cutter: [sharp, worn-1mm]
