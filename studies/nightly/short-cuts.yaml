# Deterministic cut cases of the nightly regression: every cutting path (3D and 2D,
# circular and rectangular, chamfer, side rake, wear flat, mud pressure, two passes) over
# a short horizon (1 mm of cut at the quick profile), each run once: bit for bit on the
# portable build, within round-off on any other (docs/regression.md).
study: nightly-short-cuts
kind: cut
defaults: {fidelity: quick, back_rake_deg: 15, velocity_m_s: 1, seed: 1, cut_length_mm: 1}
points:
  - {dim: 3d, cutter: circular, edge: sharp, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 3d, cutter: circular, edge: sharp, doc_mm: 1.0, confinement_mpa: 20}
  - {dim: 3d, cutter: circular, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5, doc_mm: 1.0, confinement_mpa: 10, side_rake_deg: 10}
  - {dim: 3d, cutter: rectangular, edge: sharp, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 3d, cutter: rectangular, edge: blunt, wearflat_mm: 1.0, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 3d, cutter: circular, edge: sharp, confinement_mpa: 0, cut_length_mm: 2, passes: [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 50}]}
  - {dim: 2d, edge: sharp, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 2d, edge: sharp, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 2d, edge: chamfered, chamfer_angle_deg: 45, chamfer_length_mm: 0.5, doc_mm: 1.0, confinement_mpa: 0}
  - {dim: 2d, edge: blunt, wearflat_mm: 1.5, doc_mm: 1.0, confinement_mpa: 10}
  - {dim: 2d, edge: sharp, confinement_mpa: 0, cut_length_mm: 2, passes: [{doc_mm: 1}, {doc_mm: 2}]}
