#!/usr/bin/env bash
# Every file `rockcut cut --snapshots` writes is read back by VTK's own XML reader (what
# ParaView uses; Debian's python3-vtk9), with the counts the cut reports: one point per
# ball, one line per crack, a cutter mesh with its per-face forces (issue 23).
# Usage: snapshots_vtk.sh ROCKCUT_EXE. Exit 77 (skipped) without Python's vtk.
set -euo pipefail
exe=$1
python=""
for p in /usr/bin/python3 python3; do
  if "$p" -c 'import vtkmodules.vtkIOXML' 2>/dev/null; then python=$p; break; fi
done
[[ -n $python ]] || { echo "Python's vtk module is not installed: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
for dim in 2d 3d; do
  "$exe" cut --quiet --dim "$dim" --material "vosges-$dim" --fidelity test --doc-mm 1 --confinement-mpa 10 \
    --cut-length-mm 2 --snapshots --out "$work/$dim" --format json > "$dim.json"
  "$python" - "$dim.json" "$work/$dim/snapshots" <<'PY'
import json, os, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
r = json.load(open(sys.argv[1]))
folder = sys.argv[2]
files = sorted(os.listdir(folder))
assert files == ['cracks_pass1.vtp', 'cutter_pass1.vtp', 'particles_pass1.vtp'], files
def read(name):
    rd = vtkXMLPolyDataReader(); rd.SetFileName(os.path.join(folder, name)); rd.Update()
    assert rd.GetErrorCode() == 0, name
    return rd.GetOutput()
p = read('particles_pass1.vtp')
assert p.GetNumberOfPoints() == r['particles'] == p.GetNumberOfVerts(), (p.GetNumberOfPoints(), r['particles'])
for a in ('radius', 'velocity', 'speed', 'zone', 'damage', 'id'):
    arr = p.GetPointData().GetArray(a)
    assert arr is not None and arr.GetNumberOfTuples() == r['particles'], a
rmin, rmax = p.GetPointData().GetArray('radius').GetRange()
assert 0 < rmin <= rmax < 0.01, (rmin, rmax)
c = read('cracks_pass1.vtp')
cracks = r['cracks_tension'] + r['cracks_shear'] + r['cracks_confinement']
assert c.GetNumberOfLines() == cracks, (c.GetNumberOfLines(), cracks)
assert c.GetCellData().GetArray('mode').GetNumberOfTuples() == cracks
m = read('cutter_pass1.vtp')
assert m.GetNumberOfPoints() > 0 and m.GetNumberOfCells() > 0
assert m.GetCellData().GetArray('force').GetNumberOfTuples() == m.GetNumberOfCells()
names = m.GetFieldData().GetAbstractArray('face_names')
assert names is not None and names.GetNumberOfValues() >= 1
print(f"{folder}: {p.GetNumberOfPoints()} balls, {cracks} cracks, cutter {m.GetNumberOfCells()} cells, "
      f"{names.GetNumberOfValues()} faces: read by VTK")
PY
done
