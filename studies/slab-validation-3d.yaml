# Brief section 7, slab validation (3D slab model): atmospheric cuts by a sharp 10 mm
# rectangular cutter at back rake 15 deg, DOC 0.2-1.6 mm, over a sample as wide as the
# cutter whose entry and side walls reach half its height (setup: slab). The study cut
# 20 mm at 3 cm/s; at the thesis profile that is some 10^7 steps a cut, so this file
# runs the quick profile at 1 m/s over 10 mm, and `--set fidelity=thesis --set
# velocity_m_s=0.03 --set cut_length_mm=20` gives the protocol as written.
study: slab-validation-3d
kind: cut
reference: brief section 7; shared/reference/slab_validation_protocol.csv
defaults:
  dim: 3d
  material: vosges-3d
  setup: slab
  fidelity: quick
  cutter: rectangular
  edge: sharp
  back_rake_deg: 15
  velocity_m_s: 1
  cut_length_mm: 10
factors:
  doc_mm: [0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6]
