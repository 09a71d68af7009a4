# Brief section 7, protocol 4: grooves. Full overlap (the same path at 1 then 2 mm) and
# partial overlap of a second 1 mm (and 2 mm) pass: 0/25/50/75 % of the groove width.
study: protocol-4-grooves
kind: cut
reference: brief section 7.4
defaults:
  dim: 3d
  material: vosges-3d
  fidelity: thesis
  cutter: circular
  edge: sharp
  back_rake_deg: 15
  side_rake_deg: 0
  velocity_m_s: 1
factors:
  confinement_mpa: [0, 10, 20, 30, 40]
  passes:
    - [{doc_mm: 1}, {doc_mm: 2}]
    - [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 0}]
    - [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 25}]
    - [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 50}]
    - [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 75}]
    - [{doc_mm: 2}, {doc_mm: 2, overlap_pct: 50}]
