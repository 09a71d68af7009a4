#!/usr/bin/env bash
# The early stop replayed offline is the early stop the cut made: `rockcut replay-stop` on
# a whole cut's signals stops at the sample, with the mean forces, at which the same cut
# run with the target stopped by itself; its "whole" answer is the whole cut's (issue 22).
# Usage: replay_stop.sh ROCKCUT_EXE
set -euo pipefail
exe=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
common=(--quiet --dim 2d --material vosges-2d --fidelity test --doc-mm 1 --confinement-mpa 10
  --block-length-mm 40 --cut-length-mm 25 --threads 2 --format json)
"$exe" cut "${common[@]}" --precision-pct 0 --out "$work/whole" > whole.json
"$exe" cut "${common[@]}" --precision-pct 30 --min-steady-mm 2 --no-files > stopped.json
engagement=$(python3 -c 'import json; print(repr(json.load(open("whole.json"))["engagement_mm"]))')
"$exe" replay-stop "$work/whole/pass1_signals.csv" --dim 2d --engagement-mm "$engagement" \
  --precision-pct 30 --min-steady-mm 2 --format json > replay.json
python3 - <<'PY'
import json
whole, stopped, replay = (json.load(open(f)) for f in ("whole.json", "stopped.json", "replay.json"))
assert whole["stopped_by"] == "end of block", whole["stopped_by"]
assert stopped["stopped_by"] == "precision", stopped.get("stop_note")
t = replay["targets"][0]
assert t["stopped_by"] == "precision", t
def close(a, b, rel=1e-9):
    assert abs(a - b) <= rel * max(1.0, abs(a), abs(b)), (a, b)
close(t["cut_to_mm"], stopped["cut_to_mm"])
close(t["ft_mean_n"], stopped["ft_mean_n"])
close(t["fn_mean_n"], stopped["fn_mean_n"])
close(t["e_ci95_pct"], stopped["e_ci95_pct"])
close(replay["whole"]["ft_mean_n"], whole["ft_mean_n"])
close(replay["whole"]["e_ci95_pct"], whole["e_ci95_pct"])
assert t["steps_saved_pct"] > 0, t
print("replay stops at", t["cut_to_mm"], "mm like the cut; saved", round(t["steps_saved_pct"]), "% of the steps")
PY
