#!/usr/bin/env python3
"""The paper's claims at the paper's rates: the numbers behind docs/reproduction.md.

    /usr/bin/python3 tools/reproduction/analyse.py [--out-root out/reproduction] [--json-dir docs/reproduction]
                                                   [--sheardem build/openmp/bin/sheardem]

For every finished run of the decks in inputs/reproduction/ (folders <out-root>/<deck>/<point>/seed<k>/
holding run.complete and snapshot_*.h5), it runs `sheardem spectrum` on the run's 101 snapshots of
1 <= strain <= 2 (the stage's own estimator: lattice-unbiased anisotropy, block-jackknife errors; this
script computes no anisotropy itself) into <run>/spectrum_snapshots.h5, and on each half of the window
(1-1.5, 1.5-2: do the bands persist?), then reads the files and writes one JSON per figure:
    <json-dir>/fig1.json   per N:            {phi0, rate, N, seeds, A, A_se, ..., verdict}
    <json-dir>/fig2.json   per (phi0, rate): the same
    <json-dir>/dt_check.json                 dt = 0.1 against 0.02
The verdict is the plot tool's (tools/plot/sheardem_plot/analysis.py: anisotropy_verdict).
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tomllib

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "plot"))
from sheardem_plot import analysis as an  # noqa: E402  (the verdict rule, one place)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import sheardem_stats as st  # noqa: E402  (the seed-ensemble rule, one place)

K_MAX = 3.2  # as the decks' [spectrum] k_max


def spectrum(sheardem, run, out, lo, hi):
    if os.path.exists(out) and os.path.getmtime(out) > os.path.getmtime(os.path.join(run, "run.complete")):
        return out
    snaps = sorted(glob.glob(os.path.join(run, "snapshot_*.h5")))
    cmd = [sheardem, "spectrum", *snaps, "--k-max", str(K_MAX), "--strain-min", str(lo), "--strain-max", str(hi),
           "--out", out, "--quiet"]
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1"), OMP_PROC_BIND="false")
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return out


def read(path):
    with h5py.File(path, "r") as f:
        a = f["anisotropy"]
        e = f["errors"]
        one = lambda g, k: float(np.asarray(g[k]).reshape(-1)[0])  # noqa: E731
        return {
            "A": one(f, "anisotropy_index"), "A_se": one(f, "anisotropy_index_se"),
            "A_se_fit": one(a, "index_j3_se_fit"), "A_se_jackknife": one(a, "index_j3_se_jackknife"),
            "systematic": one(a, "systematic"), "A_j1": one(a, "index_j1"), "A_j1_se": one(a, "index_j1_se"),
            "cross_check": one(a, "cross_check_index"), "cross_check_se": one(a, "cross_check_index_se"),
            "legacy": one(a, "legacy_index"), "tau_int_samples": one(e, "tau_int"),
            "n_effective": one(e, "n_effective"), "blocks_long_enough": bool(one(e, "blocks_long_enough")),
            "n_samples": int(f.attrs["n_samples"]), "grid": int(f.attrs["grid"]),
            "A_shells": [float(x) for x in a["A"][:6]], "A_shells_se": [float(x) for x in a["A_se"][:6]],
            "k_shells": [float(x) for x in a["k"][:6]],
        }


def run_info(run):
    deck = tomllib.load(open(os.path.join(run, "deck.resolved.toml"), "rb"))
    return {"phi0": deck["system"]["phi"], "rate": deck["shear"]["rate"], "N": deck["system"]["n_particles"],
            "dt": deck["run"]["dt"], "seed": deck["system"]["seed"], "L": deck["system"]["derived"]["box_length"]}


def combine(rows):
    """Seeds of one point: mean of A, se from the within-run errors and, with >= 2 seeds, the scatter."""
    e = st.seed_ensemble([r["A"] for r in rows], [r["A_se"] for r in rows])
    return e["mean"], e["se"], e["se_within"], e["se_seeds"]


def verdict(A, se, syst):
    return an.anisotropy_verdict(A, se, 3.0, 0.05, systematic=syst)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out-root", default=os.path.join(ROOT, "out", "reproduction"))
    p.add_argument("--json-dir", default=os.path.join(ROOT, "docs", "reproduction"))
    p.add_argument("--sheardem", default=os.environ.get("SHEARDEM_BIN",
                                                         os.path.join(ROOT, "build", "openmp", "bin", "sheardem")))
    a = p.parse_args()
    os.makedirs(a.json_dir, exist_ok=True)
    points = {}
    for done in sorted(glob.glob(os.path.join(a.out_root, "*", "*", "seed*", "run.complete"))):
        run = os.path.dirname(done)
        deck_dir = os.path.relpath(run, a.out_root).split(os.sep)[0]
        info = run_info(run)
        row = dict(info, run=os.path.relpath(run, ROOT), deck=deck_dir)
        row.update(read(spectrum(a.sheardem, run, os.path.join(run, "spectrum_snapshots.h5"), 1.0, 2.0)))
        halves = []
        for lo, hi in ((1.0, 1.5), (1.5, 2.0)):
            h = read(spectrum(a.sheardem, run, os.path.join(run, f"spectrum_snapshots_{lo}-{hi}.h5"), lo, hi))
            halves.append({"strain": [lo, hi], "A": h["A"], "A_se": h["A_se"]})
        row["halves"] = halves
        key = (deck_dir, info["phi0"], info["rate"], info["N"], info["dt"])
        points.setdefault(key, []).append(row)
        print(f"{row['run']}: A = {row['A']:+.4f} +- {row['A_se']:.4f} (fit {row['A_se_fit']:.4f}, jackknife "
              f"{row['A_se_jackknife']:.4f}, syst {row['systematic']:.4f}); legacy {row['legacy']:+.3f}; "
              f"tau_int {row['tau_int_samples']:.2f} samples; halves {halves[0]['A']:+.3f} / {halves[1]['A']:+.3f}")

    figs = {"fig1": [], "fig2": [], "dt_check": []}
    for (deck_dir, phi, rate, N, dt), rows in sorted(points.items()):
        A, se, se_within, se_seeds = combine(rows)
        syst = max(r["systematic"] for r in rows)
        v = verdict(A, se, syst)
        entry = {"phi0": phi, "rate": rate, "N": N, "dt": dt, "seeds": [r["seed"] for r in rows], "A": A, "A_se": se,
                 "A_se_within": se_within, "A_se_seeds": se_seeds, "systematic": syst,
                 "verdict": v["verdict"], "verdict_text": v["text"],
                 "legacy": float(np.mean([r["legacy"] for r in rows])),
                 "tau_int_strain": float(np.mean([r["tau_int_samples"] for r in rows])) * 0.01,
                 "runs": rows}
        if deck_dir == "fig1":
            figs["fig1"].append(entry)
        elif deck_dir.startswith("fig2"):
            figs["fig2"].append(entry)
        elif deck_dir == "dt_check":
            figs["dt_check"].append(entry)
    # Fig. 1's N = 8192 point at 2.5e-5 is not in Fig. 2 (N = 16384 there); nothing is shared.
    for name, entries in figs.items():
        if not entries:
            continue
        with open(os.path.join(a.json_dir, f"{name}.json"), "w") as f:
            json.dump({"figure": name, "command": "tools/reproduction/analyse.py", "points": entries}, f, indent=1)
        print(f"wrote {os.path.join(a.json_dir, name + '.json')} ({len(entries)} points)")
        for e in entries:
            print(f"  {name}: phi0 {e['phi0']} rate {e['rate']:g} N {e['N']} dt {e['dt']} seeds {e['seeds']}: "
                  f"A = {e['A']:+.4f} +- {e['A_se']:.4f} (syst {e['systematic']:.4f}) -> {e['verdict_text']}")


if __name__ == "__main__":
    main()
