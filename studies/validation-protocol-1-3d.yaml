# docs/validation.md: protocol 1 (brief section 7.1) at the points the validation compares
# with shared/reference/sharp_circular_sr0_br15.csv.
study: validation-protocol-1-3d
kind: cut
reference: brief section 7.1; shared/reference/sharp_circular_sr0_br15.csv
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: quick  # the finest 3D profile this 2-core machine runs in minutes per job
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
factors:
  confinement_mpa: [0, 20, 40]
  doc_mm: [0.5, 1.5]
# Specimens chosen from the measured scatter: three a point first, then more where E or M is
# wider than +-20 % of its mean (95 %), up to 12 (a quick cut at 0 MPa scatters by +-50-150 %
# at three seeds; docs/summaries.md, "How many replicates"). Every validation number is a mean
# with its 95 % interval (rockcut compare ... --reference ../shared/reference/sharp_circular_sr0_br15.csv).
replicates: {min: 3, max: 12, precision_pct: 20}
