#!/usr/bin/env bash
# The installed tree works on its own (issue 23): `cmake --install` into a temporary
# prefix, then a tiny study run from another directory finds its card and study in
# PREFIX/share/rockcut and writes its results under the current directory, not into the
# source tree the binary was built from. Usage: install_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
exe=$prefix/bin/rockcut
share=$prefix/share/rockcut
for f in materials/vosges-2d.yaml materials/vosges-3d.yaml materials/targets studies/quickstart.yaml schemas/study.schema.json; do
  [[ -e $share/$f ]] || { echo "not installed: share/rockcut/$f"; exit 1; }
done
mkdir -p "$work/elsewhere"
cd "$work/elsewhere"
rm -f "$source/results/tiny.db"
cat > tiny.yaml <<'YAML'
study: tiny
kind: cut
defaults: {dim: 2d, material: vosges-2d, fidelity: test, back_rake_deg: 15, cut_length_mm: 2, seed: 1}
factors:
  doc_mm: [0.5, 1.0]
YAML
"$exe" run tiny.yaml --quiet >/dev/null 2>&1 || "$exe" run tiny.yaml
[[ -f results/tiny.db ]] || { echo "no results/tiny.db under the current directory"; exit 1; }
done_jobs=$("$exe" status results/tiny.db --format json | python3 -c 'import json,sys; print(json.load(sys.stdin)[0]["done"])')
[[ $done_jobs == 2 ]] || { echo "tiny study: $done_jobs of 2 jobs done"; exit 1; }
# The shipped study, from the installed tree, into a database named on the command line.
"$exe" plan "$share/studies/quickstart.yaml" --format json >/dev/null
# A card that exists only in the source tree's materials/ is not found by the installed binary
# once ROCKCUT_DATA_DIR points elsewhere: the data folder really is the one named.
mkdir -p "$work/data/materials"
if ROCKCUT_DATA_DIR=$work/data "$exe" cut --dim 2d --material vosges-2d --fidelity test --doc-mm 0.5 \
    --cut-length-mm 1 --format json >/dev/null 2>&1; then
  echo "ROCKCUT_DATA_DIR ignored: the card was found outside it"; exit 1
fi
[[ ! -e $source/results/tiny.db ]] || { echo "the installed binary wrote into the source tree's results/"; exit 1; }
[[ -d results/specimens ]] || { echo "the specimen cache is not under the current directory's results/"; exit 1; }
echo "install tree: ok ($prefix)"
