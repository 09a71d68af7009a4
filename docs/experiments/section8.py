#!/usr/bin/env python3
"""Brief section 8's geometry trends, judged on a replicated study
(studies/validation-section8-3d.yaml): for each trend, the two means with their 95 %
t intervals and the 95 % interval of the change. Where the two cuts are the same
specimens (same seed, same block: chamfer vs sharp, wear flats, the two passes of a
groove) the change is paired by seed; elsewhere (rakes change the groove, so the block
width) it is Welch's. A trend "holds" when the interval of the change lies on the
trend's side of zero, "reversed" when it lies on the other side, and is "not resolved"
when it contains zero. The last column sizes the next study from this one's scatter: the
replicates at which a 5 % test would find the change, at the size measured, 4 times in 5.

    python3 docs/experiments/section8.py results/validation-section8-3d.db
"""
import collections, math, sqlite3, statistics, sys

T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
        9: 2.262, 10: 2.228, 12: 2.179, 15: 2.131, 20: 2.086, 30: 2.042, 60: 2.000, 120: 1.980}
T80 = {1: 1.376, 2: 1.061, 3: 0.978, 4: 0.941, 5: 0.920, 6: 0.906, 7: 0.896, 8: 0.889,
       9: 0.883, 10: 0.879, 12: 0.873, 15: 0.866, 20: 0.860, 30: 0.854, 60: 0.848, 120: 0.845}


def n_to_resolve(spread, d, cap=200):
    """Replicates (pairs, or seeds a side) at which a two-sided t test at 5 % finds a change
    of the observed size d with 80 % power, if the measured spread holds: the smallest n with
    (t_0.975 + t_0.80) spread / sqrt(n) <= |d| on n - 1 degrees of freedom (the t table
    rounded down: conservative). spread: the sd of the paired differences, or
    sqrt(var_a + var_b) for two independent samples. '>cap' beyond cap."""
    if d == 0 or not math.isfinite(spread):
        return "-"
    for n in range(2, cap + 1):
        k = max(j for j in T975 if j <= n - 1)
        if (T975[k] + T80[k]) * spread / math.sqrt(n) <= abs(d):
            return str(n)
    return f">{cap}"


def t975(df):
    """Student t 0.975 quantile, rounded down to a tabulated df (conservative)."""
    return T975[max(k for k in T975 if k <= max(1, math.floor(df)))]


def mean_ci(v):
    m = statistics.mean(v)
    if len(v) < 2:
        return m, float("nan")
    return m, t975(len(v) - 1) * statistics.stdev(v) / math.sqrt(len(v))


def change(a, b, paired):
    """Mean of b - a, its 95 % half-width and the spread that sizes a replicate count
    (n_to_resolve); a and b map seed -> value."""
    if paired:
        d = [b[s] - a[s] for s in b if s in a]
        m, h = mean_ci(d)
        return m, h, statistics.stdev(d) if len(d) > 1 else float("nan")
    va, vb = list(a.values()), list(b.values())
    sa, sb = statistics.variance(va) / len(va), statistics.variance(vb) / len(vb)
    df = (sa + sb) ** 2 / (sa**2 / (len(va) - 1) + sb**2 / (len(vb) - 1)) if sa + sb > 0 else 1
    spread = math.sqrt(statistics.variance(va) + statistics.variance(vb))
    return statistics.mean(vb) - statistics.mean(va), t975(df) * math.sqrt(sa + sb), spread


def verdict(d, h, sign):
    lo, hi = d - h, d + h
    if sign * lo > 0 and sign * hi > 0:
        return "holds"
    if sign * lo < 0 and sign * hi < 0:
        return "reversed"
    return "not resolved"


con = sqlite3.connect(sys.argv[1])
cols = ["confinement_mpa", "back_rake_deg", "side_rake_deg", "cutter", "edge", "wearflat_mm",
        "chamfer_length_mm", "pass", "seed", "e_mpa", "m", "ft_mean_n", "fn_mean_n", "pass_count"]
rows = [dict(zip(cols, r)) for r in con.execute(f"select {', '.join(cols)} from v_cut_results")]


def pick(**kw):
    """seed -> row of the cuts matching kw (None matches NULL)."""
    out = {}
    for r in rows:
        if all(r[k] == v for k, v in kw.items()):
            out[r["seed"]] = r
    return out


def fmt(v):
    return f"{v:.3g}" if abs(v) < 10 else f"{v:.0f}"


lines = []


def trend(name, p, a, b, qty, sign, paired, what):
    if not a or not b:
        return
    va = {s: r[qty] for s, r in a.items()}
    vb = {s: r[qty] for s, r in b.items()}
    ma, ha = mean_ci(list(va.values()))
    mb, hb = mean_ci(list(vb.values()))
    d, h, spread = change(va, vb, paired)
    lines.append(f"| {name} | {p:g} | {what} | {qty} | {fmt(ma)} [{fmt(ma - ha)}, {fmt(ma + ha)}] (n {len(va)}) "
                 f"| {fmt(mb)} [{fmt(mb - hb)}, {fmt(mb + hb)}] (n {len(vb)}) | {fmt(d)} [{fmt(d - h)}, {fmt(d + h)}]"
                 f"{' paired' if paired else ''} | {verdict(d, h, sign)} | {n_to_resolve(spread, d)} |")


for p in sorted({r["confinement_mpa"] for r in rows}):
    sharp = dict(confinement_mpa=p, cutter="circular", edge="sharp", side_rake_deg=0.0, pass_count=1)
    br15 = pick(**sharp, back_rake_deg=15.0)
    br45 = pick(**sharp, back_rake_deg=45.0)
    trend("E rises with back rake", p, br15, br45, "e_mpa", +1, False, "15 -> 45 deg")
    trend("M falls with back rake", p, br15, br45, "m", -1, False, "15 -> 45 deg")
    side = dict(confinement_mpa=p, cutter="circular", edge="sharp", back_rake_deg=15.0, pass_count=1)
    sr0, sr20, sr60 = (pick(**side, side_rake_deg=a) for a in (0.0, 20.0, 60.0))
    if sr0 and sr20:
        va = {s: r["e_mpa"] for s, r in sr0.items()}
        vb = {s: r["e_mpa"] for s, r in sr20.items()}
        d, h, _ = change(va, vb, False)
        m0 = statistics.mean(va.values())
        small = abs(d - h) / m0 < 0.2 and abs(d + h) / m0 < 0.2
        lines.append(f"| side rake matters little up to 20 deg | {p:g} | 0 -> 20 deg | e_mpa | {fmt(m0)} | "
                     f"{fmt(statistics.mean(vb.values()))} | {fmt(d)} [{fmt(d - h)}, {fmt(d + h)}] | "
                     f"{'holds (within 20 %)' if small else ('not resolved' if d - h < 0 < d + h else 'does not hold')} | |")
    trend("side rake above 20 deg raises E", p, sr20, sr60, "e_mpa", +1, False, "20 -> 60 deg")
    base = dict(confinement_mpa=p, back_rake_deg=15.0, side_rake_deg=0.0, pass_count=1)
    circ = pick(**base, cutter="circular", edge="sharp")
    cham = pick(**base, cutter="circular", edge="chamfered")
    trend("a chamfer lowers M", p, circ, cham, "m", -1, True, "sharp -> 45 deg x 0.5 mm")
    trend("a chamfer raises E mildly", p, circ, cham, "e_mpa", +1, True, "sharp -> 45 deg x 0.5 mm")
    rect = pick(**base, cutter="rectangular", edge="sharp")
    for w in (1.0, 2.0):
        worn = pick(**base, cutter="rectangular", edge="blunt", wearflat_mm=w)
        if rect and worn:
            dfn = {s: worn[s]["fn_mean_n"] - rect[s]["fn_mean_n"] for s in worn if s in rect}
            dft = {s: worn[s]["ft_mean_n"] - rect[s]["ft_mean_n"] for s in worn if s in rect}
            excess = [dfn[s] - dft[s] for s in dfn]
            d, h = mean_ci(excess)
            spread = statistics.stdev(excess) if len(excess) > 1 else float("nan")
            lines.append(f"| a wear flat raises Fn more than Ft | {p:g} | sharp -> {w:g} mm flat | dFn - dFt (N) | "
                         f"dFt {fmt(statistics.mean(dft.values()))} | dFn {fmt(statistics.mean(dfn.values()))} | "
                         f"{fmt(d)} [{fmt(d - h)}, {fmt(d + h)}] paired | {verdict(d, h, +1)} | {n_to_resolve(spread, d)} |")
        trend("M falls with wear", p, rect, worn, "m", -1, True, f"sharp -> {w:g} mm flat")
    grooves = dict(confinement_mpa=p, cutter="circular", edge="sharp", back_rake_deg=15.0, side_rake_deg=0.0,
                   pass_count=2)
    first, second = pick(**grooves, **{"pass": 1}), pick(**grooves, **{"pass": 2})
    trend("a second pass needs less energy", p, first, second, "e_mpa", -1, True, "pass 1 -> pass 2 (50 % overlap)")
    if first and second:
        lines.append(f"| (second pass / first, E) | {p:g} | | ratio | | | "
                     f"{statistics.mean(second[s]['e_mpa'] / first[s]['e_mpa'] for s in second if s in first):.2f} | | |")

print("| trend | p_m (MPa) | change | quantity | from: mean [95 % CI] | to: mean [95 % CI] | change [95 % CI] | verdict | n to resolve (80 % power) |")
print("|---|---|---|---|---|---|---|---|---|")
print("\n".join(lines))
