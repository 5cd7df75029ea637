#!/usr/bin/env python3
"""CI: the reproduction JSON is re-derivable from the committed reduced files (issue 24).

    /usr/bin/python3 tools/reproduction/test_analyse.py

1. `analyse.py build` on a copy of the committed files of one point (phi0 0.84, 2.5e-5, N 16384, both
   seeds) gives, for that point, exactly the numbers of the committed docs/reproduction/fig2.json;
2. the same with one seed's large-band A altered in the copy must NOT agree (the comparison has power);
3. `sheardem anisotropy` (SHEARDEM_BIN, else build/openmp/bin/sheardem) refitting a committed file's
   float32 mean map gives its stored bands to 1e-3;
4. tables.py fills an empty table marker in place (the text before the next table survives);
5. tools/reproduction/tables.py --check: every generated number and table in README and docs equals
   the JSON;
6. every committed reduced file is < 2 MiB (analyse.MAX_FILE_BYTES), and its /blocks/E crop holds every
   bin of the large and meso bands' shells (n_crop >= their last shell; shape (blocks, n_crop + 1,
   2 n_crop + 1));
7. `analyse.py repack` on a copy of the largest committed file (N 131072) and of the largest-grid one
   gives the current layout (shuffle + gzip 9, crop at the meso band's last shell) under 1.9 MB with the
   same JSON numbers, and a second repack changes nothing.
Prints "N passed, M failed".
"""
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PY = sys.executable
POINT = ("fig2_low_084", "phi=0.84")


def same(a, b, path=""):
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k], f"{path}.{k}") for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same(x, y, path) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def point(js, phi, rate):
    for p in json.load(open(js))["points"]:
        if math.isclose(p["phi0"], phi) and math.isclose(p["rate"], rate):
            return p
    return None


def rebuild(data, out):
    subprocess.run([PY, os.path.join(HERE, "analyse.py"), "build", "--data-dir", data, "--json-dir", out],
                   check=True, stdout=subprocess.DEVNULL)
    return point(os.path.join(out, "fig2.json"), 0.84, 2.5e-5)


def strip(p):
    """The numbers of a point without the file paths (which name the data folder)."""
    q = json.loads(json.dumps(p))
    for r in q.get("runs", []):
        r.pop("data", None)
    return q


def main():
    passed = failed = 0

    def check(name, ok, msg=""):
        nonlocal passed, failed
        print(("PASS " if ok else "FAIL ") + name + (f": {msg}" if msg and not ok else ""))
        passed, failed = passed + ok, failed + (not ok)

    committed = point(os.path.join(ROOT, "docs", "reproduction", "fig2.json"), 0.84, 2.5e-5)
    src = sorted(glob.glob(os.path.join(ROOT, "docs", "reproduction", "data", *POINT, "seed*.h5")))
    check("committed point and files exist", committed is not None and len(src) >= 1, f"{len(src)} files")
    if committed is None or not src:
        print(f"{passed} passed, {failed} failed")
        sys.exit(1)
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "data", *POINT)
        os.makedirs(data)
        for s in src:
            shutil.copy(s, data)
        got = rebuild(os.path.join(tmp, "data"), os.path.join(tmp, "json"))
        check("build from the committed files reproduces fig2.json's point", same(strip(got), strip(committed)),
              f"large band {got and got['bands']['large']} vs {committed['bands']['large']}")
        with h5py.File(os.path.join(data, os.path.basename(src[0])), "r+") as f:
            f["anisotropy/bands/large/A"][...] = f["anisotropy/bands/large/A"][...] + 0.01
        bad = rebuild(os.path.join(tmp, "data"), os.path.join(tmp, "json2"))
        check("a changed file changes the point (the comparison has power)", not same(strip(bad), strip(committed)))
    sheardem = os.environ.get("SHEARDEM_BIN", os.path.join(ROOT, "build", "openmp", "bin", "sheardem"))
    env = dict(os.environ, OMP_PROC_BIND="false", OMP_NUM_THREADS="1")
    fit = subprocess.run([sheardem, "anisotropy", src[0]], capture_output=True, text=True, env=env)
    ok = fit.returncode == 0
    if ok:
        bands = json.loads(fit.stdout)["bands"]
        with h5py.File(src[0], "r") as f:
            stored = {b: float(f[f"anisotropy/bands/{b}/A"][0]) for b in bands}
        ok = all(abs(bands[b]["A"] - stored[b]) < 1e-3 for b in bands)
    check("sheardem anisotropy refits a committed file's map to its stored bands (1e-3)", ok,
          fit.stderr[-500:] if fit.returncode else f"{bands} vs {stored}")
    # a new, empty table marker must be filled in place, not swallow the text up to the next table's end
    sys.path.insert(0, HERE)
    import tables as tb
    text = ("a\n<!--table:fig2-->\n<!--/table-->\nkept text\n<!--table:fig2-->\n(old)\n<!--/table-->\nend\n")
    out = tb.render(text, [], "<test>")
    check("tables.py fills an empty table marker in place (text between tables survives)",
          "kept text" in out and out.count("<!--table:fig2-->") == 2 and out.endswith("<!--/table-->\nend\n"), out[-300:])
    r = subprocess.run([PY, os.path.join(HERE, "tables.py"), "--check"], capture_output=True, text=True)
    check("README and docs numbers equal the JSON (tables.py --check)", r.returncode == 0, r.stdout[-2000:])
    import analyse as an
    files = sorted(glob.glob(os.path.join(an.DATA, "*", "*", "seed*.h5")))
    big = [(os.path.getsize(p), os.path.relpath(p, ROOT)) for p in files if os.path.getsize(p) >= an.MAX_FILE_BYTES]
    check(f"every committed reduced file is < 2 MiB ({len(files)} files)", files and not big, str(big))
    bad = []
    for p in files:
        with h5py.File(p, "r") as f:
            nc = int(f["blocks"].attrs["n_crop"])
            need = max(int(f[f"anisotropy/bands/{b}"].attrs["shell_last"]) for b in an.CROP_BANDS)
            if nc < need or f["blocks/E"].shape[1:] != (nc + 1, 2 * nc + 1):
                bad.append((os.path.relpath(p, ROOT), nc, need, f["blocks/E"].shape))
    check("every file's blocks/E crop holds the large and meso bands' shells", not bad, str(bad))
    grid = lambda p: int(h5py.File(p, "r").attrs["grid"])  # noqa: E731
    picks = {max(files, key=os.path.getsize), max(files, key=lambda p: (grid(p), os.path.getsize(p)))}
    with tempfile.TemporaryDirectory() as tmp:
        for p in sorted(picks):
            q = os.path.join(tmp, os.path.basename(p))
            shutil.copy(p, q)
            an.repack(q)
            size = os.path.getsize(q)
            with open(q, "rb") as fh:
                first = fh.read()
            an.repack(q)
            with open(q, "rb") as fh:
                again = fh.read()
            a, b = an.read_compact(p), an.read_compact(q)
            a.pop("data"), b.pop("data")
            with h5py.File(q, "r") as f:
                nc = int(f["blocks"].attrs["n_crop"])
                meso = int(f["anisotropy/bands/meso"].attrs["shell_last"])
            check(f"repack of {os.path.relpath(p, an.DATA)} (grid {grid(p)}): {os.path.getsize(p)} -> {size} bytes "
                  f"(< 1.9 MB), same numbers, n_crop = the meso band's last shell, stable",
                  size < 1.9e6 and same(a, b) and nc == meso and first == again,
                  f"size {size}, same {same(a, b)}, n_crop {nc} meso {meso}, stable {first == again}")
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
