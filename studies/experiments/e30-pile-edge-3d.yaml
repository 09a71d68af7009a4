# docs/cutting-experiments.md, E30: a pile edge of a physical height. E29 found that the
# debris next to the surface carries much of the pressure's effect and that the shipped
# rule (the pile counted from a grain's bottom) puts the pile's edge one grain radius
# above the surface, so that it moves with the profile; counted by the centres, the edge
# sits at the surface and E is lower still. Here the centres rule's pile begins at a
# height that is the same at every grain size (pile_edge_mm): the debris on the face
# below it stays loaded, the pile above it lets the mud through. The thesis point (20
# MPa, DOC 1 mm), quick and standard profiles, three seeds each; run into E28's database,
# whose jobs (bottom rule, and E29's centres rule at the surface) are the same specimens:
#   rockcut run studies/experiments/e30-pile-edge-3d.yaml --db results/e28-thesis-point-3d-standard.db
study: e30-pile-edge-3d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: vosges-3d
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
  confinement_mpa: 20
  doc_mm: 1
  confinement_loads: permeable-pile-centres
factors:
  fidelity: [quick, standard]
  pile_edge_mm: [0.5, 1, 2]
replicates: 3
