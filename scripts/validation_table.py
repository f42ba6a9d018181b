#!/usr/bin/env python3
"""The validation table of adaptive stopping (docs/measurements.md) from the table.csv of
scenes/converged/validation.toml: each adaptively stopped run ("<run>_adaptive", its measuring
window W long, averages A ± σ) against the same flow continued for 300 time units from where it
stopped ("<run>_plus300", averages B over those 300 τ).

The test (the issue's: "the averages of an adaptively stopped run agree within 2σ, and within 2 %
for <V_x>, with the same run continued for 300 τ more"): had the run gone on for 300 τ more, its
averages would have been C = (W A + 300 B) / (W + 300) (time-weighted; every sample carries the
same weight); it passes when |C - A| <= 2σ for every depth average and |C - A| <= 2 % of A for
<V_x>. Also shown, and stricter: the 300 τ window on its own against A, |B - A| against
σ_AB = σ sqrt(1 + W / 300) (the error of a 300 τ window scaled from the long window's; the
continuation's own jackknife over 10 blocks of 30 τ is printed but not used: short blocks
under-estimate it, docs/measurements.md "Errors").

    python3 scripts/validation_table.py SWEEP_DIR [--json OUT.json]
"""
import csv
import json
import math
import os
import sys

QUANTITIES = [("phi", "⟨φ⟩"), ("vx", "⟨V_x⟩"), ("T", "⟨T⟩"), ("Zc", "⟨Z_c⟩"), ("chi", "⟨χ⟩")]


def num(row, key):
    try:
        return float(row.get(key, ""))
    except ValueError:
        return math.nan


def drift(run_dirs, t0, t1, block=100.0):
    """The layer's mean V_x (the runs' timeseries.csv, every grain, one run after the other) over
    [t0, t1] in blocks of `block`: relative drift per 1000 τ and its error, from a straight line
    through the block means (newer binaries also write the depth averages' own drift over their
    window, averages_drift, in summary.json)."""
    paths = [os.path.join(d, "timeseries.csv") for d in run_dirs]
    if not all(os.path.exists(p) for p in paths) or not t1 > t0:
        return math.nan, math.nan
    sums = {}
    for r in (r for p in paths for r in csv.DictReader(open(p))):
        t = float(r["t"])
        if t0 <= t <= t1:
            k = min(int((t - t0) // block), max(0, int((t1 - t0) // block) - 1))
            s = sums.setdefault(k, [0.0, 0])
            s[0] += float(r["vx_mean"])
            s[1] += 1
    ts = [t0 + (k + 0.5) * block for k in sorted(sums)]
    ys = [sums[k][0] / sums[k][1] for k in sorted(sums)]
    m = len(ys)
    if m < 3:
        return math.nan, math.nan
    tm, ym = sum(ts) / m, sum(ys) / m
    stt = sum((t - tm) ** 2 for t in ts)
    b = sum((t - tm) * (y - ym) for t, y in zip(ts, ys)) / stt
    rss = sum((y - ym - b * (t - tm)) ** 2 for t, y in zip(ts, ys))
    return 1000 * b / ym, 1000 * math.sqrt(rss / (m - 2) / stt) / ym


def compare(a, b):
    """Per quantity: (A, σ, B, B's own error, C, (C - A) / A, (C - A) / σ, (B - A) / σ_AB)."""
    w, t = num(a, "stopping.measure.time"), num(b, "stopping.measure.time")
    out = {}
    for q, _ in QUANTITIES:
        va, ea = num(a, "averages." + q), num(a, "averages_err." + q)
        vb, eb = num(b, "averages." + q), num(b, "averages_err." + q)
        vc = (w * va + t * vb) / (w + t)
        rel = (vc - va) / va if va else math.nan
        z = (vc - va) / ea if ea > 0 else math.nan
        s_ab = ea * math.sqrt(1 + w / t) if ea > 0 and t > 0 else math.nan
        out[q] = (va, ea, vb, eb, vc, rel, z, (vb - va) / s_ab)
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    rows = {r["point"]: r for r in csv.DictReader(open(argv[1] + "/table.csv"))}
    lines = [
        "| run (H = 20) | relaxation used (ended by) | measurement used (ended by) | "
        + " | ".join(f"{name}: A ± σ → C (C−A in σ; 300 τ alone in σ_AB)" for _, name in QUANTITIES)
        + " | ⟨V_x⟩: C − A | layer V_x drift over W and the 300 τ (per 1000 τ) | verdict (300 τ alone) |",
        "|---|---|---|" + "---|" * len(QUANTITIES) + "---|---|---|",
    ]
    result = []
    for name in [p[: -len("_adaptive")] for p in rows if p.endswith("_adaptive")]:
        a, b = rows[name + "_adaptive"], rows.get(name + "_plus300")
        stop = f"{num(a, 'stopping.relax.time'):.0f} τ ({a.get('stopping.relax.ended_by', '')})"
        meas = f"{num(a, 'stopping.measure.time'):.0f} τ ({a.get('stopping.measure.ended_by', '')})"
        if a.get("status") != "ok" or b is None or b.get("status") != "ok":
            state = a.get("status") if a.get("status") != "ok" else (b or {}).get("status", "not run")
            lines.append(f"| {name} | {stop} | {meas} |" + " |" * len(QUANTITIES) + f" | | not finished ({state}) |")
            result.append({"run": name, "finished": False})
            continue
        if a.get("settled") == "arrested":
            lines.append(f"| {name} | {stop} | {meas} |" + " — |" * len(QUANTITIES) + " — | — | arrested (nothing to average) |")
            result.append({"run": name, "finished": True, "arrested": True})
            continue
        c = compare(a, b)
        cells, ok, alone_ok = [], True, True
        for q, _ in QUANTITIES:
            va, ea, vb, eb, vc, rel, z, z_ab = c[q]
            ok = ok and abs(z) <= 2
            alone_ok = alone_ok and abs(z_ab) <= 2
            cells.append(f"{va:.4g}±{ea:.2g} → {vc:.4g} ({z:+.1f}σ; {z_ab:+.1f})")
        vx_ok = abs(c["vx"][5]) <= 0.02
        verdict = ("pass" if ok and vx_ok else "FAIL") + (" (pass)" if alone_ok else " (fail)")
        dr, dr_err = drift([os.path.join(argv[1], name + p) for p in ("_adaptive", "_plus300")],
                           num(a, "averaging_window.t_start"), num(b, "averaging_window.t_end"))
        if a.get("settled") == "not_relaxed":
            verdict += " (never relaxed: longest relaxation reached)"
        lines.append(f"| {name} | {stop} | {meas} | " + " | ".join(cells) + f" | {100 * c['vx'][5]:+.2f} % | {100 * dr:+.2f} ± {100 * dr_err:.2f} % | {verdict} |")
        result.append({"run": name, "finished": True, "pass": verdict.startswith("pass"), "vx_rel": c["vx"][5],
                       "alone_pass": alone_ok, "vx_drift_per_1000": dr, "vx_drift_err": dr_err, "z": {q: c[q][6] for q, _ in QUANTITIES},
                       "z_alone": {q: c[q][7] for q, _ in QUANTITIES}, "settled": a.get("settled", "")})
    print("\n".join(lines))
    if "--json" in argv:
        json.dump(result, open(argv[argv.index("--json") + 1], "w"), indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
