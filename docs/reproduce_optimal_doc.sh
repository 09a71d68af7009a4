#!/usr/bin/env bash
# Reproduces the shipped analysis of docs/summaries.md: the optimal-DOC refinement study
# (brief section 7.2, 48 3D cuts at the quick profile) and the 3D card's virtual
# triaxial series, merged into one database, then the optimal DOC per pressure, the
# E_opt model and the envelope beside the laboratory. On the 2-core development
# machine: about 35 min for the cuts and 12 min for the lab series.
# ROCKCUT_NO_RUN=1: summaries only, from the databases already there.
set -euo pipefail
cd "$(dirname "$0")/.."
rc=${ROCKCUT:-./build/rockcut}
db=results/optimal-doc-analysis.db
plots=docs/optimal-doc
if [ -z "${ROCKCUT_NO_RUN:-}" ]; then
  $rc run studies/protocol-2-optimal-doc-refinement.yaml --set fidelity=quick --db results/optimal-doc-quick.db --quiet
  $rc run studies/lab-envelope-3d.yaml --quiet
fi
rm -f $db $db-wal $db-shm
$rc merge results/optimal-doc-quick.db results/lab-envelope-3d.db --into $db > /dev/null
mkdir -p docs/data $plots
$rc summary $db --optimal-doc --plots $plots --format csv > docs/data/optimal-doc-quick.csv
$rc summary $db --eopt-model --plots $plots --format json > docs/data/eopt-model-quick.json
$rc summary $db --envelope --plots $plots --format json > docs/data/envelope-3d.json
$rc summary $db --x doc_mm --by confinement_mpa --plots $plots/facets --format csv > docs/data/e-vs-doc-quick.csv
echo "tables: docs/data/{optimal-doc-quick.csv,eopt-model-quick.json,envelope-3d.json,e-vs-doc-quick.csv}; plots: $plots/"
