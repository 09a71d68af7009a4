#!/usr/bin/env python3
"""Draws a 2D cut snapshot (rockcut's VTK files) as a PNG with gnuplot, for reports:
disks coloured by damage (share of their bonds broken), the cutter's segments on top.

    snapshot2d.py SNAPSHOT_DIR OUT.png [TITLE]

SNAPSHOT_DIR holds particles_pass1.vtp and cutter_pass1.vtp (rockcut cut --snapshots,
rockcut run --snapshots). ParaView opens the same files with every field.
"""
import re
import subprocess
import sys
import tempfile


def arrays(path):
    text = open(path).read()
    out = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([A-Za-z_]+)"[^>]*format="ascii"[^>]*>(.*?)</DataArray>', text, re.S):
        try:
            values = [float(v) for v in m.group(2).split()]
        except ValueError:
            continue  # string arrays (face names)
        if values or m.group(1) not in out:  # empty Verts/Polys arrays do not hide the Lines
            out[m.group(1)] = values
    return out


def main():
    folder, png = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else folder
    p = arrays(f"{folder}/particles_pass1.vtp")
    c = arrays(f"{folder}/cutter_pass1.vtp")
    pts, r, dmg = p["Points"], p["radius"], p.get("damage", [0.0] * len(p["radius"]))
    with tempfile.NamedTemporaryFile("w", suffix=".dat", delete=False) as disks, \
            tempfile.NamedTemporaryFile("w", suffix=".dat", delete=False) as cutter:
        for i, rad in enumerate(r):
            disks.write(f"{pts[3 * i] * 1e3} {pts[3 * i + 2] * 1e3} {rad * 1e3} {dmg[i]}\n")
        cp, conn = c["Points"], [int(v) for v in c.get("connectivity", [])]
        for k in range(0, len(conn) - 1, 2):
            for j in (conn[k], conn[k + 1]):
                cutter.write(f"{cp[3 * j] * 1e3} {cp[3 * j + 2] * 1e3}\n")
            cutter.write("\n")
    xs = [pts[3 * i] * 1e3 for i in range(len(r))]
    script = f"""
set terminal pngcairo size 1400,600 noenhanced
set output "{png}"
set title "{title}"
set size ratio -1
set xrange [{min(xs) - 1}:{max(xs) + 1}]
set yrange [0:22]
set xlabel "x (mm)"
set ylabel "z (mm)"
set cblabel "damage (share of bonds broken)"
set cbrange [0:1]
set palette defined (0 "#d9d9d9", 0.3 "#fdae61", 1 "#d7191c")
plot "{disks.name}" using 1:2:3:4 with circles fill solid 0.9 noborder lc palette notitle, \\
     "{cutter.name}" using 1:2 with lines lw 3 lc rgb "black" title "cutter"
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


if __name__ == "__main__":
    main()
