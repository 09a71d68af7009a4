# A first campaign that runs in a few minutes on a 2-core machine: a 2D sharp cutter and
# two worn ones at four depths of cut, with and without mud pressure, three specimens
# (seeds) a point (72 quick-profile jobs), so that every mean comes with its 95 %
# interval. Enough for an E-S line per (DOC, pressure) group and an optimal-DOC fit per
# (cutter, pressure); quick-profile numbers are for trying the tool, not results
# (docs/cutting.md).
#   rockcut plan studies/quickstart.yaml
#   rockcut run studies/quickstart.yaml            # into results/quickstart.db
#   rockcut query results/quickstart.db --columns doc_mm,confinement_mpa,cutter_name,e_mpa,s_mpa,m
#   rockcut summary results/quickstart.db --es ; rockcut report results/quickstart.db --out results/quickstart-report
study: quickstart
kind: cut
description: 2D quick-profile cuts, sharp and 0.5/1 mm wear flats, DOC 0.5-2 mm, 0 and 10 MPa
defaults:
  dim: 2d
  material: vosges-2d
  fidelity: quick
  back_rake_deg: 15
  velocity_m_s: 1
  cut_length_mm: 10
cutters:
  sharp: {cutter: polyline2d, edge: sharp}
  worn-0.5mm: {cutter: polyline2d, edge: blunt, wearflat_mm: 0.5}
  worn-1mm: {cutter: polyline2d, edge: blunt, wearflat_mm: 1.0}
factors:
  confinement_mpa: [0, 10]
  doc_mm: [0.5, 1.0, 1.5, 2.0]
  cutter: [sharp, worn-0.5mm, worn-1mm]
replicates: 3
