# Brief section 7, slab validation (2D model): atmospheric cuts by a sharp cutter at
# back rake 15 deg, DOC 0.2-1.6 mm, 20 mm long at 3 cm/s. The 3D slab model (sample as
# wide as the 10 mm cutter, free side faces) is not built yet.
study: slab-validation-2d
kind: cut
reference: brief section 7; shared/reference/slab_validation_protocol.csv
defaults:
  dim: 2d
  material: vosges-2d
  fidelity: thesis
  cutter: polyline2d
  edge: sharp
  back_rake_deg: 15
  velocity_m_s: 0.03
  cut_length_mm: 20
factors:
  doc_mm: [0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6]
