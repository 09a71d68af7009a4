# rockcut material card: engineering units (mm, GPa, MPa); loaded by core/material.cpp.
# docs/cutting-experiments.md, E18: pfc-vosges-3d with pairs up to 0.02 mm apart bonded (more
# bonds a ball, no stress locked in), with the shipped card's cutter friction; a start card.
name: pfc-vosges-3d-gap0.02
dim: 3
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3              # R_max / R_min, uniform radius distribution
  contact_modulus_gpa: 4       # Ec, PFC 4.0 definition
  kn_ks: 3
  friction: 4
cement:
  radius_multiplier: 1
  modulus_gpa: 16              # Eb, PFC 4.0 definition
  kn_ks: 4
  tensile_strength_mpa: {mean: 25, std: 70}
  shear_strength_mpa: {mean: 130, std: 60}
  negative_draw: resample      # the study is silent on negative draws
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.02       # E18: more bonds a ball, nothing locked in
damping:
  local: 0.7
cutter_contact:                # not given by the study: sets the face friction angle
  normal_stiffness_n_per_m: 1.0e8
  kn_ks: 1
  friction: 0.13360082132487072
provenance:
  source: "reference study of DEM cutting of Vosges sandstone (doctoral study, PFC 4.0): calibrated synthetic Vosges sandstone micro-properties, shared/reference/micro_properties.csv, brief section 2"
  model: "3D (spheres)"
  not_from_study: "density (brief default 2650 kg/m3), negative_draw rule, bond_gap_tolerance, local damping (PFC default 0.7), cutter_contact"
  warning: "PFC 4.0 values: the same numbers in rockcut need not give the same macro response"
