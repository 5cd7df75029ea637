#!/usr/bin/env python3
"""The verdict of scripts/gpu-check: reads what it wrote to OUT (tests.json, bench.json, scene.json),
compares the scene with the pack's reference and writes OUT/gpu-check.json. Standard library only:
the node has python3 and nothing else.

The scene rule (docs/performance.md section 5). The reference (docs/performance/gpu-check-reference.json,
made by `scripts/gpu-check --backend openmp --write-reference`) holds the scene run twice on the host
from the same packing: with the GPU's force shape (`--force-kernel gather`) and with the host's
(newton), whose sums run in another order. The two differ only by rounding, grown by the dynamics
over 2e4 steps: that difference d is the scale of "the same code, other rounding" (measured: 2e-7
to 6e-5 of each mean). A node's run passes an observable when |node - gather| <= 10 d + 1e-9 |gather|:
a device that computes what the host code computes differs from it by rounding at most, in another
order. It is bitwise when every column's final value equals the gather run's (a GPU that adds in the
Serial order, with no FMA contraction, can give that). The segment's own statistical error of each
mean (2 se, 2-14 % here: the means trend over the segment) is reported beside it, not used: a device
error of a few per cent would hide inside it.

    compare-scene.py --out OUT --pack PACK --backend B --device TEXT --seconds S --failed "A;B"
                     [--write-reference FILE]
"""
import argparse
import json
import math
import os
import sys

COMPARED = ["pressure", "shear_stress", "friction", "temperature", "temperature_rot", "coordination",
            "sliding_fraction", "kinetic_energy"]
FROM_STRAIN = 0.025  # the averages: the second half of the 0.05 segment (scripts/gpu-check)


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def tests_verdict(t):
    if t is None:
        return {"ran": False}
    cases = [c for s in t.get("testsuites", []) for c in s.get("testsuite", [])]
    failed = [f"{c.get('classname')}.{c.get('name')}" for c in cases if c.get("failures")]
    skipped = [f"{c.get('classname')}.{c.get('name')}" for c in cases
               if c.get("result") == "SKIPPED" or c.get("status") == "NOTRUN"]
    golden = {f"{c.get('classname')}.{c.get('name')}": {"state_digest": c.get("state_digest"),
                                                       "passed": not c.get("failures")}
              for c in cases if "state_digest" in c}
    return {"ran": True, "cases": len(cases), "failed": failed, "skipped": skipped,
            "passed": len(cases) - len(failed) - len(skipped), "golden": golden,
            "seconds": t.get("time")}


def bench_rows(b):
    if b is None:
        return None
    return [{k: r.get(k) for k in ("n", "backend", "threads", "steps", "particle_steps_per_s", "ns_per_particle_step",
                                   "neighbors_per_particle", "contacts_per_particle", "bytes_per_particle", "rebuilds")}
            for r in b.get("sheardem", [])]


def compare(scene, ref):
    if scene is None:
        return {"ran": False, "agrees": False, "why": "no scene.json (the scene run failed)"}
    if ref is None:
        return {"ran": True, "agrees": None, "why": "no reference in the pack (decks/gpu-check-reference.json)"}
    g, nw = ref["runs"]["gather"]["columns"], ref["runs"]["newton"]["columns"]
    c = scene["columns"]
    rows, ok = {}, True
    for k in COMPARED:
        d = abs(g[k]["mean"] - nw[k]["mean"])
        tol = 10 * d + 1e-9 * abs(g[k]["mean"])
        diff = c[k]["mean"] - g[k]["mean"]
        good = abs(diff) <= tol
        ok &= good
        rows[k] = {"node": c[k]["mean"], "node_se": c[k]["se"], "reference": g[k]["mean"], "reference_se": g[k]["se"],
                   "rounding_twin_difference": d, "difference": diff, "tolerance": tol,
                   "within_two_se": abs(diff) <= 2 * g[k]["se"],
                   "difference_over_tolerance": abs(diff) / tol if tol > 0 else (0.0 if diff == 0 else math.inf),
                   "agrees": good}
    bitwise = all(c[k]["final"] == g[k]["final"] for k in c if k in g)
    return {"ran": True, "agrees": ok, "bitwise_gather_reference": bitwise, "rows_used": scene["rows_used"],
            "strain_range": scene["strain_range"], "observables": rows,
            "rule": "|node - gather| <= 10 |gather - newton| + 1e-9 |gather|, per time-averaged observable "
                    "(0.025 <= strain <= 0.05); within_two_se: the segment's statistical error, for context"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--pack", required=True)
    ap.add_argument("--backend", required=True)
    ap.add_argument("--device", default="")
    ap.add_argument("--seconds", type=float, default=0)
    ap.add_argument("--failed", default="")
    ap.add_argument("--write-reference")
    a = ap.parse_args()
    out = a.out
    manifest = load(os.path.join(a.pack, "manifest.json")) or {}
    scene = load(os.path.join(out, "scene.json"))
    if a.write_reference:
        gather = load(a.write_reference + ".scene.json")
        newton = load(a.write_reference + ".newton.json")
        if gather is None or newton is None:
            print(f"compare-scene: --write-reference needs {a.write_reference}.scene.json and .newton.json",
                  file=sys.stderr)
            return 1
        ref = {"format": "sheardem-gpu-check-reference", "deck": "inputs/gpu_check_scene.toml",
               "from_strain": FROM_STRAIN, "made_with": {"commit": manifest.get("commit"), "backend": a.backend,
                                                         "device": a.device, "kokkos": manifest.get("kokkos")},
               "runs": {"gather": gather, "newton": newton},
               "how": "scripts/gpu-check --pack build/pack-openmp --backend openmp --write-reference FILE: "
                      "the scene with --force-kernel gather (scene.json) and with the host's newton shape"}
        for run in ref["runs"].values():
            run.pop("file", None)
        with open(a.write_reference, "w") as f:
            json.dump(ref, f, indent=1)
            f.write("\n")
        os.remove(a.write_reference + ".scene.json")
        os.remove(a.write_reference + ".newton.json")
        print(f"compare-scene: wrote the reference {a.write_reference}", file=sys.stderr)
    ref = load(a.write_reference) if a.write_reference else load(os.path.join(a.pack, "decks", "gpu-check-reference.json"))
    tests = tests_verdict(load(os.path.join(out, "tests.json")))
    scene_v = compare(scene, ref)
    failed = [f for f in a.failed.split(";") if f.strip()]
    if tests.get("failed"):
        failed.append("tests: " + ", ".join(tests["failed"]))
    if scene_v.get("agrees") is False:
        bad = [k for k, r in scene_v.get("observables", {}).items() if not r["agrees"]]
        failed.append("scene: " + (", ".join(bad) if bad else scene_v.get("why", "")))
    verdict = {"format": "sheardem-gpu-check", "backend": a.backend, "device": a.device, "seconds": a.seconds,
               "pack": {k: manifest.get(k) for k in ("commit", "tree_changed", "kokkos", "nvcc", "arch", "total_bytes",
                                                     "glibc_needed", "cuda_runtime")},
               "tests": tests, "bench": bench_rows(load(os.path.join(out, "bench.json"))), "scene": scene_v,
               "failed": failed, "passed": not failed}
    with open(os.path.join(out, "gpu-check.json"), "w") as f:
        json.dump(verdict, f, indent=1)
        f.write("\n")
    t = tests
    print(f"tests: {t.get('passed', 0)} passed, {len(t.get('failed', []))} failed, {len(t.get('skipped', []))} skipped"
          if t.get("ran") else "tests: did not run")
    for name, g in t.get("golden", {}).items():
        print(f"  golden {name}: state digest {g['state_digest']} {'(the recorded one)' if g['passed'] else 'DIFFERS'}")
    for r in verdict["bench"] or []:
        print(f"bench N {r['n']}: {r['particle_steps_per_s']:.4g} particle-steps/s on {r['backend']} "
              f"({r['bytes_per_particle']:.0f} B/particle)")
    if scene_v.get("observables"):
        print(f"scene: {'agrees' if scene_v['agrees'] else 'DISAGREES'} with the reference"
              f"{' (bitwise the gather run)' if scene_v['bitwise_gather_reference'] else ''}")
        for k, r in scene_v["observables"].items():
            print(f"  {k:>16}: {r['node']:.6g} vs {r['reference']:.6g}  |diff|/tol {r['difference_over_tolerance']:.3f}"
                  f"{'' if r['agrees'] else '  <- outside'}")
    elif scene_v.get("why"):
        print("scene: " + scene_v["why"])
    print("PASSED" if not failed else "FAILED: " + "; ".join(failed))
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
