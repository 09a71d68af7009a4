# The nightly regression (about 20 minutes on 2 cores): every physics path over short
# horizons, run once and compared bit for bit on the portable build, and replicate
# ensembles of lab tests and cuts judged statistically (docs/regression.md).
#   rockcut regress studies/nightly.yaml --baseline tests/baselines/nightly.json
study: nightly
kind: suite
studies: [nightly/short-cuts.yaml, nightly/short-lab.yaml, nightly/lab-ensembles-2d.yaml,
          nightly/lab-ensembles-3d.yaml, nightly/cut-ensembles.yaml]
