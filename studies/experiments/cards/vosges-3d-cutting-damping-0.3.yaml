# docs/cutting-experiments.md, E40: vosges-3d with the cutting phase's local damping at 0.3 (the
# confinement's equilibrium and the lab keep 0.7), for the energy budget's sensitivity.
# rockcut material card (engineering units: mm, GPa, MPa; see core/rock/material.h)
name: vosges-3d-cutting-damping-0.3
dim: 3
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3
  contact_modulus_gpa: 4.800385920466177
  kn_ks: 3
  friction: 4
cement:
  radius_multiplier: 1
  modulus_gpa: 19.201543681864708
  kn_ks: 4
  tensile_strength_mpa: {mean: 28.140680752606396, std: 78.79390610729791}
  shear_strength_mpa: {mean: 146.33153991355327, std: 67.53763380625536}
  negative_draw: resample
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.001
damping:
  local: 0.7
  cutting: 0.3
cutter_contact:
  normal_stiffness_n_per_m: 1.0e8
  kn_ks: 1
  friction: 0.23504293231334267
  pile_edge_mm: 1.3315595090389251
provenance:
  achieved: "UCS 70.89 MPa, E 8.661 GPa, sigma1 147.42 MPa; brittle unconfined, ductile confined"
  calibrated_by: "rockcut calibrate --target lab-vosges --dim 3d (rockcut 0.1.0, commit ad297fd502f8-dirty)"
  cutter_achieved: "10 MPa / 1 mm: E 158.6 +- 12.1 MPa (ref 205), M 1.362 +- 0.080 (ref 1.52); 30 MPa / 1 mm: E 345.7 +- 46.4 MPa (ref 387), M 1.341 +- 0.230 (ref 1.61) (mean +- sd over seeds 1,2,3)"
  cutter_calibrated_by: "rockcut calibrate --target studies/experiments/targets/cutting-vosges-permeable-pile.yaml --start vosges-3d (rockcut 0.1.0, commit fdb5cd3b4421-dirty)"
  cutter_protocol: "fidelity quick, seeds 1,2,3, sharp circular cutter, back rake 15, side rake 0, mud loads permeable-pile, mud on the cutter none; 10 evaluations; Brent's minimisation (Boost.Math brent_find_minima, 7 bits) on the friction"
  cutter_target: "cutting-vosges-permeable-pile: sharp_circular_sr0_br15.csv rows conf 10 and 30 MPa at DOC 1 mm (E 205 / 387 MPa, M 1.52 / 1.61)"
  iterations: "2"
  lab_protocol: "specimen 10 mm, seed 1, strain rate 20 /s"
  multipliers: "moduli x1.20010, strengths x1.12563, shear x1.00000"
  optimiser: "NLopt LN_SBPLX (Subplex) on ln a, ln b, ln c, after a proportional scaling step"
  pile_edge_achieved: "10 MPa / 1 mm: E 180.7 +- 21.0 MPa (ref 205), M 1.581 +- 0.205 (ref 1.52); 30 MPa / 1 mm: E 384.2 +- 26.6 MPa (ref 387), M 1.623 +- 0.128 (ref 1.61) (mean +- sd over seeds 1,2,3)"
  pile_edge_calibrated_by: "rockcut calibrate --target cutting-vosges-pile-edge --start vosges-3d (rockcut 0.1.0, commit 9d399b6eec46-dirty)"
  pile_edge_protocol: "fidelity standard, seeds 1,2,3, sharp circular cutter, back rake 15, side rake 0, mud loads permeable-pile-centres, mud on the cutter none; 6 evaluations; Brent's minimisation (Boost.Math brent_find_minima, 7 bits) on the pile's edge"
  pile_edge_target: "cutting-vosges-pile-edge: sharp_circular_sr0_br15.csv rows conf 10 and 30 MPa at DOC 1 mm (E 205 / 387 MPa, M 1.52 / 1.61)"
  start_card: "pfc-vosges-3d"
  target: "lab-vosges: UCS 71 MPa, E 8.668 GPa, sigma1 148 MPa at sigma3 20 MPa"
  within_tolerance: "yes"
