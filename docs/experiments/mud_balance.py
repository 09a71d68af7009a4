#!/usr/bin/env python3
"""E12 (docs/cutting-experiments.md): the cutter in mud, with the pile's push given back.

The lamp pushes the debris piled on the cutter face (grains wholly above the initial
surface) into the face; a closed body in a uniform pressure feels no net force, so the mud
on the cutter's back, where the pile seals the face, pushes the cutter forward by as much
(along x; nothing shines from below, so z is not represented). The cutter moves at a set
velocity, so that force changes nothing in the cut: Ft with it is Ft + pile_confinement_fx
sample by sample, exactly. Per point: E and M over each cut's stored steady window, mean and
95 % Student t interval over seeds, the reference and the ratio, and the drift of the
balanced Ft over the window (least-squares slope x window length / mean, mean over seeds).

    python3 docs/experiments/mud_balance.py results/STUDY.db [REFERENCE.csv]
"""
import collections, csv, math, os, sqlite3, statistics, sys

T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}


def interval(v):
    if len(v) < 2:
        return statistics.mean(v), float("nan")
    return statistics.mean(v), T95.get(len(v) - 1, 1.96) * statistics.stdev(v) / math.sqrt(len(v))


def drift(x, y):
    mx, my = statistics.mean(x), statistics.mean(y)
    sxx = sum((a - mx) ** 2 for a in x)
    slope = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx
    return 100.0 * slope * (x[-1] - x[0]) / my


db = sys.argv[1]
ref_path = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
    os.path.dirname(__file__), "..", "..", "..", "shared", "reference", "sharp_circular_sr0_br15.csv")
ref = {}
if os.path.exists(ref_path):
    for r in csv.DictReader(open(ref_path)):
        if r.get("cutter", "circular") == "circular" and float(r.get("back_rake_deg", 15)) == 15 \
                and float(r.get("side_rake_deg", 0)) == 0:
            ref[(float(r["conf_mpa"]), float(r["doc_mm"]))] = (float(r["e_mpa"]), float(r["m"]))
folder = os.path.splitext(db)[0]
con = sqlite3.connect(db)
rows = con.execute("select job_id, confinement_mpa, doc_mm, seed, ac_mm2, window_begin_mm, window_end_mm "
                   "from v_cut_results where pass = 1 order by confinement_mpa, doc_mm, seed").fetchall()
acc = collections.defaultdict(lambda: collections.defaultdict(list))
for job, p, doc, seed, ac, w0, w1 in rows:
    path = os.path.join(folder, job, "pass1_signals.csv")
    if not os.path.exists(path) or w0 is None:
        continue
    sig = [r for r in csv.DictReader(open(path)) if w0 <= float(r["x [mm]"]) <= w1]
    if len(sig) < 3 or "pile_confinement_fx [N]" not in sig[0]:
        continue
    x = [float(r["x [mm]"]) for r in sig]
    ft = [float(r["ft [N]"]) for r in sig]
    fn = [float(r["fn [N]"]) for r in sig]
    bal = [f + float(r["pile_confinement_fx [N]"]) for f, r in zip(ft, sig)]
    a = acc[(p, doc)]
    a["e"].append(statistics.mean(ft) / ac)
    a["m"].append(statistics.mean(ft) / statistics.mean(fn))
    a["e_bal"].append(statistics.mean(bal) / ac)
    a["m_bal"].append(statistics.mean(bal) / statistics.mean(fn))
    a["drift"].append(drift(x, ft))
    a["drift_bal"].append(drift(x, bal))
print("| p_m (MPa) | DOC (mm) | n | E contact | E balanced | E ref | ratio | M contact | M balanced | M ref | ratio | drift of Ft % | balanced % |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (p, doc), a in sorted(acc.items()):
    e, eh = interval(a["e"]); eb, ebh = interval(a["e_bal"])
    m, mh = interval(a["m"]); mb, mbh = interval(a["m_bal"])
    d, dh = interval(a["drift"]); db_, dbh = interval(a["drift_bal"])
    er, mr = ref.get((p, doc), (float("nan"), float("nan")))
    print(f"| {p:g} | {doc:g} | {len(a['e'])} | {e:.0f} [{e - eh:.0f}, {e + eh:.0f}] | {eb:.0f} [{eb - ebh:.0f}, {eb + ebh:.0f}] "
          f"| {er:g} | {eb / er:.2f} | {m:.2f} [{m - mh:.2f}, {m + mh:.2f}] | {mb:.2f} [{mb - mbh:.2f}, {mb + mbh:.2f}] "
          f"| {mr:g} | {mb / mr:.2f} | {d:+.0f} [{d - dh:+.0f}, {d + dh:+.0f}] | {db_:+.0f} [{db_ - dbh:+.0f}, {db_ + dbh:+.0f}] |")
