# rockcut material card: engineering units (mm, GPa, MPa); loaded by core/material.cpp.
# docs/cutting-experiments.md, E15: pfc-vosges-3d with negative tensile draws clamped to zero,
# the shipped cutter friction, and the proportional step of
#   rockcut calibrate --target lab-vosges --dim 3d --start studies/experiments/cards/pfc-vosges-3d-clamp.yaml
# (its evaluation 2, 2026-12-21: moduli x1.9380, strengths x2.2136 -> UCS 68.7 MPa, E 8.67 GPa,
# sigma1(20) 163.4 MPa on the 10 mm cube; targets 71 / 8.668 / 148). The Subplex stage was
# stopped there: sigma1(20) is 10 % high, UCS 3 % low.
name: x3d-clamp-calibrated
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
  tensile_strength_mpa: {mean: 55.34, std: 154.952}
  shear_strength_mpa: {mean: 287.768, std: 132.816}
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
