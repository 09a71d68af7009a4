# Statistical lab cases of the nightly regression, 2D: UCS and a 20 MPa triaxial test on
# the default 15 mm square, 16 specimens each (seeds 1-16, shared by the two tests).
study: nightly-lab-ensembles-2d
kind: lab
replicates: 16
points:
  - {dim: 2d, test: ucs}
  - {dim: 2d, test: triaxial, sigma3_mpa: 20}
