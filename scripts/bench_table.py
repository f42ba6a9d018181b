#!/usr/bin/env python3
"""Markdown tables of a `chutelab bench` result (bench.json), as in docs/performance.md.

usage: python3 scripts/bench_table.py bench.json            all tables of one run
       python3 scripts/bench_table.py A.json B.json ...    the per-repeat ratios of several runs side by side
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
    print(f"Machine: {machine(d)}. Versions: "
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
    per_repeat(d)


def per_repeat(d):
    """Each repeat's speed-ups beside the core hand-over time measured just before it (bench.json
    core_handover) and, where the bench probed each run on several cores (core_handover_ns of a
    result), just before ChuteLab's 2-thread run of that workload: on a VM the 2-thread figures
    move with it."""
    ho = d.get("core_handover", {}).get("per_repeat", [])
    keys = [("chutelab_speedup_1_to_2", "ChuteLab 1 → 2"), ("lammps_speedup_1_to_2", "LAMMPS 1 → 2")]
    cols = [(w, k, label) for w in d["workloads"] for k, label in keys
            if d["workloads"][w].get("summary", {}).get(k, {}).get("per_repeat")]
    if not ho or not cols:
        return
    runs = {w: d["workloads"][w].get("results", {}).get("chutelab", {}).get("2", {}).get("core_handover_ns")
            for w in d["workloads"]}
    probed = [w for w in d["workloads"] if runs[w]]
    print("\n| repeat | core hand-over (ns) | " + "".join(f"{w}: hand-over before ChuteLab 2 thr (ns) | " for w in probed)
          + " | ".join(f"{w}: {label}" for w, k, label in cols) + " |")
    print("|---|---|" + "---|" * (len(probed) + len(cols)))
    fmt = lambda x: "-" if x is None else f"{x:.0f}"
    for r in range(len(ho)):
        cells = [fmt(runs[w][r] if r < len(runs[w]) else None) for w in probed]
        for w, k, _ in cols:
            v = d["workloads"][w]["summary"][k]["per_repeat"]
            cells.append(f"{v[r]:.2f}×" if r < len(v) else "-")
        print(f"| {r + 1} | {fmt(ho[r])} | " + " | ".join(cells) + " |")


def machine(d):
    m = d.get("machine", {})
    fam = f", family {m['cpu_family']} model {m['cpu_model_number']}" if "cpu_family" in m else ""
    avx = "" if "avx512" not in m else (", AVX-512" if m["avx512"] else ", no AVX-512")
    return f"{m.get('cpu_model')}{fam}{avx}, {m.get('logical_cores')} cores"


def spread(x):
    return "-" if not x else f"{x['median']:.2f}× [{x['min']:.2f}–{x['max']:.2f}]"


SUMMARY = [("chutelab_vs_lammps_1", "ChuteLab / LAMMPS, 1 core"), ("chutelab_speedup_1_to_2", "ChuteLab 1 → 2 threads"),
           ("lammps_speedup_1_to_2", "LAMMPS 1 → 2 processes"), ("chutelab_vs_lammps_2", "ChuteLab 2 thr / LAMMPS 2 proc")]


def side_by_side(paths):
    runs = [json.load(open(p)) for p in paths]
    names = [chr(ord("A") + k) for k in range(len(runs))]
    for n, d, p in zip(names, runs, paths):
        la = d.get("load_average", {})
        short = min(w.get("summary", {}).get("shortest_run_s", 0) for w in d["workloads"].values())
        print(f"- run {n} ({p}): {d.get('date')}, {d.get('repeats')} repeats, shortest timed run {short:.1f} s, "
              f"load average {la.get('start')} → {la.get('end')}, {d.get('total_wall_s', 0):.0f} s; {machine(d)}")
    print("\nMedian over the repeats of the ratio within one repeat [lowest–highest]:\n")
    print("| workload | figure | " + " | ".join(f"run {n}" for n in names) + " |")
    print("|---|---|" + "---|" * len(runs))
    for wname in runs[0]["workloads"]:
        for key, label in SUMMARY:
            cells = [spread(d["workloads"].get(wname, {}).get("summary", {}).get(key)) for d in runs]
            print(f"| {wname} | {label} | " + " | ".join(cells) + " |")
    print()
    print("| workload | KE check ChuteLab vs LAMMPS (max rel. diff.) | " + " | ".join(f"run {n}" for n in names) + " |")
    print("|---|---|" + "---|" * len(runs))
    for wname in runs[0]["workloads"]:
        checks = [d["workloads"].get(wname, {}).get("ke_check", {}).get("chutelab_vs_lammps") for d in runs]
        cells = [f"{k['max_rel_diff']:.1e}" if k else "-" for k in checks]  # a run without that workload: -
        print(f"| {wname} | over the first {runs[0]['settings'].get('ke_check_steps', 1000)} steps | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if len(sys.argv) == 2:
        main(sys.argv[1])
    else:
        side_by_side(sys.argv[1:])
