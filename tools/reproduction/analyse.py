#!/usr/bin/env python3
"""The paper's claims at the paper's rates: the numbers behind docs/reproduction.md (issue 24).

Two stages, so that every JSON is re-derivable from committed files alone:

    /usr/bin/python3 tools/reproduction/analyse.py reduce [--out-root out/reproduction] [--data-dir D]
    /usr/bin/python3 tools/reproduction/analyse.py build  [--data-dir D] [--json-dir docs/reproduction]
    /usr/bin/python3 tools/reproduction/analyse.py        # both
    /usr/bin/python3 tools/reproduction/analyse.py repack FILE...  # a compact file into the current layout, in place

reduce (needs the runs and the binary): for every finished run of inputs/reproduction/*.toml (folders
<out-root>/<deck>/<point>/seed<k>/ with run.complete and snapshot_*.h5) it runs `sheardem spectrum` on
the 101 snapshots of 1 <= strain <= 2 (the stage's estimator: lattice-unbiased A_j per shell, the
bands box / large / meso / grain, k_half, block-jackknife errors; this script computes no
anisotropy itself) and on each half of the window, `sheardem spectrum --field density` (S(k)), the
claims of tools/reproduction/claims.py (exponent, tilt, decorrelation, T trend, profile) and the
time-series means (T, p, sigma_xy, mu, Z over 1 <= strain <= 2, 10 block means), and writes one
compact HDF5 per run, D/<deck>/<point>/seed<k>.h5 (default D = docs/reproduction/data):
    every dataset of the spectrum file but /blocks, the maps as float32; /blocks/E: the block means
    merged to <= 20 blocks, cropped to rows a = 0 .. n_crop, columns b = -n_crop .. n_crop (the half
    plane), n_crop = the last shell of the large and meso bands (every bin of their shells: the jackknife
    inputs of those bands), float32; /halves/<lo>-<hi>/bands/<name>/{A,A_se}; /structure: S(k) shells,
    per-shell A and bands; attributes run (JSON: deck values), observables (JSON), claims (JSON).
    Storage (h5_create, put): datasets of >= 4096 values (the maps, blocks/E) shuffle + gzip 9 in one
    chunk per map / per block, smaller ones contiguous; HDF5 1.8 format (its groups take ~30 kB less
    metadata than the 1.6 one), no object times (the same values give the same bytes). So a file stays
    < 2 MiB (MAX_FILE_BYTES, test_analyse) at N 131072 (grid 398: 1.88 MB). `repack` rewrites a file
    written before this layout (crop 1.6 / dk, gzip 4) into it: the same values, every attribute kept.
build (committed files only): reads D and writes
    fig1.json (the N series), fig2.json (the 3 x 3 grid at N 16384), fig2_N131072.json (the grid at the paper's
    N 131072: fig2_N131072_{low,high} and paper_N131072), dt_paper_rate.json (dt 4e-3 against
    0.1 at 2.5e-5), dt_check.json (dt 0.02 against 0.1 at 2.5e-4), paper_N131072.json (issue 25), every point with `bands` (per band:
    seed mean, se by the seed-ensemble rule, systematic, verdict), `k_half`, `A_k` (per shell, k d_m < 1),
    the grain-weighted j >= 3 index (not a verdict), observables, claims. The claims table of
    docs/reproduction.md (one row per claim, its numbers and its verdict rule) is tools/reproduction/tables.py.
The verdict rule is the plot tool's (tools/plot/sheardem_plot/analysis.py: anisotropy_verdict), on the
large band.
"""
import argparse
import glob
import json
import math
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
import sheardem_summary as summ  # noqa: E402  (the time-series means, one place)
sys.path.insert(0, HERE)
import claims as cl  # noqa: E402

K_MAX = 3.2          # as the decks' [spectrum] k_max
CROP_BANDS = ("large", "meso")  # blocks/E keeps every bin of these bands' shells (their jackknife inputs)
MAX_BLOCKS = 20    # >= the jackknife's 10 groups
BANDS = ("box", "large", "meso", "grain")
A_K_MAX = 1.0        # A(k) reported per shell below this k d_m
DATA = os.path.join(ROOT, "docs", "reproduction", "data")
MAX_FILE_BYTES = 2 * 1024 ** 2  # every committed compact file is smaller (test_analyse)
COMPRESS_MIN = 4096  # values; below, a dataset is contiguous (a chunk index costs more than gzip saves)


# ---------------------------------------------------------------------------------------------
# reduce: run folders -> compact files

def sheardem_spectrum(sheardem, run, out, lo, hi, field="velocity"):
    if os.path.exists(out) and os.path.getmtime(out) > os.path.getmtime(os.path.join(run, "run.complete")):
        return out
    snaps = sorted(glob.glob(os.path.join(run, "snapshot_*.h5")))
    cmd = [sheardem, "spectrum", *snaps, "--k-max", str(K_MAX), "--strain-min", str(lo), "--strain-max", str(hi),
           "--field", field, "--out", out, "--quiet"]
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1"), OMP_PROC_BIND="false")
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return out


def run_info(run):
    deck = tomllib.load(open(os.path.join(run, "deck.resolved.toml"), "rb"))
    return {"phi0": deck["system"]["phi"], "rate": deck["shear"]["rate"], "N": deck["system"]["n_particles"],
            "dt": deck["run"]["dt"], "seed": deck["system"]["seed"], "L": deck["system"]["derived"]["box_length"],
            "steps": deck["run"]["derived"]["steps"]}


def merged_blocks(E, count, max_blocks):
    """Pairs of consecutive block means merged (count-weighted) until at most max_blocks remain."""
    E, count = np.asarray(E, float), np.asarray(count, float)
    while len(count) > max_blocks:
        n = len(count) // 2 * 2
        c2 = count[:n].reshape(-1, 2).sum(1)
        E2 = (E[:n].reshape(-1, 2, E.shape[1]) * count[:n].reshape(-1, 2, 1)).sum(1) / c2[:, None]
        if n < len(count):
            E2, c2 = np.vstack([E2, E[n:]]), np.concatenate([c2, count[n:]])
        E, count = E2, c2
    return E, count


def h5_create(path):
    """A compact file, open for writing: HDF5 1.8 format, no object times in its headers."""
    fapl = h5py.h5p.create(h5py.h5p.FILE_ACCESS)
    fapl.set_libver_bounds(h5py.h5f.LIBVER_V18, h5py.h5f.LIBVER_V18)
    fcpl = h5py.h5p.create(h5py.h5p.FILE_CREATE)
    fcpl.set_obj_track_times(False)
    return h5py.File(h5py.h5f.create(os.fsencode(path), h5py.h5f.ACC_TRUNC, fcpl=fcpl, fapl=fapl))


def group(parent, name):
    """parent[name], created (with its missing parents) without object times."""
    g = parent
    for part in name.strip("/").split("/"):
        if part not in g:
            gcpl = h5py.h5p.create(h5py.h5p.GROUP_CREATE)
            gcpl.set_obj_track_times(False)
            h5py.h5g.create(g.id, part.encode(), gcpl=gcpl)
        g = g[part]
    return g


def put(dst, name, data, dtype=None):
    """A dataset of a compact file: >= COMPRESS_MIN values shuffle + gzip 9, one chunk per map (per
    block for a 3-d array), else contiguous; no object times."""
    data = np.asarray(data) if dtype is None else np.asarray(data, dtype=dtype)
    kw = {}
    if data.ndim >= 1 and data.size >= COMPRESS_MIN:
        kw = dict(compression="gzip", compression_opts=9, shuffle=True,
                  chunks=(1,) + data.shape[1:] if data.ndim >= 3 else data.shape)
    parent, _, leaf = name.strip("/").rpartition("/")
    return (group(dst, parent) if parent else dst).create_dataset(leaf, data=data, track_times=False, **kw)


def copy_attrs(src, dst, override=None):
    """Every attribute of src onto dst, with its HDF5 type (override: {name: new value})."""
    for k in src.attrs:
        dst.attrs.create(k, (override or {}).get(k, src.attrs[k]), dtype=src.attrs.get_id(k).dtype)


def n_crop_of(bands, grid):
    """The crop of /blocks/E: the last shell of CROP_BANDS (bands: the file's /anisotropy/bands). A bin
    (a, b) of shell j has round(|n|) = j, n = (a, b + delta), |delta| <= 1/2, so |a| <= j and |b| <= j:
    rows a = 0 .. n_crop and columns b = -n_crop .. n_crop hold every bin of those shells."""
    last = max(int(bands[b].attrs["shell_last"]) for b in CROP_BANDS)
    return max(1, min(grid // 2 - 1, last))


def blocks_note(nc):
    return (f"block means of the map, merged to <= {MAX_BLOCKS} blocks, cropped to rows a = 0 .. n_crop and "
            f"columns b = -n_crop .. n_crop, n_crop = {nc}, the last shell of the {' and '.join(CROP_BANDS)} bands "
            "(every bin of their shells): the jackknife inputs of those bands")


def copy_spectrum(src, dst, prefix=""):
    """Every dataset of a spectrum file but /blocks into dst (maps as float32), with attributes."""
    def visit(name, obj):
        if name.startswith("blocks"):
            return
        if isinstance(obj, h5py.Dataset):
            data = obj[()]
            if name.startswith("map/") and data.dtype == np.float64:
                data = data.astype(np.float32)
            d = put(dst, prefix + name, data)
        else:
            d = group(dst, prefix + name)
        copy_attrs(obj, d)
    src.visititems(visit)
    copy_attrs(src, dst[prefix] if prefix else dst)


def write_compact(path, run, spec, halves, sk, info, observables, claims_out):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    with h5py.File(spec, "r") as s, h5_create(tmp) as f:
        copy_spectrum(s, f)
        G = int(s.attrs["grid"])
        K = G // 2
        nc = n_crop_of(s["anisotropy/bands"], G)
        E, count = merged_blocks(s["blocks/E"][()], s["blocks/count"][()], MAX_BLOCKS)
        E = E.reshape(len(count), G, G)[:, K:K + nc + 1, K - nc:K + nc + 1]  # a = 0..nc, b = -nc..nc
        g = group(f, "blocks")
        put(g, "E", E, np.float32)
        put(g, "count", count)
        g.attrs["rows"] = "a = 0 .. n_crop (half plane; E(-a, -b) = E(a, b))"
        g.attrs["columns"] = "b = -n_crop .. n_crop"
        g.attrs["n_crop"] = nc
        g.attrs["note"] = blocks_note(nc)
        for (lo, hi), hp in halves:
            with h5py.File(hp, "r") as h:
                for b in BANDS:
                    for k in ("A", "A_se"):
                        put(f, f"halves/{lo}-{hi}/bands/{b}/{k}", h[f"anisotropy/bands/{b}/{k}"][()])
        with h5py.File(sk, "r") as h:
            for name in ("shells/k", "shells/E", "shells/E_se", "anisotropy/A", "anisotropy/A_se"):
                put(f, f"structure/{name}", h[name][()])
            for b in BANDS:
                for k in ("A", "A_se", "systematic"):
                    put(f, f"structure/anisotropy/bands/{b}/{k}", h[f"anisotropy/bands/{b}/{k}"][()])
        f.attrs["run"] = json.dumps(dict(info, run=os.path.relpath(run, ROOT)))
        f.attrs["observables"] = json.dumps(observables)
        f.attrs["claims"] = json.dumps(claims_out, default=float)
    os.replace(tmp, path)


def _blocks_view(f, nc):
    """blocks/E of an open compact file cut to the crop nc (<= the file's)."""
    c = int(f["blocks"].attrs["n_crop"])
    return f["blocks/E"][:, :nc + 1, c - nc:c + nc + 1]


def _same(x, y):
    """Equal values, bit for bit for numbers (NaN included)."""
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype.kind in "biufc":
        return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()
    return x.shape == y.shape and bool(np.all(x == y))


def repack(path):
    """Rewrites a compact file in place in the current layout (write_compact's): blocks/E cut to
    n_crop_of (never widened), every dataset stored by put, every attribute kept with its type (the
    blocks' n_crop and note updated). Every value is checked bit for bit against the old file before it
    is replaced. Returns (bytes before, bytes after)."""
    tmp = path + ".tmp"
    try:
        nc = _repack_to(path, tmp)
        _check_repack(path, tmp, nc)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    before = os.path.getsize(path)
    os.replace(tmp, path)
    return before, os.path.getsize(path)


def _repack_to(path, tmp):
    with h5py.File(path, "r") as s, h5_create(tmp) as d:
        old = int(s["blocks"].attrs["n_crop"])
        nc = min(old, n_crop_of(s["anisotropy/bands"], int(s.attrs["grid"])))

        def visit(name, o):
            if isinstance(o, h5py.Dataset):
                copy_attrs(o, put(d, name, _blocks_view(s, nc) if name == "blocks/E" else o[()], o.dtype))
            else:
                copy_attrs(o, group(d, name),
                           {"n_crop": nc, "note": blocks_note(nc)} if name == "blocks" and nc != old else None)
        s.visititems(visit)
        copy_attrs(s, d)
    return nc


def _need(ok, path, what):
    if not ok:
        raise ValueError(f"repack {path}: {what} differs; the file is left as it was")


def _check_repack(path, tmp, nc):
    """Every object, value and attribute of tmp as in path (blocks/E cut to nc)."""
    with h5py.File(path, "r") as s, h5py.File(tmp, "r") as d:
        old = int(s["blocks"].attrs["n_crop"])
        names = []
        s.visit(names.append)
        other = []
        d.visit(other.append)
        _need(sorted(names) == sorted(other), path, f"the objects ({set(names) ^ set(other)})")
        for name in names + [""]:
            a, b = (s[name], d[name]) if name else (s, d)
            if isinstance(a, h5py.Dataset):
                x = _blocks_view(s, nc) if name == "blocks/E" else a[()]
                y = b[()]
                _need(x.dtype == y.dtype and _same(x, y), path, name)
            for k in a.attrs:
                if name == "blocks" and k in ("n_crop", "note") and nc != old:
                    continue
                ia, ib = a.attrs.get_id(k), b.attrs.get_id(k)
                _need(ia.dtype == ib.dtype and ia.shape == ib.shape, path, f"the type of {name}/@{k}")
                _need(_same(a.attrs[k], b.attrs[k]), path, f"{name}/@{k}")
            _need(set(a.attrs) == set(b.attrs), path, f"the attribute names of {name or '/'}")


def observables_of(run):
    m = summ.run_means(run, 1.0, 2.0)
    return {k: {"mean": float(v[0]), "se": float(v[1])} for k, v in m.items()}


def slim_claims(c):
    """The claims' numbers without their long curves (the JSON stays readable)."""
    out = {}
    for name, v in c.items():
        if not isinstance(v, dict):
            continue
        if name == "decorrelation":
            out[name] = {k: v[k] for k in ("measures", "k_max_used", "n_max", "spacing") if k in v}
            for part in ("all", "nx0", "nx_nonzero", "lab_frame"):
                if part in v:
                    out[name][part] = {k: x for k, x in v[part].items() if not isinstance(x, list)}
            out[name]["controls"] = {k: ({kk: x for kk, x in cv.items() if not isinstance(x, list)}
                                         if isinstance(cv, dict) else cv)
                                     for k, cv in v.get("controls", {}).items()}
        elif name == "tilt":
            out[name] = {"measures": v["measures"], "bands": v["bands"]}
        elif name == "exponent":
            out[name] = {k: v[k] for k in ("measures", "band", "shells", "axes", "diagonals", "axes_minus_diagonals",
                                          "widest_single_power_law") if k in v}
        elif name == "structure_factor":
            out[name] = {k: x for k, x in v.items() if k != "low_k"}
        else:
            out[name] = {k: x for k, x in v.items() if not isinstance(x, list)}
    return out


def reduce(out_root, data_dir, sheardem):
    for done in sorted(glob.glob(os.path.join(out_root, "*", "*", "seed*", "run.complete"))):
        run = os.path.dirname(done)
        rel = os.path.relpath(run, out_root)
        dest = os.path.join(data_dir, rel + ".h5")
        if os.path.exists(dest) and os.path.getmtime(dest) > os.path.getmtime(done):
            continue
        info = run_info(run)
        spec = sheardem_spectrum(sheardem, run, os.path.join(run, "spectrum_snapshots.h5"), 1.0, 2.0)
        halves = [((lo, hi), sheardem_spectrum(sheardem, run, os.path.join(run, f"spectrum_snapshots_{lo}-{hi}.h5"),
                                              lo, hi)) for lo, hi in ((1.0, 1.5), (1.5, 2.0))]
        sk = sheardem_spectrum(sheardem, run, os.path.join(run, "structure_snapshots.h5"), 1.0, 2.0, "density")
        c = cl.run_all(run, spectrum=spec, sk=sk)
        c["structure_factor"] = cl.structure_factor_summary(sk)
        write_compact(dest, run, spec, halves, sk, info, observables_of(run), slim_claims(c))
        print(f"reduced {rel} -> {os.path.relpath(dest, ROOT)} ({os.path.getsize(dest) / 1e3:.0f} kB)")


# ---------------------------------------------------------------------------------------------
# build: compact files -> JSON

def one(x):
    return float(np.asarray(x).reshape(-1)[0])


def read_compact(path):
    with h5py.File(path, "r") as f:
        a = f["anisotropy"]
        r = json.loads(f.attrs["run"])
        r["data"] = os.path.relpath(path, ROOT)
        r["bands"] = {}
        for b in BANDS:
            g = a[f"bands/{b}"]
            r["bands"][b] = {k: one(g[k]) for k in ("A", "A_se", "A_se_fit", "A_se_jackknife", "systematic")}
            r["bands"][b].update(k_min=float(g.attrs["k_min"]), k_max=float(g.attrs["k_max"]),
                                 shells=str(g.attrs["shells"]))
        r["k_half"] = {k: one(a[f"length/{k}"]) for k in ("k_half", "k_half_se", "k_half_systematic")}
        k, A, se = a["k"][()], a["A"][()], a["A_se"][()]
        sel = k < A_K_MAX
        r["A_k"] = {"k": [float(x) for x in k[sel]], "A": [float(x) for x in A[sel]], "A_se": [float(x) for x in se[sel]]}
        r["grain_weighted_index_j3"] = {"A": one(a["index_j3"]), "A_se": one(a["index_j3_se"]),
                                        "note": "inverse-variance mean over all shells j >= 3: dominated by k d_m > 1; "
                                                "not a verdict"}
        r["legacy_ratio_biased"] = one(a["legacy_index"])
        r["tau_int_samples"] = one(f["errors/tau_int"])
        r["n_samples"] = int(np.asarray(f.attrs["n_samples"]).reshape(-1)[0])
        r["halves"] = []
        for name in sorted(f["halves"]):
            lo, hi = (float(x) for x in name.split("-"))
            r["halves"].append({"strain": [lo, hi], "bands": {b: {k: one(f[f"halves/{name}/bands/{b}/{k}"])
                                                                   for k in ("A", "A_se")} for b in BANDS}})
        s = f["structure"]
        r["structure_factor"] = {"bands": {b: {k: one(s[f"anisotropy/bands/{b}/{k}"]) for k in ("A", "A_se", "systematic")}
                                           for b in BANDS}}
        sk, S, Sse = s["shells/k"][()], s["shells/E"][()], s["shells/E_se"][()]
        for b, (lo, hi) in {"large": (0, 0.5), "meso": (0.5, 1.5)}.items():
            m = (sk >= lo) & (sk < hi)
            r["structure_factor"]["bands"][b]["S_mean"] = float(S[m].mean()) if m.any() else float("nan")
        r["observables"] = json.loads(f.attrs["observables"])
        r["claims"] = json.loads(f.attrs["claims"])
    return r


def ensemble(values, ses):
    v = [x for x in values if x is not None and math.isfinite(x)]
    s = [y for x, y in zip(values, ses) if x is not None and math.isfinite(x)]
    if not v:
        return {"mean": float("nan"), "se": float("nan")}
    e = st.seed_ensemble(v, s)
    return {"mean": float(e["mean"]), "se": float(e["se"]), "seeds_used": len(v)}


def verdict(A, se, syst):
    return an.anisotropy_verdict(A, se, 3.0, 0.05, systematic=syst)


def point_of(rows):
    r0 = rows[0]
    p = {k: r0[k] for k in ("phi0", "rate", "N", "dt", "L")}
    p["seeds"] = [r["seed"] for r in rows]
    p["bands"] = {}
    for b in BANDS:
        e = ensemble([r["bands"][b]["A"] for r in rows], [r["bands"][b]["A_se"] for r in rows])
        syst = max(r["bands"][b]["systematic"] for r in rows)
        v = verdict(e["mean"], e["se"], syst)
        p["bands"][b] = {"A": e["mean"], "A_se": e["se"], "systematic": syst, "k_min": r0["bands"][b]["k_min"],
                         "k_max": r0["bands"][b]["k_max"], "shells": r0["bands"][b]["shells"],
                         "verdict": v["verdict"], "z": v["z"],
                         "per_seed": [[r["bands"][b]["A"], r["bands"][b]["A_se"]] for r in rows]}
    p["verdict"] = p["bands"]["large"]["verdict"]
    p["verdict_text"] = (f"large band (k d_m < {r0['bands']['large']['k_max']:g}): "
                         + verdict(p["bands"]["large"]["A"], p["bands"]["large"]["A_se"],
                                   p["bands"]["large"]["systematic"])["text"])
    kh = ensemble([r["k_half"]["k_half"] for r in rows], [r["k_half"]["k_half_se"] for r in rows])
    p["k_half"] = {"k_half": kh["mean"], "k_half_se": kh["se"],
                   "k_half_systematic": max(r["k_half"]["k_half_systematic"] for r in rows)}
    nk = min(len(r["A_k"]["k"]) for r in rows)
    p["A_k"] = {"k": r0["A_k"]["k"][:nk], "A": [], "A_se": []}
    for j in range(nk):
        e = ensemble([r["A_k"]["A"][j] for r in rows], [r["A_k"]["A_se"][j] for r in rows])
        p["A_k"]["A"].append(e["mean"])
        p["A_k"]["A_se"].append(e["se"])
    g = ensemble([r["grain_weighted_index_j3"]["A"] for r in rows], [r["grain_weighted_index_j3"]["A_se"] for r in rows])
    p["grain_weighted_index_j3"] = {"A": g["mean"], "A_se": g["se"], "note": r0["grain_weighted_index_j3"]["note"]}
    p["observables"] = {k: ensemble([r["observables"][k]["mean"] for r in rows], [r["observables"][k]["se"] for r in rows])
                        for k in r0["observables"]}
    p["structure_factor"] = {b: ensemble([r["structure_factor"]["bands"][b]["A"] for r in rows],
                                         [r["structure_factor"]["bands"][b]["A_se"] for r in rows]) for b in BANDS}
    for b in ("large", "meso"):
        p["structure_factor"][b]["S_mean"] = float(np.mean([r["structure_factor"]["bands"][b]["S_mean"] for r in rows]))
    p["halves"] = [{"strain": h["strain"], "large": ensemble([r["halves"][i]["bands"]["large"]["A"] for r in rows],
                                                             [r["halves"][i]["bands"]["large"]["A_se"] for r in rows])}
                   for i, h in enumerate(r0["halves"])]

    def claim(path, se_path):
        vals, ses = [], []
        for r in rows:
            c = r["claims"]
            try:
                v, s = c, c
                for k in path:
                    v = v[k]
                for k in se_path:
                    s = s[k]
                vals.append(float(v))
                ses.append(float(s))
            except (KeyError, TypeError):
                pass
        return ensemble(vals, ses) if vals else None
    p["exponent"] = {w: claim(("exponent", w, "alpha"), ("exponent", w, "alpha_se")) for w in ("shells", "axes", "diagonals")}
    p["exponent"]["axes_minus_diagonals"] = claim(("exponent", "axes_minus_diagonals", "difference"),
                                                  ("exponent", "axes_minus_diagonals", "difference_se"))
    p["exponent"]["band"] = r0["claims"].get("exponent", {}).get("band")
    p["tilt"] = {b: claim(("tilt", "bands", b, "t"), ("tilt", "bands", b, "t_se")) for b in BANDS}
    p["decorrelation_strain"] = claim(("decorrelation", "all", "decorrelation_strain"),
                                      ("decorrelation", "all", "decorrelation_strain_se"))
    p["decorrelation_controls_passed"] = all(
        cv.get("passed", False) for r in rows for cv in r["claims"].get("decorrelation", {}).get("controls", {}).values()
        if isinstance(cv, dict))
    p["T_trend"] = {"relative_drift": claim(("temperature_trend", "relative_drift"), ("temperature_trend", "relative_drift_se")),
                    "slope": claim(("temperature_trend", "slope"), ("temperature_trend", "slope_se")),
                    "verdicts": [r["claims"].get("temperature_trend", {}).get("verdict") for r in rows]}
    p["profile"] = {"slope_over_rate": claim(("profile", "slope_over_rate"), ("profile", "slope_over_rate_se")),
                    "r2_min": min((r["claims"].get("profile", {}).get("r2_min", float("nan")) for r in rows),
                                  default=float("nan"))}
    p["runs"] = rows
    return p


def build(data_dir, json_dir):
    points = {}
    for path in sorted(glob.glob(os.path.join(data_dir, "*", "*", "seed*.h5"))):
        deck = os.path.relpath(path, data_dir).split(os.sep)[0]
        r = read_compact(path)
        key = (deck, r["phi0"], r["rate"], r["N"], r["dt"])
        points.setdefault(key, []).append(r)
    figs = {"fig1": [], "fig2": [], "dt_paper_rate": [], "dt_check": []}
    for (deck, phi, rate, N, dt), rows in sorted(points.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2], kv[0][3], kv[0][4])):
        rows.sort(key=lambda r: r["seed"])
        # fig2_N131072_*: the grid at the paper's N (issue 25), with paper_N131072's point (0.84, 2.5e-5)
        name = ("fig2_N131072" if deck.startswith("fig2_N131072") else "fig1" if deck.startswith("fig1")
                else "fig2" if deck.startswith("fig2") else deck)
        figs.setdefault(name, []).append((deck, rows))  # any other deck: <deck>.json (paper_N131072)
        if deck == "paper_N131072":
            figs.setdefault("fig2_N131072", []).append((deck, rows))
    # Fig. 1's two decks (seed 1 and seed 2) are one series: one point per N
    out = {}
    for name, items in figs.items():
        merged = {}
        for deck, rows in items:
            r0 = rows[0]
            merged.setdefault((r0["phi0"], r0["rate"], r0["N"], r0["dt"]), []).extend(rows)
        entries = [point_of(sorted(rows, key=lambda r: r["seed"])) for _, rows in sorted(merged.items())]
        if not entries:
            continue
        out[name] = entries
        with open(os.path.join(json_dir, f"{name}.json"), "w") as f:
            json.dump({"figure": name, "command": "tools/reproduction/analyse.py build", "data": os.path.relpath(data_dir, ROOT),
                       "points": entries}, f, indent=1, default=float)
        print(f"wrote {os.path.relpath(os.path.join(json_dir, name + '.json'), ROOT)} ({len(entries)} points)")
        for e in entries:
            b = e["bands"]
            print(f"  {name}: phi0 {e['phi0']} rate {e['rate']:g} N {e['N']} dt {e['dt']} seeds {e['seeds']}: "
                  + "  ".join(f"{n} {b[n]['A']:+.3f}+-{b[n]['A_se']:.3f}" for n in BANDS)
                  + f"  k_half {e['k_half']['k_half']:.3f}+-{e['k_half']['k_half_se']:.3f} -> {e['verdict']}")
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", nargs="?", choices=("reduce", "build", "all", "repack"), default="all")
    p.add_argument("files", nargs="*", help="repack: the compact files to rewrite in place")
    p.add_argument("--out-root", default=os.path.join(ROOT, "out", "reproduction"))
    p.add_argument("--data-dir", default=DATA)
    p.add_argument("--json-dir", default=os.path.join(ROOT, "docs", "reproduction"))
    p.add_argument("--sheardem", default=os.environ.get("SHEARDEM_BIN",
                                                         os.path.join(ROOT, "build", "openmp", "bin", "sheardem")))
    a = p.parse_args()
    if a.stage == "repack":
        for path in a.files:
            before, after = repack(path)
            print(f"repacked {os.path.relpath(path, ROOT)}: {before} -> {after} bytes")
        return
    if a.stage in ("reduce", "all"):
        reduce(a.out_root, a.data_dir, a.sheardem)
    if a.stage in ("build", "all"):
        os.makedirs(a.json_dir, exist_ok=True)
        build(a.data_dir, a.json_dir)


if __name__ == "__main__":
    main()
