#!/usr/bin/env python3
"""Numbers in the docs, generated from the reproduction JSON, and a check that they agree (issue 24).

    /usr/bin/python3 tools/reproduction/tables.py --check   # exit 1 naming every number that disagrees
    /usr/bin/python3 tools/reproduction/tables.py --write   # rewrite them from the JSON

Two kinds of markers in README.md, docs/reproduction.md, docs/results.md and docs/theory.md:
  <!--table:NAME-->...<!--/table-->      a whole table (NAME below: fig1, fig2, dt, claims)
  <!--v FILE|SELECT|PATH|FMT-->...<!--/v-->   one number: the point of docs/reproduction/FILE.json whose
      fields match SELECT (k=v,k=v; numbers compared as floats), PATH into it (dots), FMT one of
      pm2 / pm3 (a dict with A/A_se or mean/se, or k_half/k_half_se -> "x ± se"), f2 / f3 / g3 (a number),
      v (a verdict string).
Text between the markers is generated; everything else is prose.
"""
import argparse
import json
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
JSON_DIR = os.path.join(ROOT, "docs", "reproduction")
DOCS = ["README.md", "docs/reproduction.md", "docs/results.md", "docs/theory.md"]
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
    s_txt = f"{s:.{nd}f}" if s is not None and math.isfinite(s) else "?"
    return f"{x:+.{nd}f} ± {s_txt}" if nd >= 0 else f"{x} ± {s_txt}"


def fmt(v, f):
    if f.startswith("pm"):
        return pm(v, int(f[2:]))
    if f == "v":
        return str(v)
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return {"f2": "{:.2f}", "f3": "{:.3f}", "g3": "{:.3g}", "d": "{:d}"}[f].format(v)


def select(name, sel):
    data = load(name)
    if data is None:
        raise KeyError(f"docs/reproduction/{name}.json is missing")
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
    name, sel, path, f = spec.split("|")
    v = select(name, sel)
    for k in path.split("."):
        v = v[int(k)] if isinstance(v, list) else v[k]
    return fmt(v, f)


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
                    f"{pm(b['grain'], 3)} | {pm(b['box'], 2)} | {pm(p['k_half'], 2)} | {pm(p['grain_weighted_index_j3'], 3)} |")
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
                    f"{pm(b['meso'], 3)} | {pm(b['grain'], 3)} | {pm(p['k_half'], 2)} | {pm(p['grain_weighted_index_j3'], 3)} |")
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


TABLES = {"fig2": table_fig2, "fig1": table_fig1, "dt": table_dt}

TABLE_RE = re.compile(r"(<!--table:(\w+)-->\n)(.*?)(\n<!--/table-->)", re.S)
VALUE_RE = re.compile(r"(<!--v ([^>]*?)-->)(.*?)(<!--/v-->)", re.S)


def render(text, problems, where):
    def t(m):
        name = m.group(2)
        new = TABLES[name]() if name in TABLES else f"(unknown table {name})"
        if new != m.group(3):
            problems.append(f"{where}: table {name} differs from the JSON")
        return m.group(1) + new + m.group(4)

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
    a = ap.parse_args()
    problems, count = [], 0
    for rel in DOCS:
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
        print(f"{count} generated numbers and tables in {len(DOCS)} docs: {len(problems)} disagree with the JSON")
        sys.exit(1 if problems else 0)
    print(f"rewrote {count} generated numbers and tables ({len(problems)} were stale)")


if __name__ == "__main__":
    main()
