#!/usr/bin/env bash
# Reproduces docs/validation.md: protocol 1 (brief section 7.1) in 3D and 2D, the tables
# (docs/data/validation-*.csv) and the plots (docs/validation/*.png) next to the study's
# shared/reference/sharp_circular_sr0_br15.csv. On the 2-core development machine:
# about 1 min for 3D (quick profile) and 3.5 min for 2D (standard profile).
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
    $rc run studies/validation-protocol-1-$d.yaml --snapshots --quiet
  fi
  $rc query results/validation-protocol-1-$d.db --columns $cols \
    --format csv > docs/data/validation-$d.csv
done

# The reference's E against pressure at the two depths, beside ours (gnuplot).
awk -F, 'NR > 1 && $2 == 0 && ($4 == 0.5 || $4 == 1.5) {print $4, ($1 == 0.1 ? 0 : $1), $15, $11 / $12}' \
  "$ref" | sort -n -k1 -k2 > docs/validation/reference.dat
for d in 3d 2d; do
  awk -F, 'NR > 1 {print $2, $1, $4, $8 / $7}' docs/data/validation-$d.csv | sort -n -k1 -k2 \
    > docs/validation/rockcut-$d.dat
done
for what in e cv; do
  col=$([ $what = e ] && echo 3 || echo 4)
  ylabel=$([ $what = e ] && echo "specific energy E (MPa)" || echo "relative std of Ft (-)")
  gnuplot <<EOF
set terminal pngcairo size 1000,700 noenhanced
set output "docs/validation/protocol1-$what.png"
set title "Protocol 1 (sharp cutters, back rake 15 deg): $ylabel against mud pressure"
set xlabel "mud pressure p_m (MPa)"
set ylabel "$ylabel"
set grid
set key top left
plot for [dd in "0.5 1.5"] "docs/validation/reference.dat" using 2:(\$1 == dd ? \$$col : 1/0) with linespoints lw 2 pt 7 title "reference (PFC 3D), DOC ".dd." mm", \
     for [dd in "0.5 1.5"] "docs/validation/rockcut-3d.dat" using 2:(\$1 == dd ? \$$col : 1/0) with linespoints lw 2 pt 5 title "rockcut 3D quick, DOC ".dd." mm", \
     for [dd in "0.5 1.5"] "docs/validation/rockcut-2d.dat" using 2:(\$1 == dd ? \$$col : 1/0) with linespoints lw 2 dt 2 pt 9 title "rockcut 2D standard, DOC ".dd." mm"
EOF
done
# 2D snapshots at the end of the cut: chips at 0 MPa, the crushed ribbon under pressure.
for p in 0 20 40; do
  for doc in 0.5 1.5; do
    id=$($rc query results/validation-protocol-1-2d.db --where confinement_mpa=$p --where doc_mm=$doc \
      --columns job_id --format csv | tail -1)
    python3 docs/validation/snapshot2d.py results/validation-protocol-1-2d/$id/snapshots \
      docs/validation/snapshot-2d-p$p-doc$doc.png "2D standard profile, p_m = $p MPa, DOC $doc mm, end of the cut (job $id)"
  done
done
echo "tables: docs/data/validation-{3d,2d}.csv; plots: docs/validation/protocol1-{e,cv}.png"
echo "snapshots (ParaView): results/validation-protocol-1-{3d,2d}/<job_id>/snapshots/"
