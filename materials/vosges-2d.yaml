# rockcut material card (engineering units: mm, GPa, MPa; see core/rock/material.h)
name: vosges-2d
dim: 2
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3
  contact_modulus_gpa: 7.591197487595014
  kn_ks: 3
  friction: 20
cement:
  radius_multiplier: 1
  modulus_gpa: 7.591197487595014
  kn_ks: 3
  tensile_strength_mpa: {mean: 62.97343353310272, std: 44.081403473171905}
  shear_strength_mpa: {mean: 62.97343353310272, std: 44.081403473171905}
  negative_draw: resample
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.001
damping:
  local: 0.7
cutter_contact:
  normal_stiffness_n_per_m: 2.0e11
  kn_ks: 1
  friction: 0.4
  pile_edge_mm: 6.869290335620836
provenance:
  achieved: "UCS 68.16 MPa, E 8.678 GPa, sigma1 147.97 MPa; brittle unconfined, ductile confined"
  calibrated_by: "rockcut calibrate --target lab-vosges --dim 2d (rockcut 0.1.0, commit c3f6ac628325)"
  cutter_friction: "0.4, not fitted: no friction in [0, 1] brings the 2D cut to the reference cuts of rockcut calibrate --target cutting-vosges-2d (E at 0.55 of it at 1.0, M falling), docs/cutting-experiments.md E25"
  iterations: "4"
  lab_protocol: "specimen 15 mm, seed 1, strain rate 20 /s"
  multipliers: "moduli x1.16788, strengths x1.25947, shear x1.00000"
  optimiser: "NLopt LN_SBPLX (Subplex) on ln a, ln b, ln c, after a proportional scaling step"
  pile_edge_achieved: "10 MPa / 1 mm: E 183.0 +- 18.9 MPa (ref 205), M 1.852 +- 0.279 (ref 1.52); 30 MPa / 1 mm: E 399.9 +- 21.7 MPa (ref 387), M 1.822 +- 0.107 (ref 1.61) (mean +- sd over seeds 1,2,3)"
  pile_edge_calibrated_by: "rockcut calibrate --target cutting-vosges-2d-pile-edge --start vosges-2d (rockcut 0.1.0, commit bf6f4b5b019c)"
  pile_edge_protocol: "fidelity standard, seeds 1,2,3, sharp polyline2d cutter, back rake 15, side rake 0, mud loads permeable-pile-centres, mud on the cutter none; 5 evaluations; Brent's minimisation (Boost.Math brent_find_minima, 7 bits) on the pile's edge in [0.25, 8] mm, the friction held at the card's 0.4"
  pile_edge_target: "cutting-vosges-2d-pile-edge: sharp_circular_sr0_br15.csv rows conf 10 and 30 MPa at DOC 1 mm (E 205 / 387 MPa, M 1.52 / 1.61)"
  start_card: "pfc-vosges-2d"
  target: "lab-vosges: UCS 71 MPa, E 8.668 GPa, sigma1 148 MPa at sigma3 20 MPa"
  within_tolerance: "yes"
