# Issue 22, item 2: the profiles against each other at a geometry point, the 13 mm
# circular cutter with the default 45 deg x 0.5 mm chamfer, DOC 1 mm, back rake 15 deg,
# 20 MPa, three specimens a profile. docs/cutting.md ("Cost and convergence between
# profiles") quotes the means, intervals and core-seconds:
#   rockcut run studies/profile-convergence-chamfer-3d.yaml
#   rockcut summary results/profile-convergence-chamfer-3d.db --x fidelity --format json
study: profile-convergence-chamfer-3d
kind: cut
reference: issue 22 (a campaign profile that agrees with the thesis profile); brief section 8
defaults:
  dim: 3d
  material: vosges-3d
  cutter: circular
  edge: chamfered
  doc_mm: 1
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_mpa: 20
factors:
  fidelity: [quick, standard]
replicates: 3
