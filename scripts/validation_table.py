#!/usr/bin/env python3
"""The validation table of adaptive stopping (docs/measurements.md) from the table.csv of
scenes/converged/validation.toml: each adaptively stopped run ("<run>_adaptive") against the same
flow continued for 300 time units ("<run>_plus300"). Passes when every depth average agrees within
2 sigma (the two jackknife errors combined) and <V_x> within 2 %.

    python3 scripts/validation_table.py SWEEP_DIR [--json OUT.json]
"""
import csv
import json
import math
import sys

QUANTITIES = [("phi", "⟨φ⟩"), ("vx", "⟨V_x⟩"), ("T", "⟨T⟩"), ("Zc", "⟨Z_c⟩"), ("chi", "⟨χ⟩")]


def num(row, key):
    try:
        return float(row.get(key, ""))
    except ValueError:
        return math.nan


def compare(a, b):
    """Per quantity: (adaptive, err, continued, err, relative difference, difference / sigma)."""
    out = {}
    for q, _ in QUANTITIES:
        va, ea = num(a, "averages." + q), num(a, "averages_err." + q)
        vb, eb = num(b, "averages." + q), num(b, "averages_err." + q)
        sig = math.hypot(ea, eb)
        out[q] = (va, ea, vb, eb, (va - vb) / vb if vb else math.nan, (va - vb) / sig if sig > 0 else math.nan)
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    rows = {r["point"]: r for r in csv.DictReader(open(argv[1] + "/table.csv"))}
    lines = [
        "| run (H = 20) | relaxation used (ended by) | measurement used (ended by) | "
        + " | ".join(f"{name} adaptive / +300 τ (σ)" for _, name in QUANTITIES)
        + " | ⟨V_x⟩ difference | verdict |",
        "|---|---|---|" + "---|" * len(QUANTITIES) + "---|---|",
    ]
    result = []
    for name in [p[: -len("_adaptive")] for p in rows if p.endswith("_adaptive")]:
        a, b = rows[name + "_adaptive"], rows.get(name + "_plus300")
        stop = f"{num(a, 'stopping.relax.time'):.0f} τ ({a.get('stopping.relax.ended_by', '')})"
        meas = f"{num(a, 'stopping.measure.time'):.0f} τ ({a.get('stopping.measure.ended_by', '')})"
        if a.get("status") != "ok" or b is None or b.get("status") != "ok":
            state = a.get("status") if a.get("status") != "ok" else (b or {}).get("status", "not run")
            lines.append(f"| {name} | {stop} | {meas} |" + " |" * len(QUANTITIES) + f" | not finished ({state}) |")
            result.append({"run": name, "finished": False})
            continue
        if a.get("settled") == "arrested":
            lines.append(f"| {name} | {stop} | {meas} |" + " — |" * len(QUANTITIES) + " — | arrested (nothing to average) |")
            result.append({"run": name, "finished": True, "arrested": True})
            continue
        c = compare(a, b)
        cells, ok = [], True
        for q, _ in QUANTITIES:
            va, ea, vb, eb, rel, z = c[q]
            ok = ok and abs(z) <= 2
            cells.append(f"{va:.4g}±{ea:.2g} / {vb:.4g}±{eb:.2g} ({z:+.1f}σ)")
        vx_ok = abs(c["vx"][4]) <= 0.02
        verdict = "pass" if ok and vx_ok else "FAIL"
        if a.get("settled") == "not_relaxed":
            verdict += " (never relaxed: longest relaxation reached)"
        lines.append(f"| {name} | {stop} | {meas} | " + " | ".join(cells) + f" | {100 * c['vx'][4]:+.2f} % | {verdict} |")
        result.append({"run": name, "finished": True, "pass": verdict.startswith("pass"), "vx_rel": c["vx"][4],
                       "z": {q: c[q][5] for q, _ in QUANTITIES}, "settled": a.get("settled", "")})
    print("\n".join(lines))
    if "--json" in argv:
        json.dump(result, open(argv[argv.index("--json") + 1], "w"), indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
