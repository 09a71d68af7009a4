# Two passes on one 2D block: the same path at 1 mm, then at 2 mm (brief section 5).
dim: 2d
material: vosges-2d
cutter: circular   # 2D jobs use the polyline cutter
doc_mm: 1
confinement_mpa: 0
fidelity: quick
passes:
  - {doc_mm: 1}
  - {doc_mm: 2}
