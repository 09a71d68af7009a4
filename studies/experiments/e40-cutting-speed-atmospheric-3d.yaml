# docs/cutting-experiments.md, E40: is the atmospheric cut's shortfall (E 0.61 / 0.66 of
# the reference at the standard profile, protocol 1 at 0 MPa) a rate effect? The study cut
# at 1 m/s with PFC's local damping 0.7, as we do; if our cut depended on the speed where
# the study's did not, the shortfall could come from it. One suspect: the cutting
# velocity doubled (2 m/s), everything else protocol 1's 0 MPa rows at the standard
# profile, seeds 1-3, paired with docs/data/validation-3d-standard.csv (1 m/s, same seeds,
# same specimens). A slower cut is the quasi-static limit; if doubling the speed does not
# lower E, a slower cut cannot raise it by a rate effect either.
#   rockcut run studies/experiments/e40-cutting-speed-atmospheric-3d.yaml --jobs 1
study: e40-cutting-speed-atmospheric-3d
kind: cut
reference: brief sections 5 and 7.1; shared/reference/sharp_circular_sr0_br15.csv (0 MPa, DOC 0.5 / 1.5 mm)
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: standard
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  confinement_mpa: 0
  velocity_m_s: 2
factors:
  doc_mm: [1.5, 0.5]
replicates: 3
