#!/usr/bin/python3
"""Time-step study from a `sheardem sweep bench/dt_study.toml` folder (docs/performance.md).

  /usr/bin/python3 bench/dt_study.py out/dt_study [--ref 0.004] [--z 2] [--markdown]

For each dt: the steady-state means (1 <= strain <= 2) of tools/sheardem_summary.py's observables
over the seeds (SE: the larger of the seed scatter and the within-run block errors), the seed
ensemble spectrum (anisotropy index A with its SE; the isotropic E(k) of the shells), the cost
(wall seconds per run from run.log, steps), and the agreement with the reference dt:
z = (x - x_ref) / sqrt(se^2 + se_ref^2) per observable, chi2/dof of the shell spectra over the
shells with k d_m <= 1. A dt "agrees" when every |z| <= Z and chi2/dof <= 1 + 3 sqrt(2/dof).
"""
import argparse
import glob
import math
import os
import re
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
import sheardem_stats as st  # noqa: E402
from sheardem_summary import OBS, run_means  # noqa: E402


def combined(runs):
    per = [run_means(r, 1.0, 2.0) for r in runs]
    out = {}
    for key, _, _, _ in OBS:
        e = st.seed_ensemble([p[key][0] for p in per], [p[key][1] for p in per])
        out[key] = (e["mean"], e["se"])
    return out


def energy_residual(run):
    """|energy_residual| / shear_work at the end of the run (the budget's discretisation error)."""
    with h5py.File(os.path.join(run, "timeseries.h5"), "r") as f:
        g = f["timeseries"]
        return abs(float(g["energy_residual"][-1])) / float(g["shear_work"][-1])


def wall_seconds(run):
    log = os.path.join(run, "run.log")
    if not os.path.exists(log):
        return float("nan")
    m = re.findall(r"in ([0-9.]+) s\b", open(log, errors="replace").read())
    return float(m[-1]) if m else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("--ref", type=float, default=0.004)
    ap.add_argument("--z", type=float, default=2.0)
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    with h5py.File(os.path.join(a.folder, "sweep.h5"), "r") as f:
        dirs = f.attrs["point_dirs"].split(",")
        params = f.attrs["parameters"].split(",")
        values = f["points/values"][:]
    col = params.index("run.dt")
    pts = []
    for d, v in zip(dirs, values):
        runs = sorted(r for r in glob.glob(os.path.join(a.folder, d, "seed*")) if os.path.exists(os.path.join(r, "run.complete")))
        if not runs:
            continue
        p = {"dt": float(v[col]), "dir": d, "runs": runs, "obs": combined(runs),
             "wall": np.nanmean([wall_seconds(r) for r in runs]),
             "eres": float(np.mean([energy_residual(r) for r in runs]))}
        sp = os.path.join(a.folder, d, "spectrum.h5")
        if os.path.exists(sp):
            with h5py.File(sp, "r") as s:
                p["A"] = (float(s["anisotropy_index"][0]), float(s["anisotropy_index_se"][0]))
                p["k"], p["E"], p["Ese"] = s["shells/k"][:], s["shells/E"][:], s["shells/E_se"][:]
        pts.append(p)
    pts.sort(key=lambda p: p["dt"])
    ref = next(p for p in pts if abs(p["dt"] - a.ref) < 1e-12)
    names = [label for _, _, _, label in OBS]
    sep = " | " if a.markdown else "  "
    head = ["dt", "runs", "wall s/run", "speed-up", "|energy residual|/work"] + [k for k, _, _, _ in OBS] + ["A", "max|z|", "E(k) chi2/dof", "agrees"]
    print("observables (mean +- SE over seeds, 1 <= strain <= 2): " + ", ".join(f"{k} = {n}" for (k, _, _, _), n in zip(OBS, names)))
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
    else:
        print(sep.join(head))
    best = ref["dt"]
    for p in pts:
        zs = []
        cells = [f"{p['dt']:g}", str(len(p["runs"])), f"{p['wall']:.1f}", f"{ref['wall'] / p['wall']:.1f}", f"{p['eres']:.1e}"]
        for key, _, _, _ in OBS:
            m, se = p["obs"][key]
            mr, ser = ref["obs"][key]
            z = (m - mr) / math.hypot(se, ser) if p is not ref else 0.0
            zs.append(z)
            cells.append(f"{m:.4g}+-{se:.2g} ({z:+.1f})")
        chi = float("nan")
        if "A" in p and "A" in ref:
            zA = (p["A"][0] - ref["A"][0]) / math.hypot(p["A"][1], ref["A"][1]) if p is not ref else 0.0
            zs.append(zA)
            cells.append(f"{p['A'][0]:.3f}+-{p['A'][1]:.2g} ({zA:+.1f})")
            sel = (ref["k"] <= 1.0) & (ref["Ese"] > 0) & (p["Ese"] > 0)
            d = (p["E"][sel] - ref["E"][sel]) / np.hypot(p["Ese"][sel], ref["Ese"][sel])
            chi = float(np.mean(d * d)) if p is not ref else 0.0
            dof = int(sel.sum())
        else:
            cells.append("-")
            dof = 1
        zmax = max(abs(z) for z in zs)
        ok = zmax <= a.z and (chi <= 1 + 3 * math.sqrt(2 / dof) if math.isfinite(chi) else True)
        if ok and p["dt"] > best and all(q["dt"] > p["dt"] or q.get("ok", True) for q in pts if q["dt"] < p["dt"]):
            best = p["dt"]
        p["ok"] = ok
        cells += [f"{zmax:.1f}", f"{chi:.2f}", "yes" if ok else "no"]
        print(("| " + " | ".join(cells) + " |") if a.markdown else sep.join(cells))
    print(f"largest dt agreeing with dt = {a.ref:g} (every |z| <= {a.z:g}, E(k) chi2 within 3 sigma), "
          f"with every smaller dt agreeing too: {best:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
