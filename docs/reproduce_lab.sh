#!/usr/bin/env bash
# Reproduces the numbers in docs/lab.md (writes docs/data/*.json), most important
# first. Specimens are cached (results/specimens), so a second run is faster.
# On the 2-core development machine: about 20 min up to the 2D envelope, then about
# 30 min for the 3D envelope.
set -euo pipefail
cd "$(dirname "$0")/.."
rc=${ROCKCUT:-./build/rockcut}
out=docs/data
mkdir -p "$out"
q="--format json --quiet --no-files"

# 1. The calibrated cards at the lab defaults (the issue's checks), and thread independence.
$rc lab ucs --material vosges-3d --threads 2 $q > $out/cal-3d-ucs.json
$rc lab ucs --material vosges-3d --threads 1 $q > $out/cal-3d-ucs-1thread.json
$rc lab triaxial --sigma3 20 --material vosges-3d --threads 2 $q > $out/cal-3d-s3-20.json
$rc lab ucs --material vosges-2d $q > $out/cal-2d-ucs.json
$rc lab triaxial --sigma3 20 --material vosges-2d $q > $out/cal-2d-s3-20.json

# 2. Convergence of the default protocol: half the strain rate, a larger specimen at the
#    same platen speed (the default), other packings.
$rc lab ucs --material vosges-3d --strain-rate 10 $q > $out/conv-3d-rate10.json
$rc lab ucs --material vosges-3d --size-mm 13 $q > $out/conv-3d-13mm.json
for s in 1 2 3; do
  $rc lab ucs --material vosges-2d --seed $s $q > $out/conv-2d-15mm-seed$s.json
  $rc lab ucs --material vosges-2d --seed $s --strain-rate 10 $q > $out/conv-2d-15mm-rate10-seed$s.json
  $rc lab ucs --material vosges-2d --seed $s --size-mm 30 $q > $out/conv-2d-30mm-seed$s.json
done
$rc lab triaxial --sigma3 20 --material vosges-2d --size-mm 30 $q > $out/conv-2d-30mm-s3-20.json

# 3. The study's PFC micro-properties through our lab.
for d in 2d 3d; do
  $rc lab ucs --material pfc-vosges-$d $q > $out/pfc-$d-ucs.json
  $rc lab triaxial --sigma3 20 --material pfc-vosges-$d $q > $out/pfc-$d-s3-20.json
done

# 4. Envelopes of the calibrated cards, 0-70 MPa.
$rc lab envelope --material vosges-2d --sigma3-list 0,5,10,20,30,40,50,70 $q > $out/envelope-2d.json
$rc lab envelope --material vosges-3d --sigma3-list 0,5,10,20,30,40,50,70 $q > $out/envelope-3d.json
