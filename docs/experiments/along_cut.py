#!/usr/bin/env python3
"""E along the cut: the mean of Ft / Ac over successive stretches of cutter travel, with
the confinement's x-load on the grains wholly above the initial surface (the pile) and
their count, mean over the seeds of each point; and E over the first 10 mm of travel
against E over the steady window the product chose. A cut that has reached its steady
state shows the same E in every stretch.

    python3 docs/experiments/along_cut.py results/STUDY.db [stretch_mm=4]
    python3 docs/experiments/along_cut.py results/FOLDER [stretch_mm=4]   # NAME.json + NAME/ of `rockcut cut`
"""
import collections, csv, os, sqlite3, statistics, sys

import glob, json

db = sys.argv[1]
step = float(sys.argv[2]) if len(sys.argv) > 2 else 4.0
if os.path.isdir(db):
    # Cuts run one by one: NAME.json (`rockcut cut --format json`) next to NAME/ (its --out).
    rows = []
    for f in sorted(glob.glob(os.path.join(db, "*.json"))):
        j = json.load(open(f))  # the first pass's fields are the record's own
        rows.append((os.path.splitext(f)[0], j["confinement_mpa"], j["doc_mm"], None,
                     j["ac_mm2"], j["e_mpa"], j["steady_window_mm"][0], j["steady_window_mm"][1]))
    folder = ""
else:
    folder = os.path.splitext(db)[0]
    con = sqlite3.connect(db)
    rows = con.execute("select job_id, confinement_mpa, doc_mm, seed, ac_mm2, e_mpa, window_begin_mm, "
                       "window_end_mm from v_cut_results where pass = 1").fetchall()
acc = collections.defaultdict(list)
for job, p, doc, seed, ac, e, wb, we in rows:
    sig = list(csv.DictReader(open(os.path.join(folder, job, "pass1_signals.csv"))))
    x = [float(r["x [mm]"]) for r in sig]
    ft = [float(r["ft [N]"]) for r in sig]
    pile = [float(r.get("pile_confinement_fx [N]") or 0) for r in sig]
    balls = [float(r.get("pile_balls [-]") or 0) for r in sig]
    end = max(x)
    stretches = []
    a = 2.0  # the cutter is engaged after ~2 mm at these DOCs
    while a < end - 0.5:
        b = min(a + step, end + 1e-9)
        idx = [i for i, xi in enumerate(x) if a <= xi < b]
        stretches.append((a, b, statistics.mean(ft[i] for i in idx) / ac,
                          statistics.mean(pile[i] for i in idx), statistics.mean(balls[i] for i in idx)))
        a = b
    first10 = statistics.mean(ft[i] for i, xi in enumerate(x) if 2.0 <= xi < 12.0) / ac
    acc[(p, doc)].append((stretches, first10, e, wb, we))

print("| p_m (MPa) | DOC (mm) | n | E by stretch of travel (MPa): " + f"{step:g} mm each from x = 2 mm | "
      "pile x-load (N) | pile balls | E, x 2-12 mm | E, steady window | window (mm) |")
print("|---|---|---|---|---|---|---|---|---|")
for (p, doc), runs in sorted(acc.items()):
    k = min(len(r[0]) for r in runs)
    e_s = [statistics.mean(r[0][j][2] for r in runs) for j in range(k)]
    f_s = [statistics.mean(r[0][j][3] for r in runs) for j in range(k)]
    n_s = [statistics.mean(r[0][j][4] for r in runs) for j in range(k)]
    win = "; ".join(f"{r[3]:.1f}-{r[4]:.1f}" for r in runs)
    print(f"| {p:g} | {doc:g} | {len(runs)} | {' / '.join(f'{v:.0f}' for v in e_s)} | "
          f"{' / '.join(f'{v:.0f}' for v in f_s)} | {' / '.join(f'{v:.0f}' for v in n_s)} | "
          f"{statistics.mean(r[1] for r in runs):.0f} | {statistics.mean(r[2] for r in runs):.0f} | {win} |")
