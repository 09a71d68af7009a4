# The fast subset of the nightly regression that .ci/run runs (under a minute): tiny
# test-profile cuts in 2D and 3D and a small lab test.
#   rockcut regress studies/nightly-ci.yaml --baseline tests/baselines/nightly-ci.json
study: nightly-ci
kind: suite
studies: [nightly/ci-cuts.yaml, nightly/ci-lab.yaml]
