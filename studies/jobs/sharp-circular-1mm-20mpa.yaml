# One linear cut: the study's sharp 13 mm circular cutter, DOC 1 mm, back rake 15 deg,
# 20 MPa mud pressure, at the quick fidelity. Run: rockcut cut studies/jobs/sharp-circular-1mm-20mpa.yaml
dim: 3d
material: vosges-3d
cutter: circular
edge: sharp
doc_mm: 1
back_rake_deg: 15
side_rake_deg: 0
velocity_m_s: 1
confinement_mpa: 20
fidelity: quick
seed: 1
