#!/usr/bin/env python3
"""Binaries side by side on the bench's paper workloads, by per-thread CPU time per step.
usage: scripts/profile_ab.py SCENE_DIR STEPS REPEATS BIN[:LABEL] ...   (env THREADS=1,2)
SCENE_DIR: the bench's work dir (its <workload>.toml files, written by `chutelab bench`).
Each run is a `bench-worker` with CHUTELAB_STEP_PROFILE=1; the binaries alternate, their order
reversed from repeat to repeat. Prints the medians (and minima) over the repeats, per step and
thread, of the CPU time (CLOCK_THREAD_CPUTIME_ID) of the kernel, of the update of the grains the
thread alone reaches and of its halo share: the work, whatever else the machine runs. The
busier thread's CPU ("max-thread") is what a step waits for on free cores."""
import json, os, subprocess, sys, tempfile, statistics as st
sdir, steps, reps, bins = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
threads = [int(x) for x in os.environ.get("THREADS", "1,2").split(",")]
env = dict(os.environ, OMP_WAIT_POLICY="passive", CHUTELAB_STEP_PROFILE="1")
tmp = tempfile.mkdtemp(prefix="chutelab-prof-")
res = {}
for r in range(reps):
    for w in ["paper_h20_k0_100", "paper_h20_k0"]:
        for t in threads:
            for b in (bins if r % 2 == 0 else bins[::-1]):
                exe, _, lab = b.partition(":")
                lab = lab or exe
                js = os.path.join(tmp, "run.json")
                subprocess.run([exe, "bench-worker", f"{sdir}/{w}.toml", "--steps", str(steps), "--ke-every", "200",
                                "--threads", str(t), "--json", js], check=True, env=env, stdout=subprocess.DEVNULL)
                j = json.load(open(js))
                th = j["step_profile"]["threads"]
                us = lambda x, k: x.get(k, 0.0) / x["steps"] * 1e6
                res.setdefault((w, t, lab), []).append({
                    "cpu": [us(x, "cpu_force_s") + us(x, "cpu_update_s") + us(x, "cpu_halo_s") for x in th],
                    "force": [us(x, "cpu_force_s") for x in th], "halo": [us(x, "cpu_halo_s") for x in th],
                    "halo_grains": [x.get("halo_grains", 0) / x["steps"] for x in th], "ke_last": j["ke"][-1]})
    print(f"repeat {r + 1}/{reps}, load {open('/proc/loadavg').read().split()[0]}", file=sys.stderr, flush=True)
print("workload          thr label        max-thread (min)   all threads   per thread: kernel / halo share / halo grains")
for (w, t, lab), L in sorted(res.items()):
    med = lambda f: st.median(f(x) for x in L)
    per = "  ".join(f"t{k} {med(lambda x: x['force'][k]):6.1f} / {med(lambda x: x['halo'][k]):4.1f} / {med(lambda x: x['halo_grains'][k]):5.0f}"
                    for k in range(len(L[0]["cpu"])))
    print(f"{w:17s} {t:3d} {lab:12s} {med(lambda x: max(x['cpu'])):7.1f} ({min(max(x['cpu']) for x in L):6.1f})"
          f"   {med(lambda x: sum(x['cpu'])):7.1f}     {per}")
