# Calibration targets: polyaxial lab tests on Vosges sandstone
# (../shared/reference/lab_polyaxial.csv, rows sigma3 = 0 and 20 MPa).
name: lab-vosges
source: "reference study, lab polyaxial tests (lab_polyaxial.csv)"
ucs_mpa: 71
young_modulus_gpa: 8.668
confined_sigma3_mpa: 20
confined_peak_mpa: 148
tolerance: 0.10
behaviour_unconfined: brittle
behaviour_confined: ductile
