# rockcut material card (engineering units: mm, GPa, MPa; see core/material.h)
name: x3d-clamp-pile
dim: 3
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3
  contact_modulus_gpa: 7.752
  kn_ks: 3
  friction: 4
cement:
  radius_multiplier: 1
  modulus_gpa: 31.008
  kn_ks: 4
  tensile_strength_mpa: {mean: 55.34, std: 154.952}
  shear_strength_mpa: {mean: 287.768, std: 132.816}
  negative_draw: clamp
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.001
damping:
  local: 0.7
cutter_contact:
  normal_stiffness_n_per_m: 1.0e8
  kn_ks: 1
  friction: 0.18175066200126203
provenance:
  cutter_achieved: "10 MPa / 1 mm: E 231.5 +- 47.6 MPa (ref 205), M 1.431 +- 0.437 (ref 1.52); 30 MPa / 1 mm: E 404.5 +- 35.4 MPa (ref 387), M 1.531 +- 0.089 (ref 1.61) (mean +- sd over seeds 1,2,3)"
  cutter_calibrated_by: "rockcut calibrate --target studies/experiments/targets/cutting-vosges-pile.yaml --start studies/experiments/cards/x3d-clamp-calibrated.yaml (rockcut 0.1.0, commit cacc3cda07d8)"
  cutter_protocol: "fidelity quick, seeds 1,2,3, sharp circular cutter, back rake 15, side rake 0, mud on the cutter pile; 8 evaluations; Brent's minimisation (Boost.Math brent_find_minima, 7 bits) on the friction"
  cutter_target: "cutting-vosges-pile: sharp_circular_sr0_br15.csv rows conf 10 and 30 MPa at DOC 1 mm (E 205 / 387 MPa, M 1.52 / 1.61)"
  model: "3D (spheres)"
  not_from_study: "density (brief default 2650 kg/m3), negative_draw rule, bond_gap_tolerance, local damping (PFC default 0.7), cutter_contact"
  source: "reference study of DEM cutting of Vosges sandstone (doctoral study, PFC 4.0): calibrated synthetic Vosges sandstone micro-properties, shared/reference/micro_properties.csv, brief section 2"
  warning: "PFC 4.0 values: the same numbers in rockcut need not give the same macro response"
