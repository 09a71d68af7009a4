# Statistical lab case of the nightly regression, 3D: UCS of the 6 mm cube, 8 specimens.
study: nightly-lab-ensembles-3d
kind: lab
replicates: 8
points:
  - {dim: 3d, test: ucs, size_mm: 6}
