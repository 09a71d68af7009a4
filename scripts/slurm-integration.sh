#!/usr/bin/env bash
# rockcut on a real Slurm cluster: brings up the single-node cluster of
# ../shared/tools/slurm-local.sh (Slurm 22.05, installed by it if missing; needs root),
# runs the Slurm tests of the suite (tests/test_slurm.cpp: submit --wait equals a local
# run; a dead array task shows as failed and --retry-failed reruns only it), then the
# issue's check: the quickstart study (72 jobs, ~7 min on 2 cores) submitted as a job
# array and merged, and its results queried. The cluster goes down again at the end
# (unless it was up before this script started).
#
#   scripts/slurm-integration.sh            # after: cmake --build build --target rockcut rockcut_tests
#
# Environment: ROCKCUT_BUILD_DIR (default build), SLURM_INTEGRATION_DIR (default /tmp/x:
# its q.db and quickstart-slurm/ are replaced), SLURM_INTEGRATION_SKIP_QUICKSTART=1
# (tests only). Skips (exit 0) when the slurm-local tool is not there.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
slurm_local=$here/../shared/tools/slurm-local.sh
if [[ ! -f $slurm_local ]]; then
    echo "slurm-integration: $slurm_local not found; skipped" >&2
    exit 0
fi
build=${ROCKCUT_BUILD_DIR:-$here/build}
rockcut=$build/rockcut
tests=$build/tests/rockcut_tests
for f in "$rockcut" "$tests"; do
    [[ -x $f ]] || { echo "slurm-integration: $f missing; build the rockcut and rockcut_tests targets" >&2; exit 1; }
done
work=${SLURM_INTEGRATION_DIR:-/tmp/x}

was_up=0
bash "$slurm_local" status >/dev/null 2>&1 && was_up=1
down() {
    if ((was_up == 0)); then
        bash "$slurm_local" down || echo "slurm-integration: 'slurm-local.sh down' failed" >&2
    fi
}
trap down EXIT
eval "$(bash "$slurm_local" up)"
echo "slurm-integration: cluster up, SLURM_CONF=$SLURM_CONF" >&2

t0=$SECONDS
"$tests" --gtest_filter='Slurm*'
echo "slurm-integration: Slurm tests passed in $((SECONDS - t0)) s" >&2

if [[ ${SLURM_INTEGRATION_SKIP_QUICKSTART:-0} == 1 ]]; then exit 0; fi
mkdir -p "$work"
rm -rf -- "$work/q.db" "$work/q.db-wal" "$work/q.db-shm" "$work/q.db.lock" "$work/quickstart-slurm"
t0=$SECONDS
"$rockcut" submit "$here/studies/quickstart.yaml" --slurm --db "$work/q.db" --wait --wait-timeout 1800
echo "slurm-integration: quickstart submitted, run and merged in $((SECONDS - t0)) s" >&2
"$rockcut" query "$work/q.db" --format json >"$work/q.json"
rows=$(grep -c '"job_id"' "$work/q.json" || true)
echo "slurm-integration: rockcut query $work/q.db --format json: $rows result rows (in $work/q.json)" >&2
expected=$("$rockcut" plan "$here/studies/quickstart.yaml" --format json | python3 -c 'import json,sys; print(json.load(sys.stdin)["count"])')
((rows == expected)) || { echo "slurm-integration: expected $expected result rows" >&2; exit 1; }
"$rockcut" status "$work/q.db"
