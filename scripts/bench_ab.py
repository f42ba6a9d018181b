#!/usr/bin/env python3
"""Old vs new ChuteLab binary, interleaved: bench-worker runs of the bench's scenes, each >= MIN s.
usage: scripts/bench_ab.py OLD NEW SCENE_DIR OUT.json [repeats] [min_s] [threads, e.g. 1,2] [workloads, comma-separated]
SCENE_DIR: the bench's work dir (its <workload>.toml files, written by `chutelab bench`)."""
import json, os, subprocess, sys, tempfile, time, statistics as st
old, new, sdir, out = sys.argv[1:5]
reps = int(sys.argv[5]) if len(sys.argv) > 5 else 5
min_s = float(sys.argv[6]) if len(sys.argv) > 6 else 10.0
threads = [int(t) for t in sys.argv[7].split(",")] if len(sys.argv) > 7 else [1, 2]
workloads = sys.argv[8].split(",") if len(sys.argv) > 8 else ["paper_h20_k0_100", "paper_h20_k0"]
env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_PROC_BIND="false")
tmp = tempfile.mkdtemp(prefix="chutelab-ab-")
def worker(exe, w, steps, t, tag):
    js = os.path.join(tmp, f"{tag}.json")
    subprocess.run([exe, "bench-worker", f"{sdir}/{w}.toml", "--steps", str(steps), "--ke-every", "200",
                    "--threads", str(t), "--json", js], check=True, env=env, stdout=subprocess.DEVNULL)
    j = json.load(open(js)); return j["wall_s"], j["grains"] * j["steps"] / j["wall_s"], j["ke"], j["grains"] * j["steps"] / j["cpu_s"]
res = {}
load0 = open("/proc/loadavg").read().split()[0]
steps = {}
for w in workloads:
    for t in threads:
        wall, _, _, _ = worker(new, w, 800, t, f"pilot-{w}-{t}")
        steps[(w, t)] = int((1.05 * min_s / wall * 800) // 200 + 1) * 200
for r in range(reps):
    for w in workloads:
        for t in threads:
            order = [("old", old), ("new", new)] if (r + t) % 2 == 0 else [("new", new), ("old", old)]
            for name, exe in order:
                wall, rate, ke, crate = worker(exe, w, steps[(w, t)], t, f"{w}-{t}-{name}-{r}")
                res.setdefault(f"{w}/{t}/{name}", []).append({"wall_s": wall, "rate": rate, "cpu_rate": crate, "ke": ke})
                print(f"[{r+1}/{reps}] {w} {t} thr {name}: {wall:.2f} s {rate/1e6:.3f} M p-steps/s, {crate/1e6:.3f} per CPU s", flush=True)
summary = {}
for w in workloads:
    for t in threads:
        o = res[f"{w}/{t}/old"]; n = res[f"{w}/{t}/new"]
        ratios = [b["rate"] / a["rate"] for a, b in zip(o, n)]
        cratios = [b["cpu_rate"] / a["cpu_rate"] for a, b in zip(o, n)]
        same = all(a["ke"] == b["ke"] for a, b in zip(o, n))
        summary[f"{w}/{t}"] = {"old_median": st.median(x["rate"] for x in o), "new_median": st.median(x["rate"] for x in n),
                                "new_over_old_median": st.median(ratios), "min": min(ratios), "max": max(ratios),
                                "cpu_new_over_old_median": st.median(cratios), "cpu_min": min(cratios), "cpu_max": max(cratios),
                                "same_ke_trace_bits": same, "steps": steps[(w, t)]}
        s = summary[f"{w}/{t}"]
        print(f"{w} {t} thr: old {s['old_median']/1e6:.3f} new {s['new_median']/1e6:.3f} M p-steps/s; new/old wall {s['new_over_old_median']:.3f} [{s['min']:.3f}-{s['max']:.3f}], CPU {s['cpu_new_over_old_median']:.3f} [{s['cpu_min']:.3f}-{s['cpu_max']:.3f}]; KE traces identical: {same}")
json.dump({"runs": res, "summary": summary, "load_start": load0, "load_end": open("/proc/loadavg").read().split()[0],
           "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}, open(out, "w"), indent=1)
