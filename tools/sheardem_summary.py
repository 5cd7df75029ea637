#!/usr/bin/python3
"""Steady-state means of sheardem runs (timeseries.h5 of several seeds), optionally side by side
with a LAMMPS summary.json of tools/lammps/run-lammps.

  tools/sheardem_summary.py [--smin 1 --smax 2] [--lammps summary.json] RUN_DIR...

Per run: mean over smin <= strain <= smax and its standard error from 10 block means.
Combined: mean over runs; SE the larger of the seed scatter (std of run means / sqrt(runs)) and
the within-run block errors combined (with 3 seeds the scatter alone is a poor estimate).
Stresses are printed in units of k_n, like the paper and analyse.py.
"""
import argparse
import json
import math
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sheardem_stats as st  # noqa: E402  (block SE and the seed-ensemble rule, one place)

OBS = [  # (key in LAMMPS summary, sheardem column, divide by k_n?, label)
    ("sxy", "shear_stress", True, "shear stress / k_n"),
    ("p", "pressure", True, "pressure / k_n"),
    ("mu", "friction", False, "sigma_xy / p"),
    ("T", "temperature", False, "granular temperature T"),
    ("omz", "mean_spin", False, "mean spin"),
    ("Z", "coordination", False, "coordination number Z"),
]


def run_means(path, smin, smax):
    with h5py.File(path + "/timeseries.h5", "r") as f:
        g = f["timeseries"]
        kn = float(f.attrs["k_n"])
        s = g["strain"][:]
        sel = (s >= smin) & (s <= smax)
        out = {}
        for key, col, scale, _ in OBS:
            v = g[col][:][sel] / (kn if scale else 1.0)
            out[key] = (v.mean(), st.block_se(v))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--smin", type=float, default=1.0)
    ap.add_argument("--smax", type=float, default=2.0)
    ap.add_argument("--lammps", help="summary.json of tools/lammps/run-lammps")
    ap.add_argument("--json", help="write the combined sheardem means here")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    per = [run_means(r, a.smin, a.smax) for r in a.runs]
    comb = {}
    for key, _, _, _ in OBS:
        e = st.seed_ensemble([p[key][0] for p in per], [p[key][1] for p in per])
        if e["se_seeds"] is None:
            e["se_seeds"] = e["se_within"]  # one run: no scatter (this JSON has always said so)
        comb[key] = {k: e[k] for k in ("mean", "se", "se_seeds", "se_within", "seeds")}
    lmp = json.load(open(a.lammps))["combined"] if a.lammps else None
    print(f"steady state {a.smin} <= strain <= {a.smax}; {len(per)} sheardem runs" +
          (f", LAMMPS: {a.lammps}" if lmp else ""))
    print(f"{'observable':<26}{'sheardem':>26}" + (f"{'LAMMPS':>26}{'diff/combined SE':>18}" if lmp else ""))
    worst = 0.0
    for key, _, _, label in OBS:
        c = comb[key]
        line = f"{label:<26}{c['mean']:>14.6g} +- {c['se']:<8.2g}"
        if lmp and key in lmp:
            l = dict(lmp[key])
            l["se"] = st.quoted_se(l["se"], l.get("se_within", float("nan")))  # same rule as for sheardem
            z = (c["mean"] - l["mean"]) / math.hypot(c["se"], l["se"])
            worst = max(worst, abs(z))
            line += f"{l['mean']:>14.6g} +- {l['se']:<8.2g}{z:>12.2f}"
        print(line)
    if lmp:
        print(f"largest |difference| / combined standard error: {worst:.2f}")
    if a.json:
        json.dump(comb, open(a.json, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
