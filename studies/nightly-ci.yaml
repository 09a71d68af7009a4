# The fast regression that .ci/run runs (a few minutes on 2 cores): deterministic short
# horizons (exact on the portable build) and small replicate ensembles (statistical).
#   rockcut regress studies/nightly-ci.yaml --baseline tests/baselines/nightly-ci.json
study: nightly-ci
kind: suite
studies: [nightly/ci-short.yaml, nightly/ci-short-lab.yaml, nightly/ci-ensembles.yaml, nightly/ci-cut-ensembles.yaml]
