#!/usr/bin/env python3
"""Fit of `rockcut plan`'s 3D cost model (estimate_cut_cost, core/cutting/cutting.cpp) on
measured cuts. One core's seconds for a cut of N balls over n steps (the plan's own
estimates of both, so that their bias is absorbed):

    t = n (N (a + b ln(N / 600)) + [under pressure] k N^(2/3))

the balls' work, a little dearer per ball in a bigger block (caches), and the lamp's, which
grows with the block's surface, not its volume. Linear in a, b, k: least squares on the
relative error.

    python3 docs/experiments/cost_fit.py [--check] STUDY.yaml DB [--set k=v ...] [STUDY.yaml DB ...]

Each STUDY DB pair (with the study's --set options after it): the plan's estimate of each
job (rockcut plan --format json) against the job's own wall time x its threads in the
database. Pairs after --check are predicted, not fitted."""
import json, math, sqlite3, subprocess, sys

ROCKCUT = "build/rockcut"


def pairs(argv):
    out, cur, check = [], None, False
    for a in argv:
        if a == "--check":
            check = True
        elif a.endswith(".yaml"):
            cur = [a, None, [], check]
            out.append(cur)
        elif cur and cur[1] is None:
            cur[1] = a
        else:
            cur[2].append(a)
    return out


def rows(study, db, extra, check):
    plan = json.loads(subprocess.check_output([ROCKCUT, "plan", study, "--format", "json", *extra]))
    con = sqlite3.connect(db)
    got = []
    for j in plan["jobs"]:
        r = con.execute("SELECT j.wall_s, r.threads FROM jobs j JOIN job_runs r USING (job_id) "
                        "WHERE j.job_id = ? AND j.status = 'done'", (j["job_id"],)).fetchone()
        if not r:
            continue
        p = j["params"]
        got.append(dict(study=plan["study"] + (" (check)" if check else ""), balls=j["est_particles"],
                        steps=j["est_steps"], plan_s=j["est_core_s"], check=check,
                        confined=float(p.get("confinement_mpa", 0)) > 0, core_s=r[0] * (r[1] or 1)))
    return got


def features(d):
    n, N = d["steps"], d["balls"]
    return [n * N, n * N * math.log(N / 600.0), n * N ** (2.0 / 3.0) if d["confined"] else 0.0]


def solve(A, v):
    m = len(v)
    M = [row[:] + [v[i]] for i, row in enumerate(A)]
    for c in range(m):
        p = max(range(c, m), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(m):
            if r != c:
                f = M[r][c] / M[c][c]
                M[r] = [x - f * y for x, y in zip(M[r], M[c])]
    return [M[i][m] / M[i][i] for i in range(m)]


def main():
    data = []
    for study, db, extra, check in pairs(sys.argv[1:]):
        data += rows(study, db, extra, check)
    fit = [d for d in data if not d["check"]]
    A = [[0.0] * 3 for _ in range(3)]
    v = [0.0] * 3
    for d in fit:
        x = [f / d["core_s"] for f in features(d)]
        for i in range(3):
            v[i] += x[i]
            for j in range(3):
                A[i][j] += x[i] * x[j]
    a, b, k = solve(A, v)
    model = lambda d: sum(c * f for c, f in zip((a, b, k), features(d)))
    rms = math.sqrt(sum((model(d) / d["core_s"] - 1) ** 2 for d in fit) / len(fit))
    print(f"{len(fit)} cuts fitted: a = {a:.4g} s, b = {b:.4g} s per e-fold, k = {k:.4g} s (rms {rms:.3f})")
    by = {}
    for d in data:
        e = by.setdefault(d["study"], [0.0, 0.0, 0.0, []])
        e[0] += d["core_s"]
        e[1] += d["plan_s"]
        e[2] += model(d)
        e[3].append(model(d) / d["core_s"] - 1)
    print("| study | cuts | measured core-s | plan before | before / measured | refit | refit / measured | single jobs |")
    print("|---|---|---|---|---|---|---|---|")
    for s, (m, p, r, errs) in by.items():
        print(f"| {s} | {len(errs)} | {m:.0f} | {p:.0f} | {p / m:.2f} | {r:.0f} | {r / m:.2f} | "
              f"{100 * min(errs):+.0f} to {100 * max(errs):+.0f} % |")


if __name__ == "__main__":
    main()
