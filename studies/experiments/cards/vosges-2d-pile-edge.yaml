# docs/cutting-experiments.md E39: vosges-2d with a pile edge fitted on 10 and 30 MPa at DOC 1 mm (an experiment card, not shipped).
# rockcut material card (engineering units: mm, GPa, MPa; see core/material.h)
name: vosges-2d-pile-edge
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
  pile_edge_mm: 6.8693
provenance:
  cutter_friction: "0.4, not fitted: no friction in [0, 1] brings the 2D cut to the reference cuts of rockcut calibrate --target cutting-vosges-2d (E at 0.55 of it at 1.0, M falling), docs/cutting-experiments.md E25"
  achieved: "UCS 68.16 MPa, E 8.678 GPa, sigma1 147.97 MPa; brittle unconfined, ductile confined"
  calibrated_by: "rockcut calibrate --target lab-vosges --dim 2d (rockcut 0.1.0, commit c3f6ac628325)"
  iterations: "4"
  lab_protocol: "specimen 15 mm, seed 1, strain rate 20 /s"
  multipliers: "moduli x1.16788, strengths x1.25947, shear x1.00000"
  optimiser: "NLopt LN_SBPLX (Subplex) on ln a, ln b, ln c, after a proportional scaling step"
  start_card: "pfc-vosges-2d"
  target: "lab-vosges: UCS 71 MPa, E 8.668 GPa, sigma1 148 MPa at sigma3 20 MPa"
  within_tolerance: "yes"
  pile_edge_achieved: "10 MPa / 1 mm: E 183 MPa (ref 205), M 1.85 (ref 1.52); 30 MPa / 1 mm: E 400 MPa (ref 387), M 1.82 (ref 1.61) (means over seeds 1,2,3)"
  pile_edge_calibrated_by: "the best of the first 4 evaluations of rockcut calibrate --target materials/targets/cutting-vosges-2d-pile-edge.yaml --dim 2d --start vosges-2d --max-evaluations 8 (rockcut 0.1.0, commit a900c5e), stopped after 4 to keep the session's time; the search is deterministic, so --max-evaluations 4 gives the same 4 (docs/data/e39-pile-edge-2d-calibration-amd-2026-12-25.log)"
  pile_edge_protocol: "fidelity standard, seeds 1,2,3, sharp polyline2d cutter, back rake 15, mud loads permeable-pile-centres; Brent's minimisation on the pile's edge over [0.25, 8] mm"
