# rockcut material card (engineering units: mm, GPa, MPa; see core/rock/material.h)
name: x3d-gap0.02
dim: 3
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3
  contact_modulus_gpa: 3.4622335284255557
  kn_ks: 3
  friction: 4
cement:
  radius_multiplier: 1
  modulus_gpa: 13.848934113702223
  kn_ks: 4
  tensile_strength_mpa: {mean: 16.739261165902346, std: 46.86993126452657}
  shear_strength_mpa: {mean: 87.04415806269221, std: 40.174226798165634}
  negative_draw: resample
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.02
damping:
  local: 0.7
cutter_contact:
  normal_stiffness_n_per_m: 1.0e8
  kn_ks: 1
  friction: 0.13360082132487072
provenance:
  achieved: "UCS 71.14 MPa, E 8.673 GPa, sigma1 143.72 MPa; brittle unconfined, ductile confined"
  calibrated_by: "rockcut calibrate --target lab-vosges --dim 3d (rockcut 0.1.0, commit fb016fbd324e-dirty)"
  iterations: "2"
  lab_protocol: "specimen 10 mm, seed 1, strain rate 20 /s"
  multipliers: "moduli x0.86556, strengths x0.66957, shear x1.00000"
  optimiser: "NLopt LN_SBPLX (Subplex) on ln a, ln b, ln c, after a proportional scaling step"
  start_card: "studies/experiments/cards/pfc-vosges-3d-gap0.02.yaml"
  target: "lab-vosges: UCS 71 MPa, E 8.668 GPa, sigma1 148 MPa at sigma3 20 MPa"
  within_tolerance: "yes"
