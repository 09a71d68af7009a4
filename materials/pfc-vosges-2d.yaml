# rockcut material card: engineering units (mm, GPa, MPa); loaded by core/material.cpp.
name: pfc-vosges-2d
dim: 2
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3              # R_max / R_min, uniform radius distribution
  contact_modulus_gpa: 6.5     # Ec, PFC 4.0 definition
  kn_ks: 3
  friction: 20
cement:
  radius_multiplier: 1
  modulus_gpa: 6.5             # Eb, PFC 4.0 definition
  kn_ks: 3
  tensile_strength_mpa: {mean: 50, std: 35}
  shear_strength_mpa: {mean: 50, std: 35}
  negative_draw: resample      # the study is silent on negative draws
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.001
damping:
  local: 0.7
cutter_contact:                # not given by the study: sets the face friction angle
  normal_stiffness_n_per_m: 2.0e11  # per metre of thickness: ~10x a grain (2 t Ec)
  kn_ks: 1
  friction: 0.4
provenance:
  source: "reference study of DEM cutting of Vosges sandstone (doctoral study, PFC 4.0): calibrated synthetic Vosges sandstone micro-properties, shared/reference/micro_properties.csv, brief section 2"
  model: "2D (disks, plane strain, thickness 1 m)"
  not_from_study: "density (brief default 2650 kg/m3), negative_draw rule, bond_gap_tolerance, local damping (PFC default 0.7), cutter_contact"
  warning: "PFC 4.0 values: the same numbers in rockcut need not give the same macro response"
