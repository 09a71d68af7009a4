# The nightly regression: cases that together touch every physics path (2D and 3D, each
# cutter shape, chamfer and wear flat, confinement on and off, a multi-pass groove, lab
# UCS and triaxial), about 15 minutes on a 2-core machine.
#   rockcut regress studies/nightly.yaml --baseline tests/baselines/nightly.json
study: nightly
kind: suite
studies: [nightly/cuts.yaml, nightly/lab.yaml]
