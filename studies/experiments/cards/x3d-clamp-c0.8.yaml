# rockcut material card: engineering units (mm, GPa, MPa).
# docs/cutting-experiments.md, E16: x3d-clamp-calibrated with the strengths x1.03 and the
# shear/tensile ratio x0.8 (a probe of the ratio that sets sigma1(20) against the UCS).
name: x3d-clamp-c0.8
dim: 3
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3              # R_max / R_min, uniform radius distribution
  contact_modulus_gpa: 7.752  # Ec x1.938
  kn_ks: 3
  friction: 4
cement:
  radius_multiplier: 1
  modulus_gpa: 31.008  # Eb x1.938
  kn_ks: 4
  tensile_strength_mpa: {mean: 57.0002, std: 159.6006}
  shear_strength_mpa: {mean: 237.1208, std: 109.4404}
  negative_draw: clamp         # E15: negative draws left without tensile strength
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.001
damping:
  local: 0.7
cutter_contact:                # not given by the study: sets the face friction angle
  normal_stiffness_n_per_m: 1.0e8
  kn_ks: 1
  friction: 0.13360082132487072  # the shipped card's (E15 pairs with its cuts)
provenance:
  source: "reference study of DEM cutting of Vosges sandstone (doctoral study, PFC 4.0): calibrated synthetic Vosges sandstone micro-properties, shared/reference/micro_properties.csv, brief section 2"
  model: "3D (spheres)"
  not_from_study: "density (brief default 2650 kg/m3), negative_draw rule, bond_gap_tolerance, local damping (PFC default 0.7), cutter_contact"
  warning: "PFC 4.0 values: the same numbers in rockcut need not give the same macro response"
