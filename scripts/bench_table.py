#!/usr/bin/env python3
"""Markdown tables of a `chutelab bench` result (bench.json), as in docs/performance.md.

usage: python3 scripts/bench_table.py bench.json
"""
import json
import sys


def fmt_ratio(x):
    return "-" if x is None else f"{x:.2f}×"


def main(path):
    d = json.load(open(path))
    v = d.get("versions", {})
    la = d.get("load_average", {})
    print(f"Run of {d.get('date', '?')} ({'quick' if d.get('quick') else 'full'}, {d.get('repeats')} repeats, "
          f"medians; load average {la.get('start')} at the start, {la.get('end')} at the end; "
          f"{d.get('total_wall_s', 0):.0f} s in all).")
    m = d.get("machine", {})
    print(f"Machine: {m.get('cpu_model')}, {m.get('logical_cores')} cores. Versions: "
          + ", ".join(f"{k} {val}" for k, val in v.items()) + ".\n")
    print("| workload | code | thr/proc | M particle-steps/s | τ per s | vs LAMMPS | M p-steps per CPU s "
          "| vs LAMMPS (CPU) | spread | peak RSS MB |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    summary = []
    for wname, w in d["workloads"].items():
        res = w["results"]
        for code in ("chutelab", "lammps", "liggghts"):
            if code not in res:
                continue
            for thr in ("1", "2"):
                r = res[code].get(thr)
                if not r:
                    continue
                cpu = r.get("particle_steps_per_cpu_s")
                print(f"| {wname} | {code} | {thr} | {r['particle_steps_per_s'] / 1e6:.2f} | {r['tau_per_s']:.4f} | "
                      f"{fmt_ratio(r.get('ratio_to_lammps'))} | {'-' if cpu is None else f'{cpu / 1e6:.2f}'} | "
                      f"{fmt_ratio(r.get('cpu_ratio_to_lammps'))} | {100 * r['spread']:.0f} % | "
                      f"{r['peak_rss_kb'] / 1024:.1f} |")
        sp = {c: res[c].get("speedup_1_to_2") for c in ("chutelab", "lammps", "liggghts") if c in res}
        cl = res.get("chutelab", {})
        eb = [cl.get(t, {}).get("engine_bytes_per_grain") for t in ("1", "2")]
        rg = [cl.get(t, {}).get("rss_growth_bytes_per_grain") for t in ("1", "2")]
        ke = w.get("ke_check", {})
        summary.append((wname, sp, eb, rg, ke))
    print()
    print("| workload | speed-up 1 → 2 (wall): ChuteLab / LAMMPS / LIGGGHTS | ChuteLab engine bytes per grain "
          "(1 / 2 thr) | ChuteLab RSS growth per grain (1 / 2 thr) | KE check vs LAMMPS (max rel. diff., "
          "1,000 steps): ChuteLab / LIGGGHTS |")
    print("|---|---|---|---|---|")
    for wname, sp, eb, rg, ke in summary:
        s = " / ".join("-" if sp.get(c) is None else f"{sp[c]:.2f}×" for c in ("chutelab", "lammps", "liggghts"))
        e = " / ".join("-" if x is None else f"{x:.0f} B" for x in eb)
        g = " / ".join("-" if x is None else f"{x:.0f} B" for x in rg)
        k = " / ".join(f"{ke[c]['max_rel_diff']:.1e}" if c in ke else "-"
                       for c in ("chutelab_vs_lammps", "liggghts_vs_lammps"))
        print(f"| {wname} | {s} | {e} | {g} | {k} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
