# rockcut material card (engineering units: mm, GPa, MPa; see core/material.h)
name: vosges-3d
dim: 3
grain:
  density_kg_m3: 2650
  radius_min_mm: 0.1
  radius_ratio: 3
  contact_modulus_gpa: 5.509963101525894
  kn_ks: 3
  friction: 4
cement:
  radius_multiplier: 1
  modulus_gpa: 22.039852406103577
  kn_ks: 4
  tensile_strength_mpa: {mean: 35.45492374510765, std: 99.2737864863014}
  shear_strength_mpa: {mean: 184.36560347455975, std: 85.09181698825835}
  negative_draw: resample
packing:
  porosity: 0.2
  bond_gap_tolerance_mm: 0.001
damping:
  local: 0.7
cutter_contact:
  normal_stiffness_n_per_m: 1.0e8
  kn_ks: 1
  friction: 0.4
provenance:
  achieved: "UCS 71.23 MPa, E 8.656 GPa, sigma1 149.72 MPa; brittle unconfined, ductile confined"
  calibrated_by: "rockcut calibrate --target lab-vosges --dim 3d (rockcut 0.1.0, commit cb354f3b4cd6-dirty)"
  iterations: "2"
  lab_protocol: "specimen 6 mm, seed 1, strain rate 20 /s"
  multipliers: "moduli x1.37749, strengths x1.41820, shear x1.00000"
  optimiser: "NLopt LN_SBPLX (Subplex) on ln a, ln b, ln c, after a proportional scaling step"
  start_card: "pfc-vosges-3d"
  target: "lab-vosges: UCS 71 MPa, E 8.668 GPa, sigma1 148 MPa at sigma3 20 MPa"
  within_tolerance: "yes"
