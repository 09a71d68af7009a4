# Brief section 7, protocol 3 (3D): the circular cutter sharp and chamfered
# (15/30/45/60 deg x 0.25/0.5 mm); the 10 x 10 mm rectangular cutter sharp,
# chamfered (45 deg x 0.5 mm) and worn (wear flat 0.25/0.5/1/2 mm).
study: protocol-3-cutter-geometry-3d
kind: cut
reference: brief section 7.3
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: thesis
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
cutters:
  circ-sharp: {cutter: circular, edge: sharp}
  circ-15x0.25: {cutter: circular, edge: chamfered, chamfer_angle_deg: 15, chamfer_length_mm: 0.25}
  circ-15x0.5: {cutter: circular, edge: chamfered, chamfer_angle_deg: 15, chamfer_length_mm: 0.5}
  circ-30x0.25: {cutter: circular, edge: chamfered, chamfer_angle_deg: 30, chamfer_length_mm: 0.25}
  circ-30x0.5: {cutter: circular, edge: chamfered, chamfer_angle_deg: 30, chamfer_length_mm: 0.5}
  circ-45x0.25: {cutter: circular, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.25}
  circ-45x0.5: {cutter: circular, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5}
  circ-60x0.25: {cutter: circular, edge: chamfered, chamfer_angle_deg: 60, chamfer_length_mm: 0.25}
  circ-60x0.5: {cutter: circular, edge: chamfered, chamfer_angle_deg: 60, chamfer_length_mm: 0.5}
  rect-sharp: {cutter: rectangular, edge: sharp}
  rect-45x0.5: {cutter: rectangular, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5}
  rect-worn-0.25: {cutter: rectangular, edge: blunt, wearflat_mm: 0.25}
  rect-worn-0.5: {cutter: rectangular, edge: blunt, wearflat_mm: 0.5}
  rect-worn-1: {cutter: rectangular, edge: blunt, wearflat_mm: 1.0}
  rect-worn-2: {cutter: rectangular, edge: blunt, wearflat_mm: 2.0}
factors:
  cutter: [circ-sharp, circ-15x0.25, circ-15x0.5, circ-30x0.25, circ-30x0.5, circ-45x0.25,
           circ-45x0.5, circ-60x0.25, circ-60x0.5, rect-sharp, rect-45x0.5, rect-worn-0.25,
           rect-worn-0.5, rect-worn-1, rect-worn-2]
  confinement_mpa: [0, 20]
  doc_mm: [0.5, 1.0]
