# Brief section 7, protocol 3 (2D): sharp, chamfered (45 deg x 0.5 mm) and worn
# (wear flat 0.5 and 1.5 mm) cutters; groups that differ only in wear give E-S lines.
study: protocol-3-cutter-geometry-2d
kind: cut
reference: brief section 7.3
defaults:
  dim: 2d
  material: vosges-2d
  fidelity: thesis
  back_rake_deg: 15
  velocity_m_s: 1
cutters:
  sharp: {cutter: polyline2d, edge: sharp}
  chamfer-45x0.5: {cutter: polyline2d, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5}
  worn-0.5: {cutter: polyline2d, edge: blunt, wearflat_mm: 0.5}
  worn-1.5: {cutter: polyline2d, edge: blunt, wearflat_mm: 1.5}
factors:
  cutter: [sharp, chamfer-45x0.5, worn-0.5, worn-1.5]
  confinement_mpa: [0, 10, 20, 40]
  doc_mm: [0.5, 1.0, 1.5, 2.0]
