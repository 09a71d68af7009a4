# Cutting cases of the nightly regression (quick profile).
study: nightly-cuts
kind: cut
defaults: {fidelity: quick, back_rake_deg: 15, velocity_m_s: 1, seed: 1}
points:
  - {dim: 3d, cutter: circular, edge: sharp, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 3d, cutter: circular, edge: sharp, doc_mm: 1.0, confinement_mpa: 20}
  - {dim: 3d, cutter: circular, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5, doc_mm: 1.0, confinement_mpa: 10, side_rake_deg: 10}
  - {dim: 3d, cutter: rectangular, edge: sharp, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 3d, cutter: rectangular, edge: blunt, wearflat_mm: 1.0, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 3d, cutter: circular, edge: sharp, confinement_mpa: 0, cut_length_mm: 6, passes: [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 50}]}
  - {dim: 2d, edge: sharp, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 2d, edge: sharp, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 2d, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 2d, edge: blunt, wearflat_mm: 1.5, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 2d, edge: sharp, confinement_mpa: 0, passes: [{doc_mm: 1}, {doc_mm: 2}]}
