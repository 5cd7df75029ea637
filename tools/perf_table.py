#!/usr/bin/env python3
"""The performance numbers of the docs, from committed files only (issue 28).

    /usr/bin/python3 tools/perf_table.py print perf_bench        # a table as the docs hold it
    /usr/bin/python3 tools/perf_table.py harvest out/reproduction --out docs/performance/production-2026-12-22.json

The docs hold these tables and numbers between the markers of tools/reproduction/tables.py, which
fills and checks them (`tables.py --check`, run by tests/unit/test_doc_numbers.cpp):
  <!--table:perf_bench-->    every committed `scripts/bench` run side by side (docs/performance/bench-*.json)
  <!--table:perf_readme-->   README's: the ranges over the three runs in a row of the current kernels
  <!--table:perf_cost-->     the paper decks' cost: particle-steps from inputs/figures/*_paper.toml,
                             times at the production speed of PRODUCTION (below)
  <!--v perf:KIND|ARGS|FMT-->  one number (value() below names the kinds)
`harvest` writes the speed of every finished run under a folder (its run.log's "run finished" line)
to JSON: the production speeds, measured by the runs themselves.
"""
import argparse
import glob
import json
import math
import os
import re
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PERF = os.path.join(ROOT, "docs", "performance")
PRODUCTION = "production-2026-12-22.json"
# The committed scripts/bench runs (each its side_by_side.json): when, on which commit's kernels,
# against which LAMMPS, and the file. 2026-12-15 (docs/notebook/performance-2026-12.md): Debian's
# packaged lmp; run4-6 are three invocations in a row. 2026-12-22 (issue 28 item 6): LAMMPS built
# from Debian's source package (`scripts/bench --lammps-source`), three invocations in a row of the
# default scene (src1-3), then three of the scene without the energy budget (nb1-3: LAMMPS keeps
# no such tallies; sheardem 2 threads, LAMMPS 2 ranks only), then three more of the default (src4-6).
DEBIAN, SOURCE = "Debian package", "built from Debian source"
SRC_COMMIT, SRC_WHEN, NB_WHEN, SRC_WHEN2 = "4900b45", "2026-12-22 15:33-15:42", "2026-12-22 15:42-15:45", "2026-12-22 15:46-15:55"
BENCH = [("before", "2026-12-15 18:34", "cfbc7b9", DEBIAN, "bench-2026-12-15-before.json")] + \
        [(f"run{i}", "2026-12-15 18:52-19:04", "cfbc7b9", DEBIAN, f"bench-2026-12-15-run{i}.json") for i in (1, 2, 3)] + \
        [(f"run{i}", "2026-12-15 19:19-19:32", "a06edf5", DEBIAN, f"bench-2026-12-15-run{i}.json") for i in (4, 5, 6)] + \
        [(f"src{i}", SRC_WHEN, SRC_COMMIT, SOURCE, f"bench-2026-12-22-src-run{i}.json") for i in (1, 2, 3)] + \
        [(f"src{i}", SRC_WHEN2, SRC_COMMIT, SOURCE, f"bench-2026-12-22-src-run{i}.json") for i in (4, 5, 6)] + \
        [(f"nb{i}", NB_WHEN, SRC_COMMIT, SOURCE + ", no energy budget", f"bench-2026-12-22-nobudget-run{i}.json")
         for i in (1, 2, 3)]
IN_A_ROW = ["src1", "src2", "src3", "src4", "src5", "src6"]
NO_BUDGET = ["nb1", "nb2", "nb3"]
SIZES = (8192, 32768)
META = {r: (w, c, lmp, f) for r, w, c, lmp, f in BENCH}


def bench(run):
    d = json.load(open(os.path.join(PERF, META[run][3])))
    parse = lambda m: {tuple(int(x) for x in k.split(",")): v for k, v in m.items()}  # noqa: E731
    return parse(d["sheardem"]), parse(d["lammps"])


def best_ratio(run, n):
    sd, lm = bench(run)
    return max(v for (m, _), v in sd.items() if m == n) / max(v for (m, _), v in lm.items() if m == n)


def sci(x, sig=3):
    """1.23e7, the docs' way (no '+', no leading zero in the exponent)."""
    m, e = f"{x:.{sig - 1}e}".split("e")
    return f"{m}e{int(e)}"


def span(values, sig=2):
    """2.5-3.4e7: the range with one exponent where both share it."""
    lo, hi = sci(min(values), sig), sci(max(values), sig)
    if lo == hi:
        return lo
    (ml, el), (mh, eh) = lo.split("e"), hi.split("e")
    return f"{ml}-{mh}e{el}" if el == eh else f"{lo}-{hi}"


def table_bench():
    rows = ["| run | when (commit) | LAMMPS | N | sheardem 1 thread | sheardem 2 threads | LAMMPS 1 rank | LAMMPS 2 ranks "
            "| best / best |", "|---|---|---|---|---|---|---|---|---|"]
    get = lambda m, key: sci(m[key]) if key in m else "-"  # noqa: E731
    for run, when, commit, lmp, _ in BENCH:
        sd, lm = bench(run)
        for n in SIZES:
            rows.append(f"| {run} | {when} ({commit}) | {lmp} | {n} | {get(sd, (n, 1))} | {get(sd, (n, 2))} | "
                        f"{get(lm, (n, 1))} | {get(lm, (n, 2))} | {best_ratio(run, n):.2f} |")
    return "\n".join(rows)


def table_readme():
    when, commit = META[IN_A_ROW[0]][0], META[IN_A_ROW[0]][1]
    runs = [bench(r) for r in IN_A_ROW]
    nb = [bench(r) for r in NO_BUDGET]
    cell = lambda rs, side, n, ks=(1, 2): " / ".join(span([r[side][n, k] for r in rs]) for k in ks)  # noqa: E731
    return "\n".join([
        f"| what (2 AMD EPYC cores; {len(IN_A_ROW) + len(NO_BUDGET)} `scripts/bench --lammps-source` runs in a row, "
        f"{when[:16]}-{META[IN_A_ROW[-1]][0][-5:]}, commit {commit}: {len(IN_A_ROW)} of the quick scene, "
        f"{len(NO_BUDGET)} of it without the energy budget) | N = {SIZES[0]} | N = {SIZES[1]} |",
        "|---|---|---|",
        "| sheardem, 1 / 2 OpenMP threads (particle-steps/s) | " + " | ".join(cell(runs, 0, n) for n in SIZES) + " |",
        "| LAMMPS built from Debian's source (GRANULAR, OPENMP, OPT; -O3 -march=native), 1 / 2 MPI ranks, same "
        "scene | " + " | ".join(cell(runs, 1, n) for n in SIZES) + " |",
        "| best sheardem / best LAMMPS | " + " | ".join(ratio_span(IN_A_ROW, n) for n in SIZES) + " |",
        "| without the energy budget (LAMMPS keeps none): sheardem 2 threads / LAMMPS 2 ranks | " +
        " | ".join(f"{cell(nb, 0, n, (2,))} / {cell(nb, 1, n, (2,))} = {ratio_span(NO_BUDGET, n)}" for n in SIZES) + " |"])


def ratio_span(runs, n):
    r = [best_ratio(x, n) for x in runs]
    return f"{min(r):.2f}-{max(r):.2f}"


# ---- production speed and the cost of the paper decks ------------------------------------------

def production():
    return json.load(open(os.path.join(PERF, PRODUCTION)))


def production_speed(n=131072, threads=2):
    """The particle-steps/s of the longest finished run of that N on that many threads."""
    runs = [r for r in production()["runs"] if r["n"] == n and r["threads"] == threads]
    return max(runs, key=lambda r: r["steps"])


def deck_runs(path):
    """Every run of a deck (its [sweep] grid x seeds, or the deck alone): (N, strain, rate, dt) each."""
    d = tomllib.load(open(os.path.join(ROOT, path), "rb"))
    base = {"system.n_particles": d["system"]["n_particles"], "shear.rate": d["shear"]["rate"]}
    grid = [dict(base)]
    sweep = d.get("sweep", {})
    for key, values in sweep.items():
        if key in ("seeds", "jobs"):
            continue
        grid = [dict(g, **{key: v}) for g in grid for v in values]
    seeds = len(sweep.get("seeds", [1]))
    return [(g["system.n_particles"], d["run"]["strain"], g["shear.rate"], d["run"]["dt"]) for g in grid for _ in range(seeds)]


def particle_steps(path, dt=None):
    return sum(n * strain / (rate * (dt or step)) for n, strain, rate, step in deck_runs(path))


def duration(seconds):
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 2 * 3600:
        return f"{seconds / 60:.0f} min"
    h = seconds / 3600
    return f"{h:.1f} h" if h < 10 else f"{h:.0f} h"


COST_ROWS = [  # (label, deck, runs as shown: None counts them and adds the row to the total)
    ("`fig1_paper.toml` (N = 512 ... 32768, 2.5e-5)", "inputs/figures/fig1_paper.toml", None),
    ("`fig2_paper.toml` (N = 131072, 3 phi0 x 3 rates)", "inputs/figures/fig2_paper.toml", None),
    ("`fig3_paper.toml` (= Fig. 2's 0.84, 2.5e-5 point) + `inputs/theory_fig3.toml`", "inputs/figures/fig3_paper.toml", "(1)"),
    ("`fig4_paper.toml`, `fig5_paper.toml` (= Fig. 1's N = 32768 point)", "inputs/figures/fig4_paper.toml", "(1)"),
]


def table_cost():
    speed = production_speed()["particle_steps_per_s"]
    rows = ["| deck | runs | particle-steps at dt 4e-3 | 2 cores at dt 4e-3 | at dt 0.1 |", "|---|---|---|---|---|"]
    total_runs, total, total01 = 0, 0.0, 0.0
    for label, deck, shown in COST_ROWS:
        ps, at01, runs = particle_steps(deck), particle_steps(deck, 0.1), len(deck_runs(deck))
        note = ""
        if "fig2" in deck:
            slow = sum(n * s / (r * dt) for n, s, r, dt in deck_runs(deck) if r == 2.5e-5)
            note = f" ({100 * slow / ps:.0f} % in the 2.5e-5 column)"
        if shown is None:
            total_runs, total, total01 = total_runs + runs, total + ps, total01 + at01
        rows.append(f"| {label} | {shown or runs} | {sci(ps, 2)} | {sci(ps / speed, 2)} s = {duration(ps / speed)}{note} | "
                    f"{sci(at01, 2)}: {duration(at01 / speed)} |")
    rows.append("| `fig6_paper.toml` (theory, k up to 128 Delta k) | 0 | - | 0.07 s (measured) | - |")
    rows.append(f"| all (Figs. 1 and 2 hold every run) | {total_runs} | {sci(total, 2)} | {sci(total / speed, 2)} s = "
                f"{duration(total / speed)} | {sci(total01, 2)}: {duration(total01 / speed)} |")
    return "\n".join(rows)


def value(kind, args, fmt):
    """One number: ratio|RUNS|N (RUNS: run4,run5,run6 or all) -> 'min-max' of best / best;
    production|N,THREADS|FIELD (the longest such run); deck_time|DECK|DT (DT a number or `deck`) ->
    the deck's time at the production speed."""
    if kind == "ratio":
        runs = [r for r, *_ in BENCH] if args[0] == "all" else args[0].split(",")
        return ratio_span(runs, int(args[1]))
    if kind == "production":
        n, threads = (int(x) for x in args[0].split(","))
        v = production_speed(n, threads)[args[1]]
    elif kind == "deck_time":
        dt = None if args[1] == "deck" else float(args[1])
        return duration(particle_steps(args[0], dt) / production_speed()["particle_steps_per_s"])
    else:
        raise KeyError(f"no perf value kind '{kind}'")
    return sci(v, int(fmt[1:])) if fmt.startswith("e") else f"{v:{fmt}}"


TABLES = {"perf_bench": table_bench, "perf_readme": table_readme, "perf_cost": table_cost}


# ---- harvest: the speeds that finished runs printed -----------------------------------------------

FINISHED = re.compile(r"run finished: (\d+) steps in ([0-9.]+) s .*?([0-9.e+]+) particle-steps/s")
THREADS = re.compile(r"execution space (\w+) \((\d+) threads?\)")
STARTED = re.compile(r"^# sheardem sweep (\S+ \S+):.*?(--restart)?(?: \(/proc/self/exe = (\S+)\))?$", re.M)


def harvest(folder):
    runs = []
    for log in sorted(glob.glob(os.path.join(folder, "**", "run.log"), recursive=True)):
        text = open(log).read()
        done, space, starts = FINISHED.findall(text), THREADS.findall(text), STARTED.findall(text)
        deck = os.path.join(os.path.dirname(log), "deck.resolved.toml")
        if not done or not space or not os.path.exists(deck):
            continue
        d = tomllib.load(open(deck, "rb"))
        steps, seconds, _ = done[-1]
        n = d["system"]["n_particles"]
        runs.append({"run": os.path.relpath(os.path.dirname(log), ROOT), "n": n, "phi": d["system"]["phi"],
                     "rate": d["shear"]["rate"], "dt": d["run"]["dt"], "backend": space[-1][0],
                     "threads": int(space[-1][1]), "started": starts[-1][0] if starts else None,
                     "restarted": bool(starts and starts[-1][1]), "steps": int(steps), "seconds": float(seconds),
                     "particle_steps_per_s": n * int(steps) / float(seconds)})
    return {"what": "the speed every finished run printed on its last line (run.log: 'run finished: S steps in T s'; "
                    "after a restart, of the steps since it), harvested by tools/perf_table.py harvest",
            "machine": "2 AMD EPYC cores, shared with builds and the other runs of the queue (one run per core at one "
                       "thread, the N 131072 phi0 0.84 run on both at two threads)",
            "runs": runs}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("print")
    p.add_argument("table", choices=sorted(TABLES))
    h = sub.add_parser("harvest")
    h.add_argument("folder")
    h.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.cmd == "print":
        print(TABLES[a.table]())
    else:
        data = harvest(a.folder)
        with open(a.out, "w") as f:
            json.dump(data, f, indent=1)
            f.write("\n")
        print(f"{len(data['runs'])} runs -> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
