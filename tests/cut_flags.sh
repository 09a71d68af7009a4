#!/usr/bin/env bash
# The cut command's flags for the mud options reach the job by the names the README and
# docs/cutting-experiments.md give (`--cutter-mud`, `--confinement-loads`), are recorded
# with the result, and a value it does not know is refused with the key's name.
# Usage: cut_flags.sh ROCKCUT_EXE.
set -euo pipefail
exe=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$exe" cut --quiet --dim 2d --material vosges-2d --fidelity test --doc-mm 1 --confinement-mpa 10 \
  --cut-length-mm 2 --cutter-mud pile --confinement-loads permeable-pile --out "$work/cut" \
  --format json > cut.json
python3 - cut.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["cutter_mud"] == "pile", r["cutter_mud"]
assert r["confinement_loads"] == "permeable-pile", r["confinement_loads"]
assert r["e_mpa"] > 0, r["e_mpa"]
PY
if "$exe" cut --quiet --dim 2d --fidelity test --confinement-loads everywhere --format json \
  > bad.json 2> bad.err; then
  echo "an unknown confinement_loads was accepted"; exit 1
fi
grep -q confinement_loads bad.err || { echo "the error does not name the key:"; cat bad.err; exit 1; }
echo ok
