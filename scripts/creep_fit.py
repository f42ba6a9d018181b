#!/usr/bin/env python3
"""Does the creep of a relaxed flow end? For each run folder given (or each point folder of a
sweep folder), the block means of V_x (50 τ blocks) from 200 τ after the erase stage on are
fitted two ways: a straight line (a creep that goes on), and V∞ − b e^{−t/τ2} (a second, slower
relaxation that ends at V∞; τ2 scanned on a grid, V∞ and b by least squares). Prints both fits'
rms residuals and, for the exponential, τ2, V∞ and the range of V∞ over the τ2 whose residuals are
within one standard deviation's worth (Δχ² ≤ 1) of the best. Pure Python, no numpy.

    python3 scripts/creep_fit.py SWEEP_FOLDER_OR_RUN_FOLDERS... [--block 50] [--skip 200]
"""
import argparse
import csv
import math
import os
import sys


def load(path):
    t, v, stage = [], [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            t.append(float(row["t"]))
            v.append(float(row["vx_mean"]))
            stage.append(row["stage"])
    return t, v, stage


def block_means(t, v, t0, b):
    out, cur, edge = [], [], t0 + b
    for ti, vi in zip(t, v):
        if ti < t0 or not math.isfinite(vi):
            continue
        while ti >= edge:
            if cur:
                out.append((edge - b / 2, sum(cur) / len(cur)))
            cur, edge = [], edge + b
        cur.append(vi)
    return out  # (the last, partial block is dropped)


def linfit(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    s = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx
    return my - s * mx, s, sum((b - my - s * (a - mx)) ** 2 for a, b in zip(x, y))


def fit(folder, block, skip):
    t, v, stage = load(os.path.join(folder, "timeseries.csv"))
    t_relax = next((ti for ti, s in zip(t, stage) if s != "erase"), t[0])
    bl = block_means(t, v, t_relax + skip, block)
    if len(bl) < 6:
        return None
    x, y = [a for a, _ in bl], [b for _, b in bl]
    _, slope, ss_lin = linfit(x, y)
    fits = []
    for k in range(300):
        tau2 = 25.0 * 1.025 ** k
        e = [math.exp(-(xi - x[0]) / tau2) for xi in x]
        c, _, ss = linfit(e, y)
        fits.append((ss, tau2, c))
    ss, tau2, vinf = min(fits)
    n = len(x)
    var = ss / (n - 3)
    near = [c for s2, _, c in fits if s2 <= ss + var]
    return dict(point=os.path.basename(os.path.normpath(folder)), t_from=x[0], t_to=x[-1], blocks=n, v_last=y[-1],
                linear=1e5 * slope / y[-1], rms_lin=math.sqrt(ss_lin / (n - 2)), tau2=tau2, vinf=vinf,
                vinf_lo=min(near), vinf_hi=max(near), rms_exp=math.sqrt(var), tau2_edge=tau2 >= fits[-1][1] / 1.025)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+")
    ap.add_argument("--block", type=float, default=50.0)
    ap.add_argument("--skip", type=float, default=200.0)
    a = ap.parse_args()
    runs = []
    for f in a.folders:
        if os.path.exists(os.path.join(f, "timeseries.csv")):
            runs.append(f)
        else:
            runs += sorted(os.path.join(f, d) for d in os.listdir(f) if os.path.exists(os.path.join(f, d, "timeseries.csv")))
    if not runs:
        sys.exit("error: no timeseries.csv in " + ", ".join(a.folders))
    print("| run | blocks (t) | V_x, last block | line: %/1000 τ, rms | exp: τ2 | V∞ [Δχ² ≤ 1] | exp rms |")
    print("|---|---|---|---|---|---|---|")
    for r in runs:
        f = fit(r, a.block, a.skip)
        if f is None:
            print(f"| {os.path.basename(r)} | too short | | | | | |")
            continue
        tau = f"> {f['tau2']:.0f} (grid edge: no curvature)" if f["tau2_edge"] else f"{f['tau2']:.0f}"
        print(f"| {f['point']} | {f['blocks']} ({f['t_from']:.0f}–{f['t_to']:.0f}) | {f['v_last']:.3f} | "
              f"{f['linear']:+.2f}, {f['rms_lin']:.3f} | {tau} | {f['vinf']:.3f} [{f['vinf_lo']:.3f}–{f['vinf_hi']:.3f}] | "
              f"{f['rms_exp']:.3f} |")


if __name__ == "__main__":
    main()
