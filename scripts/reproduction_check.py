#!/usr/bin/env python3
"""Checks the paper's statements against the reproduction sweeps (docs/reproduction.md).

Usage: python3 scripts/reproduction_check.py SWEEPS_DIR [--costs] [--layout converged]
SWEEPS_DIR holds the output folders of the sweeps in scenes/reproduction/ (one folder per sweep
file, named after it: mu_effect/, profiles_theta/, ...), as `chutelab sweep FILE --out DIR/NAME`
writes them. With --layout converged it holds those of scenes/converged/ under their sweep names
(fig02-phase-diagram/, fig08-10-mu/, ...: `chutelab reproduce` and scripts/reproduce-long.sh).
Prints one markdown table row per statement: figure, statement, what was measured, verdict.
Verdicts are drawn only from runs that settled (adaptive runs whose relaxation reached its longest
duration and whose measured window did not pass the trend test either, `settled = not_relaxed`,
are left out and counted in a caveat row; `steady_measured` runs count). Standard library
only; it reads the sweeps' table.csv and each run's profiles.csv.
"""
import csv
import math
import os
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else "sweeps"  # then --costs: the cost table instead


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


# Folder (and row filter) of each sweep the statements read, per layout.
CONVERGED = "converged" in sys.argv[sys.argv.index("--layout") + 1:sys.argv.index("--layout") + 2] if "--layout" in sys.argv else False
# Each sweep's candidate folders, the first with a table.csv winning.
FOLDERS = {"phase_diagram": (["fig02-phase-diagram"], None), "profiles_theta": (["fig03-07a-theta"], None),
           "profiles_height": (["fig03-07b-height"], None), "profiles_stiffness": (["fig03-07c-stiffness"], None),
           # Figs. 8-9 from fresh starts (fig08-09_mu.toml); failing those, the 27.5° chain of Fig. 10
           "mu_effect": (["fig08-09-mu", "fig08-10-mu"], lambda r: num(r.get("theta_deg")) == 27.5),
           "mu_angles": (["fig08-10-mu"], lambda r: num(r.get("theta_deg")) != 27.5),
           "mu_effect_k0-10": (["fig08-10-mu-k0-10"], None)}
EXCLUDED = {}  # sweep -> points left out because they never settled


def folder(sweep):
    if not (CONVERGED and sweep in FOLDERS):
        return sweep
    names = FOLDERS[sweep][0]
    return next((n for n in names if os.path.exists(os.path.join(ROOT, n, "table.csv"))), names[0])


def table(sweep):
    p = os.path.join(ROOT, folder(sweep), "table.csv")
    if not os.path.exists(p):
        return []
    keep = FOLDERS[sweep][1] if CONVERGED and sweep in FOLDERS else None
    with open(p) as f:
        rows_ = [r for r in csv.DictReader(f) if r.get("status") == "ok" and (keep is None or keep(r))]
    EXCLUDED[sweep] = [r["point"] for r in rows_ if r.get("settled") == "not_relaxed"]
    return [r for r in rows_ if r.get("settled") != "not_relaxed"]


def profile(sweep, point):
    p = os.path.join(ROOT, folder(sweep), point, "profiles.csv")
    cols = {}
    if not os.path.exists(p):
        return cols
    with open(p) as f:
        for r in csv.DictReader(f):
            for k, v in r.items():
                cols.setdefault(k, []).append(num(v))
    return cols


def at(prof, col, z0, z1):
    """Mean of a profile column over z0 <= z < z1 (bins with data)."""
    vals = [v for z, v in zip(prof.get("z", []), prof.get(col, [])) if z0 <= z < z1 and not math.isnan(v)]
    return sum(vals) / len(vals) if vals else math.nan


def fmt(x, n=3):
    return "nan" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{n}g}"


rows = []


def state(fig, text, measured, ok):
    verdict = ok if isinstance(ok, str) else {True: "supported", False: "not supported", None: "undecided"}[ok]
    rows.append(f"| {fig} | {text} | {measured} | {verdict} |")


def by(rows_, key):
    return sorted(rows_, key=lambda r: num(r[key]))


def monotone(xs, sign):
    return all(sign * (b - a) >= 0 for a, b in zip(xs, xs[1:]))


# ---- Fig. 2: phase diagram ------------------------------------------------------------------
pd = table("phase_diagram")
if pd:
    ts = []
    p = os.path.join(ROOT, folder("phase_diagram"), "theta_stop.csv")
    if os.path.exists(p):
        with open(p) as f:
            ts = [(num(r["H"]), num(r["theta_stop"])) for r in csv.DictReader(f)]
    ts = [t for t in ts if not math.isnan(t[1])]
    flows = {}
    for r in pd:
        flows.setdefault(num(r["H"]), []).append((num(r["theta_deg"]), r.get("flow", "")))
    both = sum(1 for h, v in flows.items() if {"arrested"} & {f for _, f in v} and {f for _, f in v} - {"arrested"})
    state("2", "below θ_stop(H) no sustained flow, above it steady flow",
          f"{both} of {len(flows)} heights have both arrested and flowing points; θ_stop: " +
          ", ".join(f"H {fmt(h)}: {fmt(t)}°" for h, t in ts) + f"; {sum(1 for r in pd if r.get('flow') == 'undecided')} of {len(pd)} runs undecided",
          "undecided: most runs too short for the classifier" if sum(1 for r in pd if r.get("flow") == "undecided") > len(pd) / 2
          else (both >= len(flows) - 1 if flows else None))
    if len(ts) >= 3:
        th = [t for _, t in sorted(ts)]
        state("2", "θ_stop decreases as H grows (the boundary's shape)", "θ_stop from " + fmt(th[0]) + "° to " +
              fmt(th[-1]) + "°", monotone(th, -1))

# ---- Figs. 3-7 (a): theta sweep at H = 50 --------------------------------------------------
th = by(table("profiles_theta"), "theta_deg")
if th:
    profs = {r["point"]: profile("profiles_theta", r["point"]) for r in th}
    spread = []
    for r in th:
        pr, hm = profs[r["point"]], num(r["H_measured"])
        vals = [v for z, v in zip(pr["z"], pr["phi"]) if 5 <= z <= hm - 5]
        m = sum(vals) / len(vals)
        spread.append(math.sqrt(sum((v - m) ** 2 for v in vals) / len(vals)) / m)
    state("3a", "φ nearly constant in the bulk (H = 50)", "rms variation of φ over 5 d < z < H−5 d: " +
          ", ".join(f"{fmt(100 * s, 2)} %" for s in spread), max(spread) < 0.02)
    pb = [num(r["phi_bulk"]) for r in th]
    state("3a", "bulk φ decreases slightly as θ increases", "φ_bulk " + " → ".join(fmt(v, 4) for v in pb) +
          f" for θ = {th[0]['theta_deg']}–{th[-1]['theta_deg']}°", pb[-1] < pb[0])
    r2 = [num(r["bagnold.r2"]) for r in th]
    state("4a", "V_x well fitted by Bagnold's profile", "R² " + ", ".join(fmt(v, 4) for v in r2),
          min(r2) > 0.97)  # "well fitted": R² above 0.97 for every angle
    A = [num(r["bagnold.A"]) for r in th]
    state("4a", "A(θ) increases with θ", "A = " + ", ".join(fmt(v) for v in A), monotone(A, 1))
    tz = [num(r["T_max_z"]) for r in th]
    state("5a", "T has a maximum a few d above the base", "z(T_max) = " + ", ".join(fmt(v) for v in tz) + " d",
          all(0.5 <= v <= 8 for v in tz))
    zc = [num(r["averages.Zc"]) for r in th]
    state("6a", "Z_c lower at higher θ", "⟨Z_c⟩ " + " → ".join(fmt(v) for v in zc), monotone(zc, -1))
    dec = []
    for r in th:
        pr, hm = profs[r["point"]], num(r["H_measured"])
        dec.append((at(pr, "Zc", 2, 6), at(pr, "Zc", hm - 8, hm - 4)))
    state("6a", "Z_c decreases from the base towards the surface", "Z_c at 2–6 d vs 4–8 d below the surface: " +
          ", ".join(f"{fmt(a)}/{fmt(b)}" for a, b in dec), all(a > b for a, b in dec))
    chi = []
    for r in th:
        pr, hm = profs[r["point"]], num(r["H_measured"])
        chi.append((at(pr, "chi", 1, 5), at(pr, "chi", hm - 8, hm - 3)))
    state("7a", "χ increases from the base towards the surface", "χ at 1–5 d vs 3–8 d below the surface: " +
          ", ".join(f"{fmt(a)}/{fmt(b)}" for a, b in chi), all(a < b for a, b in chi))
    top = chi[-1][1]
    state("7a", "χ ≈ 0.6 near the surface at large θ", f"θ = {th[-1]['theta_deg']}°: χ = {fmt(top)} at 3–8 d below the surface",
          abs(top - 0.6) < 0.1)

# ---- Figs. 3-7 (b): height sweep at theta = 24 ---------------------------------------------
hs = by(table("profiles_height"), "H")
if hs:
    profs = {r["point"]: profile("profiles_height", r["point"]) for r in hs}
    pb = [num(r["phi_bulk"]) for r in hs]
    m = sum(pb) / len(pb)
    state("3b", "H does not alter the bulk φ", "φ_bulk = " + ", ".join(fmt(v, 4) for v in pb) +
          f" (spread {fmt(100 * (max(pb) - min(pb)) / m, 2)} %)", (max(pb) - min(pb)) / m < 0.01)
    def base_peak(r):  # z of the T maximum within 10 d of the base (not the surface rise)
        pr, hm = profs[r["point"]], num(r["H_measured"])
        pts = [(t, z) for z, t in zip(pr["z"], pr["T"]) if z < min(0.5 * hm, 10.0) and not math.isnan(t)]
        return max(pts)[1] if pts else math.nan
    tz = [base_peak(r) for r in hs]
    state("5b", "position of the T maximum near the base independent of H", "z of the maximum of T within 10 d of the base = " +
          ", ".join(fmt(v) for v in tz) + " d (summary's T_max_z: " + ", ".join(fmt(num(r["T_max_z"])) for r in hs) + ")",
          max(tz) - min(tz) < 2.0)
    T = [num(r["averages.T"]) for r in hs]
    state("5b", "T increases with H", "⟨T⟩ = " + ", ".join(fmt(v) for v in T), monotone(T, 1))
    z10 = [at(profs[r["point"]], "Zc", 8, 12) for r in hs]
    state("6b", "Z_c at a given height increases with H", "Z_c at z = 8–12 d: " + ", ".join(fmt(v) for v in z10),
          monotone(z10[1:], 1) if len(z10) > 2 else None)
    mid = [at(profs[r["point"]], "chi", 0.4 * num(r["H_measured"]), 0.6 * num(r["H_measured"])) for r in hs]
    mm = sum(mid) / len(mid)
    state("7b", "χ profiles collapse against z/H", "χ at z/H = 0.4–0.6: " + ", ".join(fmt(v) for v in mid) +
          f" (spread {fmt(100 * (max(mid) - min(mid)) / mm, 2)} %)", (max(mid) - min(mid)) / mm < 0.1)
    base = [at(profs[r["point"]], "chi", 0, 3) for r in hs]
    state("7b", "χ near the base does not depend on H", "χ at 0–3 d: " + ", ".join(fmt(v) for v in base),
          (max(base) - min(base)) < 0.05)

# ---- Figs. 3-7 (c): stiffness sweep at H = 20, theta = 24 ----------------------------------
ks = by(table("profiles_stiffness"), "k_n")  # soft to stiff
if ks:
    def vals(k):
        return [num(r[k]) for r in ks]
    def errs(k):
        return [num(r.get(k.replace("averages.", "averages_err."), "nan")) for r in ks]
    names = {5.6e4: "k0/100", 5.6e5: "k0/10", 5.6e6: "k0", 5.6e3: "k0/1000"}
    lab = ", ".join(names.get(num(r["k_n"]), r["k_n"]) for r in ks)
    phi, phie = vals("averages.phi"), errs("averages.phi")
    state("3c", "φ essentially insensitive to k_n", f"⟨φ⟩ ({lab}) = " +
          ", ".join(f"{fmt(v, 4)}±{fmt(e, 1)}" for v, e in zip(phi, phie)),
          (max(phi) - min(phi)) / phi[-1] < 0.02)
    for key, name, fig in [("averages.vx", "V_x", "4c"), ("averages.T", "T", "5c"), ("averages.Zc", "Z_c", "6c")]:
        v = vals(key)
        state(fig, f"softer grains: larger {name}", f"⟨{name}⟩ ({lab}) = " + ", ".join(fmt(x) for x in v),
              monotone(v, -1))
    c = vals("averages.chi")
    state("7c", "softer grains: smaller χ", f"⟨χ⟩ ({lab}) = " + ", ".join(fmt(x) for x in c), monotone(c, 1))

# ---- Figs. 8-10: friction ------------------------------------------------------------------
mu = by(table("mu_effect"), "mu")
if mu:
    ms = [num(r["mu"]) for r in mu]

    def series(k):
        return [num(r[k]) for r in mu], [num(r[k.replace("averages.", "averages_err.")]) for r in mu]

    def min_rise(k):
        v, e = series(k)
        i = min(range(len(v)), key=lambda j: v[j])
        after = max(v[i:])
        j = v.index(after)
        rise = after - v[i]
        sig = math.hypot(e[i], e[j])
        return v, e, i, rise, sig

    for key, name, fig in [("averages.vx", "⟨V_x⟩", "8b"), ("averages.T", "⟨T⟩", "8c")]:
        v, e, i, rise, sig = min_rise(key)
        txt = ", ".join(f"{fmt(m, 2)}: {fmt(x)}±{fmt(s, 1)}" for m, x, s in zip(ms, v, e))
        state(fig, f"{name} lowest near μ = 0.5 and rising beyond", f"{txt}; minimum at μ = {fmt(ms[i], 2)}, rise after it "
              f"{fmt(rise)} = {fmt(rise / sig if sig > 0 else math.nan, 2)} σ",
              ("supported" if 0.3 <= ms[i] <= 0.7 else f"partly: non-monotonic, but the minimum is at μ = {fmt(ms[i], 2)}")
              if rise > 2 * sig and i < len(v) - 1 else False)
    v, e = series("averages.phi")
    state("8a", "φ weakly dependent on μ up to 0.5, decreasing above", "⟨φ⟩ = " +
          ", ".join(f"{fmt(m, 2)}: {fmt(x, 4)}" for m, x in zip(ms, v)),
          v[ms.index(1.0)] < v[ms.index(0.5)] if 1.0 in ms and 0.5 in ms else None)
    v, e = series("averages.Zc")
    i = max(range(len(v)), key=lambda j: v[j])
    state("9a", "Z_c increases with μ up to 0.5, then decreases", "⟨Z_c⟩ = " +
          ", ".join(f"{fmt(m, 2)}: {fmt(x)}" for m, x in zip(ms, v)) + f"; maximum at μ = {fmt(ms[i], 2)}",
          0.3 <= ms[i] <= 0.7 and i < len(v) - 1)
    v, e = series("averages.chi")
    state("9b", "χ decreases monotonically with μ", "⟨χ⟩ = " + ", ".join(f"{fmt(m, 2)}: {fmt(x)}" for m, x in zip(ms, v)),
          monotone(v, -1))
    z = [num(r["averages.zeta"]) for r in mu]
    i = max(range(len(z)), key=lambda j: z[j])
    zm = max(z)
    state("10", "ζ = ⟨χ⟩⟨Z_c⟩ is non-monotonic in μ (θ = 27.5°)", "ζ/ζ_max = " +
          ", ".join(f"{fmt(m, 2)}: {fmt(x / zm, 2)}" for m, x in zip(ms, z)) + f"; maximum at μ = {fmt(ms[i], 2)}",
          0 < i < len(z) - 1)
    for r_ in [table("mu_angles")]:
        angles = {}
        for r in r_:
            angles.setdefault(num(r["theta_deg"]), []).append((num(r["mu"]), num(r["averages.zeta"])))
        for a, pts in sorted(angles.items()):
            pts.sort()
            zz = [p[1] for p in pts]
            i = max(range(len(zz)), key=lambda j: zz[j])
            state("10", f"ζ non-monotonic in μ at θ = {fmt(a)}°", "ζ/ζ_max = " +
                  ", ".join(f"{fmt(m, 2)}: {fmt(x / max(zz), 2)}" for m, x in pts), 0 < i < len(zz) - 1)
    sl = [num(r["dissipation.sliding"]) for r in mu]
    nm = [num(r["dissipation.normal"]) for r in mu]
    proxy = [m * num(r["averages.zeta"]) for m, r in zip(ms, mu)]
    share = [s / (s + n) for s, n in zip(sl, nm)]
    isl, ipr = max(range(len(sl)), key=lambda j: sl[j]), max(range(len(proxy)), key=lambda j: proxy[j])
    state("10 (issue 10)", "μ⟨χ⟩⟨Z_c⟩ tracks the measured sliding dissipation",
          "sliding share of dissipation = " + ", ".join(f"{fmt(m, 2)}: {fmt(100 * s, 2)} %" for m, s in zip(ms, share)) +
          f"; maximum of the measured sliding dissipation at μ = {fmt(ms[isl], 2)}, of μζ at μ = {fmt(ms[ipr], 2)}",
          abs(ms[isl] - ms[ipr]) <= 0.2)
    ish = max(range(len(share)), key=lambda j: share[j])
    state("10 (issue 10)", "the relative importance of frictional sliding falls at large μ",
          f"the sliding share of the dissipation peaks at μ = {fmt(ms[ish], 2)} ({fmt(100 * share[ish], 2)} %) and falls to "
          f"{fmt(100 * share[-1], 2)} % at μ = {fmt(ms[-1], 2)}", 0 < ish < len(share) - 1 and share[-1] < share[ish])
    acc = sum(1 for r in mu if r.get("regime") == "accelerating")
    if acc:
        rows.append(f"| 8–10 | (caveat) | {acc} of {len(mu)} μ runs were still classified accelerating in their averaging window: the "
                    "gravity power exceeds the measured dissipation by the growth of kinetic energy | — |")

# ---- cost of each sweep (docs/reproduction.md's wall-time table) ---------------------------
RATE, K_REF, EXPONENT = 20.7e6, 5.6e4, 0.086  # the engine's single-core rate (src/studies/sweep/sweep_plan.hpp)
costs = []
for sweep, fig in [("phase_diagram", "Fig. 2"), ("profiles_theta", "Figs. 3-7 (a)"), ("profiles_height", "Figs. 3-7 (b)"),
                   ("profiles_stiffness", "Figs. 3-7 (c)"), ("mu_effect", "Figs. 8-9, 10"), ("mu_angles", "Fig. 10")]:
    if CONVERGED and sweep == "mu_angles":
        continue  # the same folder as mu_effect
    p = os.path.join(ROOT, folder(sweep), "table.csv")
    if not os.path.exists(p):
        continue
    with open(p) as f:
        all_rows = list(csv.DictReader(f))
    wall = cpu = 0.0
    regimes = {}
    for r in all_rows:
        w, rate = num(r.get("wall_s")), num(r.get("particle_steps_per_s"))
        if math.isnan(w) or math.isnan(rate):
            continue
        wall += w
        cpu += w * rate / (RATE * (num(r["k_n"]) / K_REF) ** EXPONENT)
        key = r.get("regime") or r.get("flow") or r.get("status")
        regimes[key] = regimes.get(key, 0) + 1
    ok = sum(1 for r in all_rows if r.get("status") == "ok")
    costs.append(f"| {fig} | `{folder(sweep) if CONVERGED else 'scenes/reproduction/' + sweep + '.toml'}` | {ok} of {len(all_rows)} | {fmt(wall / 60, 3)} min (sum over runs) "
                 f"| {fmt(cpu / 60, 2)} min | " + ", ".join(f"{v} {k}" for k, v in sorted(regimes.items())) + " |")
if "--costs" in sys.argv:
    print("\n".join(costs))
    sys.exit(0)

# ---- at k0/10: where the μ-paradox minimum sits for stiffer grains ----------------------------
mk = by(table("mu_effect_k0-10"), "mu")
if mk:
    for key, name, fig in [("averages.vx", "⟨V_x⟩", "8b (k0/10)"), ("averages.T", "⟨T⟩", "8c (k0/10)")]:
        ms_ = [num(r["mu"]) for r in mk]
        v = [num(r[key]) for r in mk]
        e = [num(r[key.replace("averages.", "averages_err.")]) for r in mk]
        i = min(range(len(v)), key=lambda j: v[j])
        after = max(v[i:])
        j = v.index(after)
        sig = math.hypot(e[i], e[j])
        state(fig, f"{name} lowest near μ = 0.5 and rising beyond (stiffer grains)",
              ", ".join(f"{fmt(m, 2)}: {fmt(x)}±{fmt(s_, 1)}" for m, x, s_ in zip(ms_, v, e)) +
              f"; minimum at μ = {fmt(ms_[i], 2)}, rise after it {fmt(after - v[i])} = {fmt((after - v[i]) / sig if sig > 0 else math.nan, 2)} σ",
              ("supported" if 0.3 <= ms_[i] <= 0.7 else f"partly: the minimum is at μ = {fmt(ms_[i], 2)}")
              if after - v[i] > 2 * sig and i < len(v) - 1 else False)

for sweep, pts in EXCLUDED.items():
    if pts:
        rows.append(f"| {sweep} | (excluded) | {len(pts)} run(s) never relaxed within their longest relaxation nor showed a steady measured window, and are left out of "
                    f"every verdict: {', '.join(pts)} | — |")

print("| fig. | the paper says | this reproduction measured | verdict |")
print("|---|---|---|---|")
print("\n".join(rows))
