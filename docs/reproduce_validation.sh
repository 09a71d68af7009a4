#!/usr/bin/env bash
# Reproduces docs/validation.md: protocol 1 (brief section 7.1) in 3D and 2D, the tables
# (docs/data/validation-*.csv) and the plots (docs/validation/*.png) next to the study's
# shared/reference/sharp_circular_sr0_br15.csv: three seeds a point, and in 3D up to 12 where
# the scatter asks (the study's replicates: {min, max, precision_pct}). On the 2-core
# development machine: about 10 min for 3D (quick profile, 60 cuts) and 13 min for 2D (standard).
# ROCKCUT_NO_RUN=1: tables and plots from the databases already there.
set -euo pipefail
cd "$(dirname "$0")/.."
rc=${ROCKCUT:-./build/rockcut}
ref=${ROCKCUT_REFERENCE:-../shared/reference/sharp_circular_sr0_br15.csv}
mkdir -p docs/data docs/validation
cols=confinement_mpa,doc_mm,ac_mm2,e_mpa,s_mpa,m,ft_mean_n,ft_std_n,fn_mean_n,fn_std_n,cracks_tension,cracks_shear,window_found,particles,total_steps,wall_s

for d in 3d 2d; do
  # A fresh database: one kept from older physics would add its rows (other job ids) too.
  if [ -z "${ROCKCUT_NO_RUN:-}" ]; then
    rm -rf results/validation-protocol-1-$d results/validation-protocol-1-$d.db*
    $rc run studies/validation-protocol-1-$d.yaml --quiet
  fi
  $rc query results/validation-protocol-1-$d.db --columns $cols,seed \
    --format csv > docs/data/validation-$d.csv
done

# Model against reference, per point: n, mean, 95 % interval, ratio (and its plots).
$rc compare results/validation-protocol-1-3d.db --reference "$ref" --precision-pct 20 \
  --out docs/validation/compare-3d-quick
$rc compare results/validation-protocol-1-2d.db --reference "$ref" --skip cutter \
  --out docs/validation/compare-2d-standard
$rc summary results/validation-protocol-1-2d.db --x confinement_mpa --by doc_mm
# The 3D standard profile (18 cuts, ~40 min here): ROCKCUT_STANDARD=1.
if [ -n "${ROCKCUT_STANDARD:-}" ]; then
  if [ -z "${ROCKCUT_NO_RUN:-}" ]; then
    rm -rf results/validation-protocol-1-3d-standard results/validation-protocol-1-3d-standard.db*
    $rc run studies/validation-protocol-1-3d-standard.yaml --quiet
  fi
  $rc query results/validation-protocol-1-3d-standard.db --columns $cols,seed \
    --format csv > docs/data/validation-3d-standard.csv
  $rc compare results/validation-protocol-1-3d-standard.db --reference "$ref" \
    --out docs/validation/compare-3d-standard
  python3 docs/experiments/along_cut.py results/validation-protocol-1-3d-standard.db
fi
# A 2D snapshot at the end of a cut: the crushed ribbon under pressure.
$rc cut --dim 2d --doc-mm 0.5 --confinement-mpa 20 --fidelity standard --seed 1 --snapshots \
  --out results/validation-snapshot-2d --quiet --format json > /dev/null
python3 docs/validation/snapshot2d.py results/validation-snapshot-2d/snapshots \
  docs/validation/snapshot-2d-p20-doc0.5.png "2D standard profile, p_m = 20 MPa, DOC 0.5 mm, seed 1, end of the cut"
echo "tables: docs/data/validation-{3d,2d}.csv; plots: docs/validation/compare-{3d-quick,2d-standard}/"
echo "snapshots (ParaView): results/validation-protocol-1-{3d,2d}/<job_id>/snapshots/"
