#!/usr/bin/python3
"""Steady-state statistics of LAMMPS runs of tools/lammps/in.shear2d.

Reads one or more LAMMPS log files (one per seed), takes the thermo rows of the
shear run (the blocks whose header has the column v_strainv), keeps the rows with
SMIN < strain < SMAX (default 1 < strain < 2) and prints, for each observable,

  * per seed: the time mean and its standard error from blocking
    (Flyvbjerg-Petersen: halve the series repeatedly, SE at each level =
    std(block means, ddof=1)/sqrt(n_blocks); the largest SE over the levels that
    still have >= MIN_BLOCKS blocks is taken, a conservative plateau estimate);
  * combined: the mean over seeds and SE = std(seed means, ddof=1)/sqrt(S)
    (for one seed, the blocking SE of that seed).

Observables, in sheardem's units (m = 1, d_m = 1, t_m = 1) and signs:
  p      = (P_xx + P_yy)/2 / k_n   (kinetic part from nonaffine velocities + virial)
  sxy    = -P_xy / k_n             (positive under positive shear)
  mu     = sxy/p per row (macroscopic friction); also <sxy>/<p> reported
  T      = sum_i m |du_i|^2 / (2N), du = v - rate*(y - ylo)
  omz    = <omega_z>               (expected ~ -rate/2)
  Z      = 2 * contacts / N        (contacts: overlap > 0, rattlers included)

Also parses the "Loop time" line of the measured shear run and reports
particle-steps/s = N * steps / loop seconds.

Usage: analyse.py [--smin 1] [--smax 2] [--json out.json] LOG [LOG ...]
numpy only.
"""
import argparse
import json
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import sheardem_stats as st  # noqa: E402  (the blocking SE, one place)

COLUMNS = {  # output name -> thermo column
    "p": "v_p",
    "sxy": "v_sxy",
    "mu": "v_mu_macro",
    "T": "v_T",
    "omz": "c_omz",
    "Z": "v_Z",
}
MIN_BLOCKS = 8
LOOP_RE = re.compile(
    r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def parse_log(path):
    """Returns (header, rows as float array, loops) for the shear-run thermo blocks.

    loops: list of dicts (seconds, procs, steps, atoms, threads) for each run that
    printed a v_strainv block, in order; the last one is the measured run.
    """
    header = None
    rows = []
    loops = []
    in_block = False
    block_is_shear = False
    pending = None
    with open(path, errors="replace") as fh:
        for line in fh:
            s = line.strip()
            if s.startswith("Step "):
                cols = s.split()
                in_block = True
                block_is_shear = "v_strainv" in cols
                if block_is_shear:
                    if header is not None and header != cols:
                        raise SystemExit(f"{path}: thermo header changed between runs")
                    header = cols
                continue
            m = LOOP_RE.match(s)
            if m:
                if in_block and block_is_shear:
                    pending = dict(seconds=float(m.group(1)), procs=int(m.group(2)),
                                   steps=int(m.group(3)), atoms=int(m.group(4)),
                                   threads=1)
                    loops.append(pending)
                in_block = False
                continue
            if pending is not None:
                mt = re.search(r"with (\d+) MPI tasks x (\d+) OpenMP threads", s)
                if mt:
                    pending["threads"] = int(mt.group(2))
                    pending = None
            if in_block and block_is_shear:
                parts = s.split()
                if len(parts) != len(header):
                    continue  # warnings interleaved with thermo
                try:
                    vals = [float(x) for x in parts]
                except ValueError:
                    continue
                if rows and vals[0] == rows[-1][0]:
                    continue  # first row of a following run repeats the last one
                rows.append(vals)
    if header is None or not rows:
        raise SystemExit(f"{path}: no shear-run thermo output (column v_strainv) found")
    return header, np.array(rows), loops


def analyse(paths, smin, smax):
    seeds = []
    for path in paths:
        header, data, loops = parse_log(path)
        idx = {c: i for i, c in enumerate(header)}
        strain = data[:, idx["v_strainv"]]
        sel = (strain > smin) & (strain < smax)
        if sel.sum() < 2:
            raise SystemExit(f"{path}: fewer than 2 rows with {smin} < strain < {smax} "
                             f"(max strain {strain.max():.4g})")
        obs = {}
        for name, col in COLUMNS.items():
            x = data[sel, idx[col]]
            se, lev = st.blocking_se(x, MIN_BLOCKS)
            obs[name] = dict(mean=float(x.mean()), se=se, blocking_level=lev)
        obs["mu_ratio"] = dict(mean=obs["sxy"]["mean"] / obs["p"]["mean"], se=float("nan"),
                               blocking_level=0)
        atoms = int(loops[-1]["atoms"]) if loops else None
        perf = None
        if loops:
            lp = loops[-1]
            perf = dict(loop_seconds=lp["seconds"], steps=lp["steps"], atoms=lp["atoms"],
                        procs=lp["procs"], threads=lp["threads"],
                        particle_steps_per_s=lp["atoms"] * lp["steps"] / lp["seconds"]
                        if lp["seconds"] > 0 else float("nan"),
                        shear_loop_seconds_total=sum(l["seconds"] for l in loops))
        seeds.append(dict(log=path, rows=int(sel.sum()), atoms=atoms,
                          max_strain=float(strain.max()), obs=obs, perf=perf))

    combined = {}
    S = len(seeds)
    for name in list(COLUMNS) + ["mu_ratio"]:
        means = np.array([s["obs"][name]["mean"] for s in seeds])
        ses = np.array([s["obs"][name]["se"] for s in seeds])
        m = float(means.mean())
        se = float(st.mean_se(means)) if S >= 2 else float(ses[0])  # the scatter; sheardem_summary.py quotes
        se_within = st.within_se(ses[~np.isnan(ses)], S) if np.isfinite(ses).any() else float("nan")
        combined[name] = dict(mean=m, se=se, se_within=se_within, seeds=S)
    perfs = [s["perf"]["particle_steps_per_s"] for s in seeds if s["perf"]]
    perf = dict(particle_steps_per_s_mean=float(np.mean(perfs)) if perfs else None,
                particle_steps_per_s_each=perfs,
                loop_seconds_each=[s["perf"]["loop_seconds"] for s in seeds if s["perf"]],
                procs=seeds[0]["perf"]["procs"] if seeds[0]["perf"] else None,
                threads=seeds[0]["perf"]["threads"] if seeds[0]["perf"] else None)
    return dict(window=[smin, smax], seeds=seeds, combined=combined, perf=perf)


def fmt(x, se=None):
    if se is None or not np.isfinite(se):
        return f"{x:.6g}"
    return f"{x:.6g} +- {se:.2g}"


def print_table(res, out=sys.stdout):
    names = list(COLUMNS) + ["mu_ratio"]
    label = {"p": "p/k_n", "sxy": "sigma_xy/k_n", "mu": "mu=sxy/p (rows)",
             "T": "T", "omz": "<omega_z>", "Z": "Z", "mu_ratio": "<sxy>/<p>"}
    print(f"steady window {res['window'][0]} < strain < {res['window'][1]}", file=out)
    head = f"{'observable':<18}" + "".join(f"{'seed ' + str(i + 1):>26}" for i in range(len(res['seeds']))) \
        + f"{'combined (SE over seeds)':>30}"
    print(head, file=out)
    for n in names:
        line = f"{label[n]:<18}"
        for s in res["seeds"]:
            o = s["obs"][n]
            line += f"{fmt(o['mean'], o['se']):>26}"
        c = res["combined"][n]
        line += f"{fmt(c['mean'], c['se']):>30}"
        print(line, file=out)
    p = res["perf"]
    if p["particle_steps_per_s_mean"]:
        each = ", ".join(f"{x:.4g}" for x in p["particle_steps_per_s_each"])
        secs = ", ".join(f"{x:.1f}" for x in p["loop_seconds_each"])
        print(f"particle-steps/s (measured run, {p['procs']} procs x {p['threads']} threads): "
              f"mean {p['particle_steps_per_s_mean']:.4g}  [{each}]  loop s [{secs}]", file=out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("logs", nargs="+")
    ap.add_argument("--smin", type=float, default=1.0)
    ap.add_argument("--smax", type=float, default=2.0)
    ap.add_argument("--json", help="also write the JSON here")
    ap.add_argument("--perf-only", action="store_true",
                    help="only timing (short benchmark runs without a steady window)")
    a = ap.parse_args()
    if a.perf_only:
        out = []
        for path in a.logs:
            _, _, loops = parse_log(path)
            lp = loops[-1]
            lp["particle_steps_per_s"] = lp["atoms"] * lp["steps"] / lp["seconds"]
            lp["log"] = path
            out.append(lp)
            print(f"{path}: N {lp['atoms']} procs {lp['procs']} threads {lp['threads']} "
                  f"steps {lp['steps']} loop {lp['seconds']:.3f} s "
                  f"particle-steps/s {lp['particle_steps_per_s']:.4g}")
        js = json.dumps(out, indent=1)
    else:
        res = analyse(a.logs, a.smin, a.smax)
        print_table(res)
        js = json.dumps(res, indent=1)
    print("JSON")
    print(js)
    if a.json:
        with open(a.json, "w") as fh:
            fh.write(js + "\n")


if __name__ == "__main__":
    main()
