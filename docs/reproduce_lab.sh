#!/usr/bin/env bash
# Reproduces every number in docs/lab.md (writes docs/data/*.json). About 30 minutes
# on a 2-core machine; specimens are cached, so a second run is faster.
set -euo pipefail
cd "$(dirname "$0")/.."
rc=${ROCKCUT:-./build/rockcut}
out=docs/data
mkdir -p "$out"
q="--format json --quiet --no-files"

# 1. The study's PFC micro-properties through our lab (2D and 3D; UCS and 20 MPa).
for d in 2d 3d; do
  $rc lab ucs --material pfc-vosges-$d $q > $out/pfc-$d-ucs.json
  $rc lab triaxial --sigma3 20 --material pfc-vosges-$d $q > $out/pfc-$d-s3-20.json
done

# 2. Convergence of the default lab protocol (calibrated 3D card): rate and size.
$rc lab ucs --material vosges-3d $q > $out/conv-3d-6mm-rate20.json
$rc lab ucs --material vosges-3d --strain-rate 10 $q > $out/conv-3d-6mm-rate10.json
$rc lab ucs --material vosges-3d --size-mm 8 $q > $out/conv-3d-8mm-rate20.json
$rc lab ucs --material vosges-3d --seed 2 $q > $out/conv-3d-6mm-seed2.json
$rc lab ucs --material vosges-3d --seed 3 $q > $out/conv-3d-6mm-seed3.json
$rc lab ucs --material vosges-2d $q > $out/conv-2d-15mm-rate20.json
$rc lab ucs --material vosges-2d --strain-rate 10 $q > $out/conv-2d-15mm-rate10.json
$rc lab ucs --material vosges-2d --reference-size $q > $out/conv-2d-30mm-rate20.json

# 3. Envelopes of the calibrated cards against the lab (0-70 MPa).
$rc lab envelope --material vosges-3d --sigma3-list 0,5,10,20,30,40,50,70 $q > $out/envelope-3d.json
$rc lab envelope --material vosges-2d --sigma3-list 0,5,10,20,30,40,50,70 $q > $out/envelope-2d.json
