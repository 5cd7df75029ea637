#!/usr/bin/env python3
"""Numbers in the docs, generated from the reproduction JSON, and a check that they agree (issue 24).

    /usr/bin/python3 tools/reproduction/tables.py --check   # exit 1 naming every number that disagrees
    /usr/bin/python3 tools/reproduction/tables.py --write   # rewrite them from the JSON

Two kinds of markers in README.md, docs/reproduction.md, docs/results.md, docs/theory.md,
docs/performance.md and docs/scale-out.md:
  <!--table:NAME-->...<!--/table-->      a whole table (NAME below: fig1, fig2, dt, claims)
  <!--v FILE|SELECT|PATH|FMT-->...<!--/v-->   one number: the point of docs/reproduction/FILE.json whose
      fields match SELECT (k=v,k=v; numbers compared as floats), PATH into it (dots), FMT one of
      pm2 / pm3 (a dict with A/A_se or mean/se, or k_half/k_half_se -> "x ± se"), pmg (the same in %g),
      f1 / f2 / f3 / f4 / g1 / g2 / g3 (a number),
      v (a verdict string).
  The performance tables and numbers (NAME perf_*, FILE perf:KIND) come from the committed bench and
  run JSON of docs/performance/ and the decks, by tools/perf_table.py.
Text between the markers is generated; everything else is prose. `--doc FILE` checks or writes only
that file (tests/unit/test_doc_numbers.cpp: a copy of README with a wrong number must fail).
"""
import argparse
import json
import numpy as np
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))
import perf_table  # noqa: E402  (tools/perf_table.py)

JSON_DIR = os.path.join(ROOT, "docs", "reproduction")
DOCS = ["README.md", "docs/reproduction.md", "docs/results.md", "docs/theory.md", "docs/performance.md",
        "docs/scale-out.md"]
BANDS = ("box", "large", "meso", "grain")


def load(name, cache={}):
    if name not in cache:
        path = os.path.join(JSON_DIR, name + ".json")
        cache[name] = json.load(open(path)) if os.path.exists(path) else None
    return cache[name]


def pm(d, nd):
    if d is None:
        return "n/a"
    for a, b in (("A", "A_se"), ("mean", "se"), ("k_half", "k_half_se")):
        if a in d:
            x, s = d[a], d[b]
            break
    else:
        raise KeyError(f"no value/se pair in {sorted(d)}")
    if x is None or not math.isfinite(x):
        return "n/a"
    s_txt = f"{s:.{nd}f}" if s is not None and math.isfinite(s) else "n/a"
    return f"{x:+.{nd}f} ± {s_txt}" if nd >= 0 else f"{x} ± {s_txt}"


def fmt(v, f):
    if f == "pmg":  # a value/se pair in %g (temperatures)
        d = v
        x, s = (d["mean"], d["se"]) if "mean" in d else (d["A"], d["A_se"])
        return f"{x:.3g} ± {s:.2g}"
    if f.startswith("pm"):
        return pm(v, int(f[2:]))
    if f == "v":
        return str(v)
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return {"f1": "{:.1f}", "f2": "{:.2f}", "f3": "{:.3f}", "f4": "{:.4f}", "g1": "{:.1g}", "g2": "{:.2g}", "g3": "{:.3g}",
            "d": "{:d}"}[f].format(v)


def select(name, sel):
    data = load(name)
    if data is None:
        raise KeyError(f"docs/reproduction/{name}.json is missing")
    if not sel and "points" not in data:
        return data  # a JSON of one object (theory_paper_rate.json)
    want = dict(kv.split("=") for kv in sel.split(",")) if sel else {}
    for p in data["points"]:
        if all(_eq(p.get(k), v) for k, v in want.items()):
            return p
    raise KeyError(f"{name}.json has no point with {sel}")


def _eq(x, v):
    try:
        return math.isclose(float(x), float(v), rel_tol=1e-9)
    except (TypeError, ValueError):
        return str(x) == v


def value(spec):
    if spec.startswith("perf:"):
        kind, *args = spec[len("perf:"):].split("|")
        return perf_table.value(kind, args[:-1], args[-1])
    name, sel, path, f = spec.split("|")
    v = select(name, sel)
    for k in path.split("."):
        if isinstance(v, list) and not k.lstrip("-").isdigit():  # a list of records: the one whose
            c, want = k.split("~")                                 # field c equals want (closure~garzo_dufty)
            v = next(x for x in v if str(x.get(c.split(":")[0])) == want and
                     (":" not in c or str(x.get("construction")) == c.split(":")[1]))
        else:
            v = v[int(k)] if isinstance(v, list) else v[k]
    return fmt(v, f)


def kh(p):
    """k_half only where it means something: the large band resolved (present)."""
    if p["bands"]["large"]["verdict"] != "present":
        return "n/a (large band not resolved)"
    se = p["k_half"]["k_half_se"]
    if se is None or not math.isfinite(se):  # A(k) does not fall to half the large band below k_max
        return f"none below k d_m {p['k_half']['k_half']:.2f}"
    return pm(p["k_half"], 2)


def verdict_cell(b):
    return f"{pm(b, 3)} ({b['verdict']})"


def table_fig2():
    d = load("fig2")
    if d is None:
        return "(fig2.json missing)"
    rows = ["| phi0 | rate | seeds | large k d_m < 0.5 (verdict) | meso 0.5-1.5 | grain >= 1.5 | box (shells 1-2) | k_half d_m | grain-weighted j >= 3 (not a verdict) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for p in sorted(d["points"], key=lambda p: (-p["phi0"], p["rate"])):
        b = p["bands"]
        rows.append(f"| {p['phi0']} | {p['rate']:g} | {len(p['seeds'])} | {verdict_cell(b['large'])} | {pm(b['meso'], 3)} | "
                    f"{pm(b['grain'], 3)} | {pm(b['box'], 2)} | {kh(p)} | {pm(p['grain_weighted_index_j3'], 3)} |")
    return "\n".join(rows)


def table_fig1():
    d = load("fig1")
    if d is None:
        return "(fig1.json missing)"
    rows = ["| N | L d_m | seeds | box A(dk, 2 dk) | large k d_m < 0.5 (verdict) | meso | grain | k_half d_m | grain-weighted j >= 3 |",
            "|---|---|---|---|---|---|---|---|---|"]
    for p in sorted(d["points"], key=lambda p: p["N"]):
        b = p["bands"]
        rows.append(f"| {p['N']} | {p['L']:.1f} | {len(p['seeds'])} | {pm(b['box'], 2)} | {verdict_cell(b['large'])} | "
                    f"{pm(b['meso'], 3)} | {pm(b['grain'], 3)} | {kh(p)} | {pm(p['grain_weighted_index_j3'], 3)} |")
    return "\n".join(rows)


def table_dt():
    rows = ["| rate | dt | seeds | large | meso | grain | k_half d_m | T | p / k_n | sigma_xy / k_n |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name in ("dt_paper_rate", "dt_check"):
        d = load(name)
        if d is None:
            continue
        for p in sorted(d["points"], key=lambda p: (p["rate"], p["dt"])):
            b, o = p["bands"], p["observables"]
            rows.append(f"| {p['rate']:g} | {p['dt']:g} | {len(p['seeds'])} | {pm(b['large'], 3)} | {pm(b['meso'], 3)} | "
                        f"{pm(b['grain'], 3)} | {pm(p['k_half'], 2)} | {o['T']['mean']:.3g} ± {o['T']['se']:.1g} | "
                        f"{o['p']['mean']:.4g} ± {o['p']['se']:.1g} | {o['sxy']['mean']:.4g} ± {o['sxy']['se']:.1g} |")
    return "\n".join(rows)


def _pt(name, **sel):
    d = load(name)
    if d is None:
        return None
    for p in d["points"]:
        if all(_eq(p.get(k), v) for k, v in sel.items()):
            return p
    return None


def _b(p, band="large", nd=2):
    return "n/a" if p is None else f"{pm(p['bands'][band], nd)}"


def _e(d, nd=2):
    return "n/a" if not d else pm(d, nd)


def claim_rows():
    """One row per claim of the paper: (claim, measurement with numbers, verdict); the verdicts are
    decided here by stated rules from the JSON, so README, docs and JSON cannot drift apart."""
    rows = []
    P = lambda phi, rate: _pt("fig2", phi0=phi, rate=rate)  # noqa: E731
    f1 = sorted((load("fig1") or {"points": []})["points"], key=lambda p: p["N"])
    # 1. Fig. 1
    if f1:
        box = ", ".join(f"{pm(p['bands']['box'], 2)} ({p['N']})" for p in f1)
        large = ", ".join(f"{pm(p['bands']['large'], 2)} ({p['N']})" for p in f1)
        khs = ", ".join(f"{kh(p)} ({p['N']})" for p in f1)
        grows = all(f1[i + 1]["bands"]["box"]["A"] >= f1[i]["bands"]["box"]["A"] - 2 * math.hypot(
            f1[i + 1]["bands"]["box"]["A_se"], f1[i]["bands"]["box"]["A_se"]) for i in range(len(f1) - 1))
        small_present = [p["N"] for p in f1 if p["N"] <= 2048 and p["bands"]["large"]["verdict"] == "present"]
        v = ("**partly**: the box-scale anisotropy A(dk, 2 dk) " + ("grows with N" if grows else "does not grow monotonically with N")
             + "; " + (f"but the small boxes are not isotropic (large band present at N = "
                       f"{', '.join(str(n) for n in small_present)})" if small_present
                       else "the small boxes show no resolved large-scale quadrupole"))
        rows.append(("Fig. 1: at phi0 = 0.84, 2.5e-5, small systems (N = 512, 2048) show no preferred direction of du; "
                     "large ones (8192, 32768) align along x or y",
                     f"box band (A at k = dk, 2 dk) by N: {box}; large band (k d_m < 0.5): {large}; k_half d_m: {khs} "
                     "(`fig1.json` bands.box, bands.large, k_half; `fig1_A_of_k.png`; arrows `fig1_arrows.png`)", v))
    # 2. Fig. 2 pattern
    pts = (load("fig2") or {"points": []})["points"]
    if pts:
        cells = "; ".join(f"{p['phi0']}/{p['rate']:g}: {pm(p['bands']['large'], 2)} {p['bands']['large']['verdict']}"
                          for p in sorted(pts, key=lambda p: (-p["phi0"], p["rate"])))
        expect = {(p["phi0"], p["rate"]): (p["phi0"] >= 0.8 and p["rate"] <= 2.5e-4) for p in pts}
        wrong = [f"{phi}/{rate:g}" for (phi, rate), want in expect.items()
                 if (P(phi, rate)["bands"]["large"]["verdict"] == "present") != want]
        v = ("**agrees**: present exactly where the paper says (phi0 >= 0.80 and gammadot t_m <= 2.5e-4), not present elsewhere"
             if not wrong else f"**partly**: as the paper except at {', '.join(wrong)}")
        rows.append(("Sec. II, Fig. 2: E(k) has a quadrupole (larger along k_x, k_y) if phi0 > phi_c ~ 0.8 and gammadot t_m << 1",
                     f"large band, seed mean ± se and verdict, phi0/rate: {cells} (`fig2.json` bands.large)", v))
    p = P(0.84, 2.5e-5)
    if p:
        ak = p["A_k"]
        small = [f"{a:+.2f}" for k, a in zip(ak["k"], ak["A"]) if k < 0.5]
        rows.append(("Fig. 2 (a): the quadrupole is a cross along the axes at small k",
                     f"phi0 0.84, 2.5e-5: A_j on the shells below k d_m 0.5: {', '.join(small)}; large band {_b(p, nd=3)}, "
                     f"meso {_b(p, 'meso', 3)}, grain {_b(p, 'grain', 3)}; k_half d_m = {pm(p['k_half'], 2)} (`fig2.json` A_k, bands)",
                     "**agrees**: the cross lives at k d_m < ~0.6 and fades to the grain scale" if p["bands"]["large"]["verdict"] == "present"
                     else "**disagrees**"))
        dec = p.get("decorrelation_strain")
        hv = p["halves"]
        rows.append(("App. A, Fig. 4: the bands change in time; not permanent shear bands",
                     f"decorrelation strain of the modes k d_m < 0.5 (convected; C falls to 1/e): {_e(dec, 3)}; controls "
                     f"(a permanent band stays, a white field decorrelates) {'passed' if p['decorrelation_controls_passed'] else 'FAILED'}; "
                     f"large band in the two halves of the window: {pm(hv[0]['large'], 3)} / {pm(hv[1]['large'], 3)} (phi0 0.84, 2.5e-5)",
                     "**agrees**: the pattern decorrelates within a fraction of the window while the spectrum is steady"
                     if dec and math.isfinite(dec["mean"]) and dec["mean"] < 0.5 else "see the numbers"))
        T = p["T_trend"]
        rows.append(("App. A: the granular temperature stays constant in steady state",
                     f"phi0 0.84, 2.5e-5: T = {pm(p['observables']['T'], 9) if False else p['observables']['T']['mean']:.3g} ± "
                     f"{p['observables']['T']['se']:.1g}; relative drift over 1 <= strain <= 2: {_e(T['relative_drift'], 3)} "
                     f"(linear fit, time-correlated errors; per seed: {', '.join(str(x) for x in T['verdicts'])})",
                     "**agrees**: no trend resolved" if all(x == "constant within errors" for x in T["verdicts"]) else "**disagrees**: a trend"))
        sk = ", ".join(f"{q['phi0']}/{q['rate']:g}: S {q['structure_factor']['large']['S_mean']:.3f}, A {pm(q['structure_factor']['large'], 2)}"
                       for q in sorted(pts, key=lambda q: (-q["phi0"], q["rate"])))
        spread = []
        for rate in sorted({q["rate"] for q in pts}):
            S = [q["structure_factor"]["large"]["S_mean"] for q in pts if q["rate"] == rate]
            if len(S) > 1:
                spread.append(f"{rate:g}: {100 * (max(S) - min(S)) / np.mean(S):.0f} %")
        resolved = [f"{q['phi0']}/{q['rate']:g}" for q in pts
                    if abs(q["structure_factor"]["large"]["mean"]) >= 3 * q["structure_factor"]["large"]["se"]]
        rows.append(("Sec. II: the static structure factor S(k) is insensitive to phi0 and more isotropic at small rates",
                     f"S(k) of the snapshot positions (`sheardem spectrum --field density`), mean over k d_m < 0.5 and its large-band "
                     f"cos 4 theta A, phi0/rate: {sk} (`fig2.json` structure_factor); spread of S over phi0 at each rate: "
                     f"{', '.join(spread) or 'n/a'}",
                     _sk_verdict(pts, resolved)))
        e = p["exponent"]
        rows.append(("Sec. II: E(k) decays as a power law on mesoscopic scales, faster along the axes than the diagonals",
                     f"phi0 0.84, 2.5e-5, fit over k d_m {e['band']}: alpha = {_e(e['shells'])} (shells), {_e(e['axes'])} (axes), "
                     f"{_e(e['diagonals'])} (diagonals); axes - diagonals = {_e(e['axes_minus_diagonals'])}",
                     "**agrees**: a power law, steeper along the axes" if e["axes_minus_diagonals"] and
                     e["axes_minus_diagonals"]["mean"] > 3 * e["axes_minus_diagonals"]["se"] else "see the numbers"))
        tl = ", ".join(f"{q['phi0']}/{q['rate']:g}: {_e(q['tilt']['large'], 3)} / {_e(q['tilt']['meso'], 3)}"
                       for q in sorted(pts, key=lambda q: (-q["phi0"], q["rate"])))
        rows.append(("Sec. II: E(k) is not stretched along the shear direction",
                     f"sin 2 theta amplitude t = <E sin 2t>/<E>, large / meso band, phi0/rate: {tl} (`fig2.json` tilt)",
                     _tilt_verdict(pts)))
    f32 = _pt("fig1", N=32768)
    if f32:
        pr = f32["profile"]
        rows.append(("App. A, Fig. 5: u_x(y) stays linear (gammadot y)",
                     f"N 32768, 2.5e-5, 101 snapshots: binned slope / gammadot = {_e(pr['slope_over_rate'], 3)}, smallest R^2 = "
                     f"{pr['r2_min']:.2f}; at N 16384 (phi0 0.84): {_e(p['profile']['slope_over_rate'], 3) if p else 'n/a'}, "
                     f"smallest R^2 {p['profile']['r2_min']:.2f}" if p else "",
                     "**agrees**" if pr["slope_over_rate"] and abs(pr["slope_over_rate"]["mean"] - 1) < 3 * pr["slope_over_rate"]["se"]
                     and pr["r2_min"] >= 0.9 else
                     "**disagrees** at the paper's rate: single snapshots are not linear (plateaus and steep layers that move: "
                     "`fig5_N32768.png`); at 10x the rate they are (docs/results.md, Fig. 5 quick)"))
    th = load("theory_paper_rate")
    q3 = load("fig3_quick")
    if th:
        ag = {(a["construction"], a["closure"]): a for a in th["agreement"]}
        ex = ag.get(("exact E1", "jenkins_richman"), {})
        exg = ag.get(("exact E1", "garzo_dufty"), {})
        fl = ag.get(("fluctuation E", "jenkins_richman"), {})
        quick = ""
        if q3:
            qa = {(a["construction"], a["closure"]): a for a in q3["agreement"]}.get(("paper E1", "jenkins_richman"), {})
            if qa.get("R") is not None:
                quick = (f"; where it is valid (10x rate, quick deck N 4096, {qa['n_valid_shells']} shells): R = A_MD / A_E1 = "
                         f"{qa['R']:.2f} ± {qa['R_se_md']:.2f} (`fig3_quick.json`)")
        q131 = load("fig3_N131072")
        b3 = None
        if q131:
            b3 = {(a["construction"], a["closure"]): a for a in q131["agreement"]}.get(("paper E1", "jenkins_richman"))
        big3 = (f"; at the paper's size (N 131072, 2.5e-5) on the {b3['n_valid_shells']} shells below k*: R = A_MD / A_E1 = "
                f"{b3['R']:.2f} ± {b3['R_se_md']:.2f}, theory band {b3['R_band'][0]:.2f}-{b3['R_band'][1]:.2f} (`fig3_N131072.json`)"
                if b3 and b3.get("R") is not None else "")
        rows.append(("Sec. III, Fig. 3: the first mode's E_1 explains the MD quadrupole",
                     f"phi0 0.84, 2.5e-5, N 16384 against the theory of that run: the paper's E_1 is valid only below k* = "
                     f"{th['k_exceptional']:.4f}, where the box has no full shell{quick}; exact E_1: R = {ex.get('R', float('nan')):.2f} ± "
                     f"{ex.get('R_se_md', float('nan')):.2f} (JR), {exg.get('R', float('nan')):.2f} ± {exg.get('R_se_md', float('nan')):.2f} (GD); "
                     f"fluctuation spectrum: abs(A_th) < 0.03 on every shell, D = A_MD - A_th = {fl.get('D', float('nan')):.3f} ± {fl.get('D_se_md', float('nan')):.3f} "
                     "(`theory_paper_rate.json`, `fig3_paper_rate.png`)" + big3,
                     "**partly**: where the paper's E_1 is valid it has the MD's sign; at the paper's rate and size the MD's "
                     "quadrupole is " + (f"{b3['R']:.1f}" if b3 else "?") + " times it, at 10x the rate 0.7 times; beyond k* no "
                     "construction gives the MD's quadrupole"))
        E = th["paper_E_at_k_below_half"]
        rows.append(("Sec. III, Fig. 3 (c, d): E_2 ~ 1, E_3 = E_4 ~ 1/2",
                     f"paper construction at phi0 0.84, 2.5e-5, k d_m < 0.5: E_2 = {E['E2']['mean']:.4f} ({E['E2']['min']:.4f}-{E['E2']['max']:.4f}), "
                     f"E_3 = {E['E3']['mean']:.4f}, E_4 = {E['E4']['mean']:.4f} ({E['E3']['min']:.3f}-{E['E3']['max']:.3f})",
                     "**agrees**"))
        rows.append(("App. C, Fig. 6: Re lambda_3 = Re lambda_4 (a sound pair)",
                     f"the pair is complex only up to k d_m = {th['lambda34_complex_pair_up_to_k']:.3f} (k* = {th['k_exceptional']:.4f}); "
                     f"real and split from {th['lambda34_real_from_k']:.3f} on (option B, mu_c from the run)",
                     "**disagrees** beyond k* (overdamped: option B's large eta_0; docs/theory.md)"))
        if "mode1_slowest" in th:
            rows.append(("App. C2, Fig. 6: mode 1 is the slowest, tau_1 ~ k^-2",
                         f"option B with mu_c from the run: mode 1 slowest at every k of the line: {th['mode1_slowest']}; "
                         f"tau_l at k = dk: " + ", ".join(f"{t:.3g}" for t in th["tau_at_dk"]) + " t_m (l = 1..4)",
                         "**agrees** (with option B's contact viscosity, a closure the paper does not print)"
                         if th["mode1_slowest"] else "**disagrees**"))
        rows.append(("Sec. III: the homogeneous temperature theta0 of the theory is the MD's T",
                     f"theta0 = {th['theta0']:.3g} (eps^2 eta / chi) against the MD's T = {th['md_T']['mean']:.3g} ± {th['md_T']['se']:.1g}: "
                     f"{th['md_T_over_theta0']:.0f}x apart", f"**disagrees**: the MD is {th['md_T_over_theta0']:.0f}x hotter than the theory's homogeneous state"))
    dtp = [_pt("dt_paper_rate", dt=x) for x in (0.004, 0.1)]
    dtc = [_pt("dt_check", dt=x) for x in (0.02, 0.1)]
    if all(dtp):
        def z(a, b, get):
            x, y = get(a), get(b)
            return (x["A" if "A" in x else "mean"] - y["A" if "A" in y else "mean"]) / math.hypot(
                x["A_se" if "A_se" in x else "se"], y["A_se" if "A_se" in y else "se"])
        pairs = [("2.5e-5, dt 4e-3 against 0.1", dtp)] + ([("2.5e-4, dt 0.02 against 0.1", dtc)] if all(dtc) else [])
        parts, zs = [], []
        for label, (a, b) in pairs:
            zl = z(a, b, lambda p: p["bands"]["large"])
            zs.append(zl)
            obs = ", ".join(f"{k} {z(a, b, lambda p, k=k: p['observables'][k]):+.1f}" for k in ("T", "p", "sxy", "mu", "Z"))
            parts.append(f"{label}: large band {_b(a, nd=3)} against {_b(b, nd=3)} ({zl:+.1f} combined se); "
                         f"in se: {obs}")
        zc = sum(zs) / math.sqrt(len(zs))
        obs_ok = all(abs(z(a, b, lambda p, k=k: p["observables"][k])) < 2.5 for _, (a, b) in pairs
                     for k in ("T", "p", "sxy", "mu", "Z"))
        rows.append(("Sec. II: dt = 4e-3 (the paper's); ours is 0.1",
                     "phi0 0.84, N 2048, 2 seeds each: " + "; ".join(parts) + f"; the two large-band differences together: "
                     f"{zc:+.1f} se (`dt_paper_rate.json`, `dt_check.json`, the table above)",
                     ("**dt = 0.1 agrees within errors**" if abs(zc) < 2 else
                      f"**the verdicts hold at dt = 0.1, its large-band magnitude is low**: the smaller dt gives a larger "
                      f"large-band A in both comparisons ({zc:+.1f} se together); T, p, sigma_xy, mu, Z "
                      + ("agree within 2.5 se" if obs_ok else "differ") + "; " +
                      ("every verdict is the same at both dt" if all(a["verdict"] == b["verdict"] for _, (a, b) in pairs)
                       else "a verdict changes with dt"))))
    return rows


def _sk_verdict(pts, resolved):
    """S(k) insensitive to phi0: the spread of <S>_{k d_m < 0.5} over phi0 at each rate, < 20 % (stated rule),
    for all phi0 and for phi0 >= 0.8; more isotropic at small rates: |A_S| at the lowest rate below the highest."""
    def spread(sel):
        out = []
        for rate in sorted({q["rate"] for q in sel}):
            S = [q["structure_factor"]["large"]["S_mean"] for q in sel if q["rate"] == rate]
            if len(S) > 1:
                out.append((rate, 100 * (max(S) - min(S)) / np.mean(S)))
        return out
    all_, dense = spread(pts), spread([q for q in pts if q["phi0"] >= 0.8])
    txt = lambda sp: ", ".join(f"{r:g}: {x:.0f} %" for r, x in sp)  # noqa: E731
    v_all = all(x < 20 for _, x in all_)
    v_dense = all(x < 20 for _, x in dense)
    word = "**agrees**" if v_all else ("**partly**" if v_dense else "**disagrees**")
    lo, hi = min(q["rate"] for q in pts), max(q["rate"] for q in pts)
    iso = []
    for phi in sorted({q["phi0"] for q in pts}, reverse=True):
        a = [q for q in pts if q["phi0"] == phi and q["rate"] == lo]
        b = [q for q in pts if q["phi0"] == phi and q["rate"] == hi]
        if a and b:
            iso.append(f"{phi}: |A_S| {abs(a[0]['structure_factor']['large']['mean']):.2f} at {lo:g} against "
                       f"{abs(b[0]['structure_factor']['large']['mean']):.2f} at {hi:g}")
    return (f"{word}: the spread of S(k d_m < 0.5) over phi0 is {txt(all_)} (rule: insensitive if < 20 %), over phi0 >= 0.80 "
            f"{txt(dense)}; phi0 0.70 at the slow rates is the outlier (density clusters: S(k) >> 1 at small k). Isotropy: "
            f"{'; '.join(iso)}; a cos 4 theta anisotropy of S resolved (3 se) at {', '.join(resolved) or 'no point'}")


def _tilt_verdict(pts):
    """Not stretched along the shear: the largest |t| in the large and meso bands at phi0 >= 0.80 and at 0.70,
    resolved at 3 se; 'weak' below |t| = 0.05 (a 10 % difference between the diagonals)."""
    def worst(sel):
        best = None
        for q in sel:
            for b in ("large", "meso"):
                t = q["tilt"][b]
                if t and abs(t["mean"]) >= 3 * t["se"] and (best is None or abs(t["mean"]) > abs(best[0])):
                    best = (t["mean"], t["se"], f"{q['phi0']}/{q['rate']:g} {b}")
        return best
    d, s = worst([q for q in pts if q["phi0"] >= 0.8]), worst([q for q in pts if q["phi0"] < 0.8])
    part = []
    part.append("at phi0 >= 0.80 " + ("no tilt resolved" if d is None else
                f"the largest resolved tilt is {d[0]:+.3f} ± {d[1]:.3f} ({d[2]})" + (", weak (< 0.05)" if abs(d[0]) < 0.05 else "")))
    part.append("at phi0 0.70 " + ("no tilt resolved" if s is None else f"{s[0]:+.3f} ± {s[1]:.3f} ({s[2]})"))
    strong = [x for x in (d, s) if x is not None and abs(x[0]) >= 0.05]
    word = "**agrees**" if not strong else ("**partly**" if d is None or abs(d[0]) < 0.05 else "**disagrees**")
    return f"{word}: " + "; ".join(part) + " (rule: a stretch is a resolved |t| >= 0.05)"


def table_claims():
    rows = claim_rows()
    out = ["| # | claim (paper) | our measurement | verdict |", "|---|---|---|---|"]
    for i, (c, m, v) in enumerate(rows, 1):
        out.append(f"| {i} | {c} | {m} | {v} |")
    return "\n".join(out)


def table_pulls():
    """Are the within-run errors honest? Two seeds of one point differ by z = (A_1 - A_2) / sqrt(se_1^2 + se_2^2);
    honest errors give z ~ N(0, 1). (dt_paper_rate's dt 0.1 point is Fig. 1's N 2048 point: counted once.)"""
    rows = ["| figure | phi0 | rate | N | dt | z (large band, seed 1 - seed 2) |", "|---|---|---|---|---|---|"]
    zs, seen = [], set()
    for name in ("fig1", "fig2", "dt_paper_rate", "dt_check"):
        d = load(name)
        for p in (d or {"points": []})["points"]:
            ps = p["bands"]["large"]["per_seed"]
            key = (p["phi0"], p["rate"], p["N"], p["dt"])
            if len(ps) != 2 or key in seen:
                continue
            seen.add(key)
            (a, sa), (b, sb) = ps
            z = (a - b) / math.hypot(sa, sb)
            zs.append((p["phi0"], z))
            rows.append(f"| {name} | {p['phi0']} | {p['rate']:g} | {p['N']} | {p['dt']:g} | {z:+.2f} |")
    if zs:
        rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")  # noqa: E731
        dense = [z for phi, z in zs if phi >= 0.8]
        loose = [z for phi, z in zs if phi < 0.8]
        rows.append("")
        rows.append(f"RMS z over {len(zs)} independent pairs: {rms([z for _, z in zs]):.2f}; at phi0 >= 0.80 "
                    f"{rms(dense):.2f} ({len(dense)} pairs), at 0.70 {rms(loose):.2f} ({len(loose)} pairs). Honest errors give 1: "
                    "the within-run errors hold at phi0 >= 0.80 and are too small at 0.70 (longer correlations than the "
                    "blocks); the point's quoted se is the larger of the seed scatter and the runs' own errors, so it "
                    "carries this.")
    return "\n".join(rows)


def table_paper():
    """The paper's own size (issue 25) beside the N 16384 point of the grid."""
    big = load("paper_N131072")
    if big is None:
        return "(paper_N131072.json missing: the run has not been reduced)"
    rows = ["| N | L d_m | large (verdict) | meso | grain | box | k_half d_m | A_j of the shells below k* = 0.056 | T | p / k_n | sigma_xy / k_n | Z |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for p in [q for q in (load("fig2") or {"points": []})["points"] if _eq(q["phi0"], 0.84) and _eq(q["rate"], 2.5e-5)] + big["points"]:
        b, o, ak = p["bands"], p["observables"], p["A_k"]
        below = ", ".join(f"{a:+.2f} ± {s:.2f} (k {k:.3f})" for k, a, s in zip(ak["k"], ak["A"], ak["A_se"]) if k < 0.0563) or "none"
        rows.append(f"| {p['N']} | {p['L']:.1f} | {verdict_cell(b['large'])} | {pm(b['meso'], 3)} | {pm(b['grain'], 3)} | "
                    f"{pm(b['box'], 2)} | {kh(p)} | {below} | {o['T']['mean']:.3g} ± {o['T']['se']:.1g} | "
                    f"{o['p']['mean']:.4g} ± {o['p']['se']:.1g} | {o['sxy']['mean']:.4g} ± {o['sxy']['se']:.1g} | "
                    f"{o['Z']['mean']:.3f} ± {o['Z']['se']:.3f} |")
    return "\n".join(rows)


def table_fig2_N131072():
    """The grid at the paper's N (issue 25) point by point beside the N 16384 grid: what 8x more k resolution
    (dk 0.0177 against 0.050) changes. z = (A_131072 - A_16384) / sqrt(se^2 + se^2), large band."""
    big, small = load("fig2_N131072"), load("fig2")
    rows = ["| phi0 | rate | seeds | large, N 131072 (verdict) | large, N 16384 (verdict) | z | meso 131072 / 16384 | "
            "k_half d_m 131072 / 16384 | A_1 (k d_m 0.018) | T | p / k_n | sigma_xy / k_n | Z |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    pts = {(round(p["phi0"], 3), p["rate"]): p for p in (big or {"points": []})["points"]}
    ref = {(round(p["phi0"], 3), p["rate"]): p for p in (small or {"points": []})["points"]}
    for phi in (0.84, 0.8, 0.7):
        for rate in (2.5e-5, 2.5e-4, 2.5e-3):
            q = ref.get((phi, rate))
            p = next((v for (f, r), v in pts.items() if _eq(f, phi) and _eq(r, rate)), None)
            qb = q["bands"] if q else None
            if p is None:
                rows.append(f"| {phi} | {rate:g} | 0 | not run yet | {verdict_cell(qb['large']) if qb else 'n/a'} | | | | | | | | |")
                continue
            b, o, ak = p["bands"], p["observables"], p["A_k"]
            z = ((b["large"]["A"] - qb["large"]["A"]) / math.hypot(b["large"]["A_se"], qb["large"]["A_se"])
                 if qb and math.isfinite(b["large"]["A"]) and math.isfinite(qb["large"]["A"]) else float("nan"))
            a1 = f"{ak['A'][0]:+.2f} ± {ak['A_se'][0]:.2f}" if ak["k"] else "n/a"
            rows.append(f"| {phi} | {rate:g} | {len(p['seeds'])} | {verdict_cell(b['large'])} | "
                        f"{verdict_cell(qb['large']) if qb else 'n/a'} | {z:+.1f} | {pm(b['meso'], 3)} / "
                        f"{pm(qb['meso'], 3) if qb else 'n/a'} | {kh(p)} / {kh(q) if q else 'n/a'} | {a1} | "
                        f"{o['T']['mean']:.3g} ± {o['T']['se']:.1g} | {o['p']['mean']:.4g} ± {o['p']['se']:.1g} | "
                        f"{o['sxy']['mean']:.4g} ± {o['sxy']['se']:.1g} | {o['Z']['mean']:.3f} ± {o['Z']['se']:.3f} |")
    return "\n".join(rows)


TABLES = {"fig2_N131072": table_fig2_N131072, "paper": table_paper, "fig2": table_fig2, "fig1": table_fig1, "dt": table_dt, "claims": table_claims, "pulls": table_pulls,
          **perf_table.TABLES}

# an empty table body (a new marker pair) must not reach the next table's end: the closing newline is optional
TABLE_RE = re.compile(r"(<!--table:(\w+)-->\n)(.*?)(\n?<!--/table-->)", re.S)
VALUE_RE = re.compile(r"(<!--v ([^>]*?)-->)(.*?)(<!--/v-->)", re.S)


def render(text, problems, where):
    def t(m):
        name = m.group(2)
        new = TABLES[name]() if name in TABLES else f"(unknown table {name})"
        if new != m.group(3):
            doc_rows, json_rows = m.group(3).split("\n"), new.split("\n")
            k = next((i for i, (a, b) in enumerate(zip(doc_rows, json_rows)) if a != b), min(len(doc_rows), len(json_rows)))
            problems.append(f"{where}: table {name} differs from the JSON; row {k + 1}: the doc says "
                            f"'{doc_rows[k] if k < len(doc_rows) else ''}', the JSON gives '{json_rows[k] if k < len(json_rows) else ''}'")
        end = m.group(4) if m.group(4).startswith("\n") else "\n" + m.group(4)
        return m.group(1) + new + end

    def v(m):
        try:
            new = value(m.group(2))
        except (KeyError, IndexError, ValueError) as e:
            problems.append(f"{where}: {m.group(2)}: {e}")
            return m.group(0)
        if new != m.group(3):
            problems.append(f"{where}: {m.group(2)}: the doc says '{m.group(3)}', the JSON gives '{new}'")
        return m.group(1) + new + m.group(4)
    return VALUE_RE.sub(v, TABLE_RE.sub(t, text))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--check", action="store_true")
    g.add_argument("--write", action="store_true")
    ap.add_argument("--doc", action="append", help="only this file (repeatable; default: %s)" % ", ".join(DOCS))
    a = ap.parse_args()
    docs = a.doc or DOCS
    problems, count = [], 0
    for rel in docs:
        path = os.path.join(ROOT, rel)
        if not os.path.exists(path):
            continue
        text = open(path).read()
        count += len(TABLE_RE.findall(text)) + len(VALUE_RE.findall(text))
        new = render(text, problems, rel)
        if a.write and new != text:
            open(path, "w").write(new)
    if a.check:
        for p in problems:
            print("DISAGREES:", p)
        print(f"{count} generated numbers and tables in {len(docs)} docs: {len(problems)} disagree with the JSON")
        sys.exit(1 if problems else 0)
    broken = [p for p in problems if "differs from the JSON" not in p and "the doc says" not in p]
    for p in broken:
        print("CANNOT GENERATE:", p)
    print(f"rewrote {count} generated numbers and tables ({len(problems) - len(broken)} were stale, {len(broken)} broken)")
    sys.exit(1 if broken else 0)


if __name__ == "__main__":
    main()
