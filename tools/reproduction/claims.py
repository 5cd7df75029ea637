#!/usr/bin/env python3
"""Measurements of the paper's claims that the spectrum stage does not test, one function each.

    /usr/bin/python3 tools/reproduction/claims.py RUN_DIR [--spectrum FILE] [--sk FILE] [--k-max 0.5]
                                                   [--no-controls] [--only NAME[,NAME]]

prints one JSON object (NaN where a number cannot be had, as the other reproduction JSONs). Importable:

    sys.path.insert(0, "<repo>/tools/reproduction"); import claims
    claims.exponent(spec)                     E(k) ~ k^-alpha on the mesoscale: shells, axes, diagonals
    claims.tilt(spec, bands=None)             the sin 2 theta harmonic of E(k) per shell and per band
    claims.decorrelation(run_dir, k_max=0.5)  the strain over which the nonaffine modes decorrelate
    claims.temperature_trend(run_dir, 1, 2)   dT/dgamma over the window, with a time-correlation-honest se
    claims.profile(run_dir)                   u_x(y) per snapshot: slope / rate, R^2
    claims.structure_factor_summary(sk_file)  S(k) from a `sheardem spectrum --field density` file

`spec` is a spectrum.h5 path (docs/spectrum.md, format_version 2) or the dict of load_spectrum().
Units: m = 1, d_m = 1, t_m (docs/output-format.md), so k is k d_m. Methods, errors and controls:
docs/reproduction/claims-methods.md. Standard errors follow tools/sheardem_stats.py (block means, the
Flyvbjerg-Petersen blocking, the delete-one jackknife over contiguous groups of the stage's /blocks).
"""
import glob
import json
import math
import os
import sys
import time
import tomllib

if __name__ == "__main__":  # a CLI run keeps to one core (the machine's cores run simulations)
    for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_v, "1")

import h5py  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "tools", "plot"))
import sheardem_stats as st  # noqa: E402  (the standard errors, one place)
from sheardem_plot import analysis as an  # noqa: E402  (velocity_profile, one place)

NAN = float("nan")
BAND_EDGES = (0.5, 1.5)  # k d_m: large < 0.5 <= meso < 1.5 <= grain (the stage's spectrum.band_edges)
EXPONENT_BAND = (0.2, 1.5)  # k d_m, the default mesoscale band of the power law
SCAN_EDGES = (0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0, 2.5, 3.2)  # k d_m, band scan
NSIG = 3.0  # a difference is "resolved" at NSIG standard errors (as the anisotropy verdict)
R2_LINEAR = 0.99  # a profile is "linear" when R^2 of its bin means is at least this in every snapshot
JACKKNIFE_GROUPS = 10  # contiguous groups of the stage's time blocks (its fallback, docs/spectrum.md)


def _f(x):
    """A plain float (NaN for None / non-finite input kept as NaN)."""
    try:
        return float(x)
    except (TypeError, ValueError):
        return NAN


def _fl(a):
    return [float(v) for v in np.asarray(a, dtype=float).reshape(-1)]


def _rha(a):
    """round half away from zero (the stage's round_half_away)."""
    a = np.asarray(a, dtype=float)
    return np.where(a >= 0, np.floor(a + 0.5), -np.floor(-a + 0.5)).astype(int)


# ---------------------------------------------------------------------------------------------
# spectrum files

def load_spectrum(path):
    """The datasets of a spectrum.h5 (docs/spectrum.md) this module uses, as numpy arrays; absent
    optional datasets are None. Keys: path, L, grid, field, k, count, E, E_se, hc, hc_se, hs, hs_se,
    axes_k, E_kx, E_ky (+ _se), k_diagonal, E_diagonal, E_antidiagonal (+ _se), map, map_se,
    blocks_E (blocks x grid x grid), blocks_count, band_A {name: (A, A_se)}, index, index_se."""
    with h5py.File(path, "r") as f:
        fmt = f.attrs.get("format", "")
        fmt = fmt.decode() if isinstance(fmt, bytes) else str(fmt)
        if fmt != "sheardem-spectrum":
            raise ValueError(f"{path}: root attribute format is '{fmt}', expected 'sheardem-spectrum'")

        def get(name):
            return f[name][()] if name in f else None

        grid = int(np.asarray(f.attrs.get("grid", 0)).reshape(-1)[0])
        field = f.attrs.get("field", "velocity")
        d = {"path": str(path), "grid": grid,
             "L": float(np.asarray(f.attrs["box_length"]).reshape(-1)[0]),
             "field": field.decode() if isinstance(field, bytes) else str(field),
             "n_samples": int(np.asarray(f.attrs.get("n_samples", 0)).reshape(-1)[0])}
        for key, name in (("k", "shells/k"), ("count", "shells/count"), ("E", "shells/E"), ("E_se", "shells/E_se"),
                          ("hc", "shells/harmonic_cos"), ("hc_se", "shells/harmonic_cos_se"),
                          ("hs", "shells/harmonic_sin"), ("hs_se", "shells/harmonic_sin_se"),
                          ("axes_k", "axes/k"), ("E_kx", "axes/E_kx"), ("E_kx_se", "axes/E_kx_se"),
                          ("E_ky", "axes/E_ky"), ("E_ky_se", "axes/E_ky_se"), ("k_diagonal", "axes/k_diagonal"),
                          ("E_diagonal", "axes/E_diagonal"), ("E_diagonal_se", "axes/E_diagonal_se"),
                          ("E_antidiagonal", "axes/E_antidiagonal"), ("E_antidiagonal_se", "axes/E_antidiagonal_se"),
                          ("map", "map/E"), ("map_se", "map/E_se"), ("blocks_count", "blocks/count"),
                          ("le_offset", "samples/le_offset")):
            v = get(name)
            d[key] = None if v is None else np.asarray(v, dtype=float)
        b = get("blocks/E")
        d["blocks_E"] = None if b is None or grid == 0 else np.asarray(b, dtype=float).reshape(-1, grid, grid)
        d["index"] = _f(np.asarray(get("anisotropy_index")).reshape(-1)[0]) if "anisotropy_index" in f else NAN
        d["index_se"] = _f(np.asarray(get("anisotropy_index_se")).reshape(-1)[0]) if "anisotropy_index_se" in f else NAN
        d["band_A"] = {}
        if "anisotropy/bands" in f:
            for name in f["anisotropy/bands"]:
                g = f["anisotropy/bands"][name]
                A = _f(np.asarray(g["A"][()]).reshape(-1)[0]) if "A" in g else NAN
                se = _f(np.asarray(g["A_se"][()]).reshape(-1)[0]) if "A_se" in g else NAN
                d["band_A"][name] = (A, se)
    return d


def _spec(spec):
    return spec if isinstance(spec, dict) else load_spectrum(spec)


def reduce_map(E):
    """The stage's reductions (src/spectrum/statistics.cpp reduce) of one grid x grid map E[a+K][b+K]:
    shell means E_j, <E cos q t>_j, <E sin q t>_j (q = 0..8), the axes and diagonals."""
    E = np.asarray(E, dtype=float)
    grid = E.shape[-1]
    K = grid // 2
    a = np.arange(-K, K)
    A, B = np.meshgrid(a, a, indexing="ij")
    j = _rha(np.sqrt(A * A + B * B))
    th = np.arctan2(B, A)
    S = K - 1
    q = np.arange(9)
    out = {"E": np.zeros(E.shape[:-2] + (S,)), "hc": np.zeros(E.shape[:-2] + (S, 9)),
           "hs": np.zeros(E.shape[:-2] + (S, 9))}
    cq, sq = np.cos(q[:, None, None] * th), np.sin(q[:, None, None] * th)
    for s in range(1, S + 1):
        m = j == s
        c = m.sum()
        out["E"][..., s - 1] = E[..., m].sum(-1) / c
        out["hc"][..., s - 1, :] = (E[..., None, :, :] * cq * m).sum((-1, -2)) / c
        out["hs"][..., s - 1, :] = (E[..., None, :, :] * sq * m).sum((-1, -2)) / c
    n = np.arange(1, K)
    at = lambda x, y: E[..., x + K, y + K]  # noqa: E731
    out["E_kx"] = 0.5 * (at(n, 0 * n) + at(-n, 0 * n))
    out["E_ky"] = 0.5 * (at(0 * n, n) + at(0 * n, -n))
    out["E_diagonal"] = 0.5 * (at(n, n) + at(-n, -n))
    out["E_antidiagonal"] = 0.5 * (at(n, -n) + at(-n, n))
    return out


def _jackknife_maps(spec, groups=JACKKNIFE_GROUPS):
    """Delete-one mean maps over `groups` contiguous groups of the stage's time blocks (/blocks/E,
    /blocks/count), or None when the file has fewer than 3 blocks."""
    B, cnt = spec.get("blocks_E"), spec.get("blocks_count")
    if B is None or cnt is None or len(cnt) < 3:
        return None
    G = min(groups, len(cnt))
    gid = (np.arange(len(cnt)) * G) // len(cnt)
    sums = np.array([(B[gid == g] * cnt[gid == g, None, None]).sum(0) for g in range(G)])
    ns = np.array([cnt[gid == g].sum() for g in range(G)])
    tot, n = sums.sum(0), ns.sum()
    return (tot[None] - sums) / (n - ns)[:, None, None]


def _jackknife_se(values):
    v = np.asarray(values, dtype=float)
    G = len(v)
    if G < 2 or not np.all(np.isfinite(v)):
        return NAN
    return float(math.sqrt((G - 1) / G * ((v - v.mean()) ** 2).sum()))


def _shells_in(k, lo, hi):
    return (k >= lo * (1 - 1e-9)) & (k <= hi * (1 + 1e-9))


def standard_bands(k, edges=BAND_EDGES):
    """{name: shell indices (0-based)} of the stage's bands (src/spectrum/anisotropy.cpp
    standard_bands): box = shells 1-2; large k < e0; meso e0 <= k < e1; grain k >= e1."""
    k = np.asarray(k, dtype=float)
    idx = np.arange(len(k))
    e0, e1 = edges
    lo = lambda e: k >= e * (1 - 1e-9)  # noqa: E731  (an edge on a shell counts it above)
    return {"box": idx[:2], "large": idx[~lo(e0)], "meso": idx[lo(e0) & ~lo(e1)], "grain": idx[lo(e1)]}


# ---------------------------------------------------------------------------------------------
# effective wave numbers of the stage's reductions

ALPHA_GRID = np.linspace(-1.0, 6.0, 70)  # exponents at which the effective k are tabulated (0 excluded)
KEFF_EXACT_MAX = 40  # |n| above which the nominal k is used (the lattice and LE corrections are < 1e-3 there)


def _le_delta(a, spec):
    """delta(a) per sample: the k_y of the mode that fed lab bin column a, minus the bin's, in units of
    2 pi / L (docs/spectrum.md: delta(a) = round_half_away(a s~/L) - a s~/L). Zeros without
    /samples/le_offset (then the bins are taken at their nominal k)."""
    off = spec.get("le_offset")
    a = np.asarray(a, dtype=float)
    if off is None or len(off) == 0:
        return np.zeros(a.shape + (1,))
    off = np.asarray(off, dtype=float)
    if len(off) > 256:
        off = off[np.linspace(0, len(off) - 1, 256).round().astype(int)]
    sl = np.mod(off / spec["L"], 1.0)
    sl = np.where(sl >= 0.5, sl - 1.0, sl)
    x = a[..., None] * sl
    return _rha(x) - x


def _lnk_table(spec, groups, k_nominal):
    """ln k_eff(alpha) on ALPHA_GRID for each point of a reduction: the k at which a pure power law
    k^-alpha has the point's value, given the bins it averages (`groups`: (a, b) integer arrays per
    point) and the per-sample k_y of the Lees-Edwards modes, k_eff = dk <|(a, b + delta)|^-alpha>^(-1/alpha).
    Points whose bins all have |n| > KEFF_EXACT_MAX keep the nominal k."""
    dk = 2 * math.pi / spec["L"]
    out = np.repeat(np.log(np.asarray(k_nominal, dtype=float))[:, None], len(ALPHA_GRID), axis=1)
    for i, (a, b) in enumerate(groups):
        a, b = np.asarray(a), np.asarray(b)
        if len(a) == 0 or np.min(np.hypot(a, b)) > KEFF_EXACT_MAX:
            continue
        d = _le_delta(a, spec)
        lnr = 0.5 * np.log(a[:, None] ** 2 + (b[:, None] + d) ** 2).reshape(-1)
        m = np.exp(-ALPHA_GRID[:, None] * lnr[None, :]).mean(1)
        out[i] = math.log(dk) - np.log(m) / ALPHA_GRID
    return out


def _groups(spec, kind):
    """The bins (a, b) behind each point of /shells/E (kind 'shells'), of the mean of the two axes
    ('axes') or of the two diagonals ('diagonals')."""
    K = spec["grid"] // 2
    if kind == "shells":
        a = np.arange(-K, K)
        A, B = np.meshgrid(a, a, indexing="ij")
        j = _rha(np.hypot(A, B))
        return [(A[j == s], B[j == s]) for s in range(1, K)]
    n = np.arange(1, K)
    if kind == "axes":
        return [(np.array([m, -m, 0, 0]), np.array([0, 0, m, -m])) for m in n]
    return [(np.array([m, -m, m, -m]), np.array([m, -m, -m, m])) for m in n]


# ---------------------------------------------------------------------------------------------
# 1. exponent

def _loglog_fit(k, E, se):
    """Weighted least squares of ln E = c - alpha ln k (sigma_lnE = se / E). Returns alpha, its se
    (inflated by sqrt(chi2/dof) when > 1), chi2/dof, n. Unweighted (se from residuals) if some se <= 0."""
    k, E, se = (np.asarray(v, dtype=float) for v in (k, E, se))
    ok = np.isfinite(k) & np.isfinite(E) & (k > 0) & (E > 0)
    k, E, se = k[ok], E[ok], se[ok]
    n = len(k)
    if n < 3:
        return NAN, NAN, NAN, n
    x, y = np.log(k), np.log(E)
    weighted = bool(np.all(np.isfinite(se)) and np.all(se > 0))
    w = 1.0 / (se / E) ** 2 if weighted else np.ones(n)
    X = np.vstack([np.ones(n), -x]).T
    cov = np.linalg.inv(X.T @ (X * w[:, None]))
    beta = cov @ (X.T @ (w * y))
    r = y - X @ beta
    chi2 = float((w * r * r).sum() / (n - 2))
    if weighted:
        a_se = math.sqrt(cov[1, 1] * max(chi2, 1.0))
    else:
        a_se = math.sqrt(cov[1, 1] * chi2)
        chi2 = NAN
    return float(beta[1]), a_se, chi2, n


def _keff_fit(k, E, se, lnk=None):
    """_loglog_fit at the effective wave numbers: alpha from the nominal k, then refitted at
    k_eff(alpha) (lnk: the _lnk_table rows of the points) until alpha settles. Returns the fit and k."""
    fit = _loglog_fit(k, E, se)
    if lnk is None or not np.isfinite(fit[0]):
        return fit, k
    kk = k
    for _ in range(20):
        al = float(np.clip(fit[0], ALPHA_GRID[0], ALPHA_GRID[-1]))
        kk = np.exp([np.interp(al, ALPHA_GRID, row) for row in lnk])
        new = _loglog_fit(kk, E, se)
        done = abs(new[0] - fit[0]) < 1e-8
        fit = new
        if done or not np.isfinite(fit[0]):
            break
    return fit, kk


def _fit_block(k, E, se, lo, hi, jk=None, lnk=None):
    """alpha over lo <= k <= hi (nominal k), fitted at the effective k (lnk), with the fit se and
    (jk: list of E arrays of delete-one maps) the block-jackknife se; quoted se the larger."""
    m = _shells_in(k, lo, hi)
    (a, a_se, chi2, n), kk = _keff_fit(k[m], E[m], se[m], None if lnk is None else lnk[m])
    a_nom, a_nom_se, chi2_nom, _ = _loglog_fit(k[m], E[m], se[m])
    out = {"alpha": a, "alpha_se_fit": a_se, "chi2_per_dof": chi2, "n_points": int(n),
           "k_first": float(k[m].min()) if m.any() else NAN, "k_last": float(k[m].max()) if m.any() else NAN,
           "alpha_nominal_k": a_nom, "chi2_per_dof_nominal_k": chi2_nom,
           "k_eff_over_k_first": float(kk[0] / k[m][0]) if m.any() else NAN}
    jse = NAN
    if jk is not None and n >= 3:
        jse = _jackknife_se([_loglog_fit(kk, Ej[m], se[m])[0] for Ej in jk])
    out["alpha_se_jackknife"] = jse
    out["alpha_se"] = float(np.nanmax([a_se, jse])) if np.isfinite(a_se) or np.isfinite(jse) else NAN
    return out


def exponent(spec, band=EXPONENT_BAND, scan_edges=SCAN_EDGES, min_points=4, chi2_ok=2.0):
    """The mesoscale power law E(k) ~ k^-alpha: weighted least squares of ln E vs ln k (weights
    (E / E_se)^2) over `band` (k d_m, both ends included) for the shell spectrum, the axis spectrum
    (mean of the k_x and k_y axes) and the diagonal spectrum (mean of both diagonals). Each alpha has
    the fit se (inflated by sqrt(chi2/dof) when > 1) and a delete-one jackknife se over 10 contiguous
    groups of the stage's time blocks (refitting the reduced delete-one maps); alpha_se is the larger.
    scan: alpha and chi2/dof of the shell spectrum for every band between two scan_edges holding >=
    min_points shells; widest_single_power_law: the widest (in ln k_last / k_first) with chi2/dof <
    chi2_ok. axes_minus_diagonals: alpha_axes - alpha_diagonals, its se (the two fits' se in
    quadrature, and the jackknife of the difference; the larger) and the verdict at 3 se.
    Effective k: a shell mean averages bins at |n| in [j - 1/2, j + 1/2) (shell 1 holds (1, 1) at
    |n| = 1.41), and every bin with n_x != 0 holds, per sample, the Lees-Edwards mode at k_y = (2 pi /
    L)(b + delta), |delta| <= 1/2 (/samples/le_offset). A pure k^-alpha then deviates from the
    nominal k_j at small j (shell 2: about 8 % in k), so each point is fitted at k_eff(alpha) =
    dk <|(a, b + delta)|^-alpha>^(-1/alpha) over its bins and samples, iterated with alpha
    (alpha_nominal_k: the fit at the nominal k)."""
    s = _spec(spec)
    k, E, E_se = s["k"], s["E"], s["E_se"]
    lo, hi = band
    jk = _jackknife_maps(s)
    red = reduce_map(jk) if jk is not None else None
    out = {"measures": "E(k) ~ k^-alpha: weighted least squares of ln E against ln k (k in units of 1/d_m)",
           "band": [float(lo), float(hi)], "jackknife_groups": 0 if jk is None else int(len(jk))}
    lnk_sh = _lnk_table(s, _groups(s, "shells"), k) if s.get("grid") else None
    out["shells"] = _fit_block(k, E, E_se, lo, hi, None if red is None else list(red["E"]), lnk_sh)
    res = {}
    if s.get("E_kx") is not None and s.get("E_diagonal") is not None:
        ka, kd = s["axes_k"], s["k_diagonal"]
        Eax = 0.5 * (s["E_kx"] + s["E_ky"])
        Eax_se = 0.5 * np.hypot(s["E_kx_se"], s["E_ky_se"])
        Edg = 0.5 * (s["E_diagonal"] + s["E_antidiagonal"])
        Edg_se = 0.5 * np.hypot(s["E_diagonal_se"], s["E_antidiagonal_se"])
        jax = None if red is None else list(0.5 * (red["E_kx"] + red["E_ky"]))
        jdg = None if red is None else list(0.5 * (red["E_diagonal"] + red["E_antidiagonal"]))
        lnk_ax = _lnk_table(s, _groups(s, "axes"), ka) if s.get("grid") else None
        lnk_dg = _lnk_table(s, _groups(s, "diagonals"), kd) if s.get("grid") else None
        out["axes"] = _fit_block(ka, Eax, Eax_se, lo, hi, jax, lnk_ax)
        out["diagonals"] = _fit_block(kd, Edg, Edg_se, lo, hi, jdg, lnk_dg)
        d = out["axes"]["alpha"] - out["diagonals"]["alpha"]
        d_se = math.hypot(out["axes"]["alpha_se"], out["diagonals"]["alpha_se"])
        d_jse = NAN
        if jax is not None:
            ma, md = _shells_in(ka, lo, hi), _shells_in(kd, lo, hi)
            kka = _keff_fit(ka[ma], Eax[ma], Eax_se[ma], None if lnk_ax is None else lnk_ax[ma])[1]
            kkd = _keff_fit(kd[md], Edg[md], Edg_se[md], None if lnk_dg is None else lnk_dg[md])[1]
            d_jse = _jackknife_se([_loglog_fit(kka, a[ma], Eax_se[ma])[0] - _loglog_fit(kkd, g[md], Edg_se[md])[0]
                                   for a, g in zip(jax, jdg)])
        q = float(np.nanmax([d_se, d_jse]))
        if not (np.isfinite(d) and np.isfinite(q) and q > 0):
            v = "unknown"
        elif d >= NSIG * q:
            v = "axes decay faster"
        elif d <= -NSIG * q:
            v = "diagonals decay faster"
        else:
            v = "no difference resolved"
        res = {"difference": float(d), "difference_se": q, "difference_se_fits": d_se,
               "difference_se_jackknife": d_jse, "verdict": v}
    out["axes_minus_diagonals"] = res
    # which range a single power law holds: every band between two scan edges
    scan = []
    edges = [e for e in scan_edges]
    seen = set()
    for i, a in enumerate(edges):
        for b in edges[i + 1:]:
            m = _shells_in(k, a, b)
            key = tuple(np.flatnonzero(m))
            if m.sum() < min_points or key in seen:
                continue
            seen.add(key)
            (al, al_se, chi2, n), _ = _keff_fit(k[m], E[m], E_se[m], None if lnk_sh is None else lnk_sh[m])
            scan.append({"k_min": float(a), "k_max": float(b), "k_first": float(k[m].min()),
                         "k_last": float(k[m].max()), "n_points": int(n), "alpha": al, "alpha_se": al_se,
                         "chi2_per_dof": chi2})
    out["scan"] = scan
    good = [r for r in scan if np.isfinite(r["chi2_per_dof"]) and r["chi2_per_dof"] < chi2_ok]
    width = lambda r: (math.log(r["k_last"] / r["k_first"]), -r["chi2_per_dof"])  # noqa: E731
    out["widest_single_power_law"] = max(good, key=width) if good else {}
    out["chi2_threshold"] = float(chi2_ok)
    out["paper"] = ("The paper claims an anisotropic decay of E(k): a quadrupole (cos 4 theta) structure, E "
                    "larger along the k_x and k_y axes than along the diagonals, from fluidized bands along x "
                    "and y (abstract, Sec. II, Figs. 2-3). It quotes no exponent and does not state which "
                    "direction decays faster; the mesoscale power law is cited from earlier work [3, 9]. A "
                    "quadrupole that is strongest at small k and fades at grain scale implies a larger "
                    "alpha along the axes than along the diagonals.")
    return out


# ---------------------------------------------------------------------------------------------
# 2. tilt

def _bands_arg(k, bands):
    if bands is None:
        return standard_bands(k)
    if isinstance(bands, (tuple, list)) and len(bands) == 2 and all(np.isscalar(b) for b in bands):
        return standard_bands(k, tuple(float(b) for b in bands))
    idx = np.arange(len(k))
    out = {}
    for name, rng in dict(bands).items():  # {name: (k_min, k_max)}: k_min <= k < k_max; None: shells 1-2
        out[name] = idx[:2] if rng is None else idx[(k >= rng[0] * (1 - 1e-9)) & (k < rng[1] * (1 - 1e-9))]
    return out


def tilt(spec, bands=None):
    """The sin 2 theta harmonic of E(k) (a tilt of the spectrum towards one diagonal, the signature
    of a spectrum stretched by the shear). Per shell t_j = <E sin 2t>_j / <E>_j (harmonic_sin[j, 2] /
    harmonic_cos[j, 0]; harmonic_cos[:, 0] is the shell mean E_j, docs/spectrum.md), so that E =
    E0 (1 + a sin 2t) has a = 2 t (`amplitude`); t > 0: E larger along k || (1, 1) than (1, -1). se_j
    = sqrt(se_s^2 + t^2 se_c^2) / E_j (the stage's jackknife se, covariance neglected). Per band
    (default the stage's: box = shells 1-2, large k d_m < 0.5, meso 0.5-1.5, grain >= 1.5; or edges
    (e0, e1), or {name: (k_min, k_max)}): the inverse-variance mean with its se, chi2/dof of the
    shells about it, and the delete-one jackknife se over groups of the stage's time blocks (the
    same weights; includes the correlation between shells); quoted se the larger; verdict "tilted"
    when |t| >= 3 se."""
    s = _spec(spec)
    k = s["k"]
    c, cse = s["hc"][:, 0], s["hc_se"][:, 0]
    sn, sse = s["hs"][:, 2], s["hs_se"][:, 2]
    t = sn / c
    t_se = np.sqrt(sse ** 2 + t ** 2 * cse ** 2) / np.abs(c)
    jk = _jackknife_maps(s)
    tj = None
    if jk is not None:
        r = reduce_map(jk)
        tj = r["hs"][:, :, 2] / r["hc"][:, :, 0]
    out = {"measures": "t_j = <E sin 2theta>_j / <E>_j per shell (E = E0 (1 + 2 t sin 2theta)); t > 0: E larger "
                       "along k || (1, 1)",
           "k": _fl(k), "t": _fl(t), "t_se": _fl(t_se), "amplitude": _fl(2 * t), "amplitude_se": _fl(2 * t_se),
           "bands": {}}
    for name, idx in _bands_arg(k, bands).items():
        idx = np.asarray(idx, dtype=int)
        ok = idx[np.isfinite(t[idx]) & (t_se[idx] > 0)]
        if len(ok) == 0:
            out["bands"][name] = {"t": NAN, "t_se": NAN, "shells": [], "verdict": "no shells"}
            continue
        w = 1.0 / t_se[ok] ** 2
        m = float((w * t[ok]).sum() / w.sum())
        se_iv = float(1.0 / math.sqrt(w.sum()))
        chi2 = float((w * (t[ok] - m) ** 2).sum() / (len(ok) - 1)) if len(ok) > 1 else NAN
        jse = _jackknife_se((tj[:, ok] * w).sum(1) / w.sum()) if tj is not None else NAN
        se = float(np.nanmax([se_iv * math.sqrt(max(chi2, 1.0)) if np.isfinite(chi2) else se_iv, jse]))
        out["bands"][name] = {"t": m, "t_se": se, "t_se_inverse_variance": se_iv, "t_se_jackknife": jse,
                              "chi2_per_dof": chi2, "amplitude": 2 * m, "amplitude_se": 2 * se,
                              "shells": [int(i) + 1 for i in ok],
                              "k_min": float(k[ok].min()), "k_max": float(k[ok].max()),
                              "verdict": "tilted" if abs(m) >= NSIG * se else "no tilt resolved"}
    out["paper"] = ("Sec. II: the spectrum is the Fourier transform of an equal-time correlation function, so it is "
                    "'neither dependent on time during steady state nor stretched along the sheared direction'. A "
                    "stretch by the shear shows as a sin 2 theta harmonic (E unequal on the two diagonals).")
    return out


# ---------------------------------------------------------------------------------------------
# snapshots and run folders

def _snapshot_list(run_dir, strain_min, strain_max):
    files = [p for p in sorted(glob.glob(os.path.join(run_dir, "snapshot_*.h5"))) if not p.endswith(".tmp")]
    rows = []
    for p in files:
        with h5py.File(p, "r") as f:
            fmt = f.attrs.get("format", "")
            fmt = fmt.decode() if isinstance(fmt, bytes) else str(fmt)
            if fmt != "sheardem-snapshot":
                continue
            g = float(np.asarray(f.attrs["strain"]).reshape(-1)[0])
            if strain_min - 1e-9 <= g <= strain_max + 1e-9:
                rows.append((g, p, float(np.asarray(f.attrs["lees_edwards_offset"]).reshape(-1)[0]),
                             float(np.asarray(f.attrs["box_length"]).reshape(-1)[0])))
    rows.sort()
    return rows


def _read_snapshot(path):
    with h5py.File(path, "r") as f:
        p = f["particles"]
        return p["position"][:, :2].astype(float), p["nonaffine_velocity"][:, :2].astype(float)


def _rate(run_dir, snap_path=None):
    p = os.path.join(run_dir, "deck.resolved.toml")
    if os.path.exists(p):
        with open(p, "rb") as fh:
            d = tomllib.load(fh)
        if "shear" in d and "rate" in d["shear"]:
            return float(d["shear"]["rate"])
    if snap_path:
        with h5py.File(snap_path, "r") as f:
            txt = f.attrs.get("deck", "")
            txt = txt.decode() if isinstance(txt, bytes) else str(txt)
        try:
            return float(tomllib.loads(txt)["shear"]["rate"])
        except (tomllib.TOMLDecodeError, KeyError):
            pass
    raise ValueError(f"{run_dir}: no shear rate (deck.resolved.toml [shear] rate, or the snapshots' deck)")


# ---------------------------------------------------------------------------------------------
# 3. decorrelation

def _unwrap_offsets(strain, offset, L):
    """Continuous LE offsets s'_t (the stored ones are in [0, L)): each step is the stored step
    corrected by a multiple of L towards (strain step) L; then shifted by a multiple of L so that
    the middle snapshot's s' lies in [-L/2, L/2). Returns s', the largest |step - strain step L|."""
    s = np.empty(len(offset))
    s[0] = offset[0]
    dev = 0.0
    for i in range(1, len(offset)):
        d = offset[i] - offset[i - 1]
        want = (strain[i] - strain[i - 1]) * L
        d -= L * round((d - want) / L)
        dev = max(dev, abs(d - want))
        s[i] = s[i - 1] + d
    mid = s[len(s) // 2]
    s -= L * math.floor(mid / L + 0.5)
    return s, dev


def _modes(pos, W, s, L, nx, NY, chunk=32768):
    """F[c, a, b] = sum_i W[i, c] exp(-2 pi i (a u_i + b v_i)), a = 0..nx, b = -NY..NY, with
    u = (x - s y / L) / L, v = y / L (k = (2 pi / L)(a, b - a s / L)). BLAS over particle chunks."""
    C = W.shape[1]
    F = np.zeros((C, nx + 1, 2 * NY + 1), dtype=complex)
    for i0 in range(0, len(pos), chunk):
        x, y = pos[i0:i0 + chunk, 0], pos[i0:i0 + chunk, 1]
        u, v = (x - s * y / L) / L, y / L
        Eu = np.exp(-2j * math.pi * np.outer(u, np.arange(nx + 1)))
        ev = np.exp(-2j * math.pi * v)
        pw = np.cumprod(np.repeat(ev[:, None], NY, axis=1), axis=1)  # b = 1..NY
        Ev = np.concatenate([np.conj(pw[:, ::-1]), np.ones((len(v), 1)), pw], axis=1)
        Wc = W[i0:i0 + chunk]
        lhs = (Eu[:, None, :] * Wc[:, :, None]).reshape(len(u), C * (nx + 1))
        F += (lhs.T @ Ev).reshape(C, nx + 1, 2 * NY + 1)
    return F


def _corr_sums(F, mask, lags, groups, G):
    """Per lag, origin and label group: sums of Re F*(t0).F(t0+lag) and of |F|^2 at both times over
    the selected labels (mask[t0]). F: (T, C, nx, ny); mask (T, nx, ny) or (nx, ny); groups (nx, ny)."""
    T = F.shape[0]
    onehot = (groups[..., None] == np.arange(G)).reshape(-1, G).astype(float)
    P = (np.abs(F) ** 2).sum(1).reshape(T, -1)
    Ms = np.broadcast_to(mask, (T,) + F.shape[2:]).reshape(T, -1).astype(float)
    out = np.zeros((3, len(lags), T, G))
    for li, lag in enumerate(lags):
        n = T - lag
        prod = np.real((np.conj(F[:n]) * F[lag:]).sum(1)).reshape(n, -1) * Ms[:n]
        out[0, li, :n] = prod @ onehot
        out[1, li, :n] = (P[:n] * Ms[:n]) @ onehot
        out[2, li, :n] = (P[lag:] * Ms[:n]) @ onehot
    return out


def _c_of(sums, origins=None, gsel=None):
    s = sums
    if origins is not None:
        s = s[:, :, origins, :]
    if gsel is not None:
        s = s[..., gsel]
    s = s.sum((2, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        return s[0] / np.sqrt(s[1] * s[2])


def _crossing(lag_strain, C, level=math.exp(-1.0)):
    """The lag strain where C first falls below `level` (linear interpolation), NaN if it never does."""
    for i in range(1, len(C)):
        if C[i] < level:
            c0, c1 = C[i - 1], C[i]
            return float(lag_strain[i - 1] + (c0 - level) / (c0 - c1) * (lag_strain[i] - lag_strain[i - 1]))
    return NAN


def _curve(sums, lag_strain, mode_groups, time_blocks, class_of_group, classes):
    """C(lag), its crossing of 1/e, and delete-one jackknife se over mode groups and over time blocks."""
    T = sums.shape[2]
    gsel = np.flatnonzero(np.isin(class_of_group, classes))
    C = _c_of(sums, gsel=gsel)
    g_dec = _crossing(lag_strain, C)
    power = sums[1, 0].sum(0)  # |F|^2 per label group at lag 0: only groups holding labels count
    mg = np.unique(mode_groups[gsel[power[gsel] > 0]])
    rep_m = [_c_of(sums, gsel=gsel[mode_groups[gsel] != g]) for g in mg]
    tb = (np.arange(T) * time_blocks) // T
    rep_t = [_c_of(sums, origins=np.flatnonzero(tb != b), gsel=gsel) for b in range(time_blocks)]
    Cse = np.fmax(np.array([_jackknife_se(v) for v in np.array(rep_m).T]) if len(rep_m) > 1 else np.full(len(C), NAN),
                  np.array([_jackknife_se(v) for v in np.array(rep_t).T]))
    se_m = _jackknife_se([_crossing(lag_strain, c) for c in rep_m]) if len(rep_m) > 1 else NAN
    se_t = _jackknife_se([_crossing(lag_strain, c) for c in rep_t])
    return C, Cse, g_dec, se_m, se_t


def decorrelation(run_dir, k_max=0.5, strain_min=1.0, strain_max=2.0, max_lag_strain=0.5, n_cap=12,
                  controls=True, mode_groups=8, time_blocks=10, seed=12345, n_control=8192):
    """Are the bands permanent? The normalised time autocorrelation of the nonaffine velocity modes
    F_c(n, t) = sum_i du_c,i exp(-i k.r_i) (c = x, y; du = /particles/nonaffine_velocity, already
    v - rate y e_x) for the Lees-Edwards lattice labels n = (n_x, n_y) of a half plane with |k| d_m <
    k_max at the time origin. The wave vector is convected: label n keeps its (n_x, n_y) and has k =
    (2 pi / L)(n_x, n_y - n_x s'/L) with s' the continuous (unwrapped) LE offset of each snapshot, so
    a pattern carried affinely by the mean flow keeps its F. C(dg) = Re sum F*(g) F(g + dg) /
    sqrt(sum |F(g)|^2 sum |F(g + dg)|^2), the sums over labels and time origins (a power-weighted
    mean over modes). decorrelation_strain: where C first falls below 1/e (linear interpolation; NaN
    with reached = False if C stays above within max_lag_strain). se: delete-one jackknife over
    `mode_groups` random groups of labels and over `time_blocks` contiguous blocks of time origins,
    the larger quoted. Also for the n_x = 0 labels alone (bands along x: frame-independent), and in
    the lab frame (the stage's fixed bins, n_y = b + round(n_x s~/L)). Labels: |n| <= n_cap (k_max is
    lowered to 2 pi (n_cap + 1/2) / L in a large box: k_max_used). Controls (controls=True): a band
    A sin(2 pi y / L) e_x added to the real du with 90 % of the power (must stay > 0.8: 'permanent'),
    a fixed random field in the convected frame (C > 0.8), and white noise in time (decorrelates
    within one snapshot spacing); the last two on the first n_control particles."""
    t_start = time.time()
    rows = _snapshot_list(run_dir, strain_min, strain_max)
    if len(rows) < 3:
        raise ValueError(f"{run_dir}: {len(rows)} snapshots in {strain_min} <= strain <= {strain_max}")
    strain = np.array([r[0] for r in rows])
    L = rows[0][3]
    spacing = float(np.median(np.diff(strain)))
    uneven = float(np.max(np.abs(np.diff(strain) - spacing)) / spacing)
    s_unw, off_dev = _unwrap_offsets(strain, np.array([r[2] for r in rows]), L)
    dk = 2 * math.pi / L
    k_used = min(k_max, dk * (n_cap + 0.5))
    nx = int(math.floor(k_used / dk + 1e-9))
    if nx < 1:
        raise ValueError(f"k_max = {k_max} is below the box's first mode 2 pi / L = {dk:.4g}")
    # lab frame: bin (a, b) with |(a, b)| dk < k_used gets label n_y = b + shift_t(a) + a w_t
    s_t = np.mod(np.array([r[2] for r in rows]) / L, 1.0)
    s_t = np.where(s_t >= 0.5, s_t - 1.0, s_t)
    w_t = np.rint(s_unw / L - s_t).astype(int)
    a_lab = np.arange(nx + 1)
    bins_b = np.arange(-nx, nx + 1)
    Ab, Bb = np.meshgrid(a_lab, bins_b, indexing="ij")
    ny_lab = Bb[None] + _rha(Ab[None] * s_t[:, None, None]) + Ab[None] * w_t[:, None, None]
    # the n_y range that holds every convected label with |k| < k_used at some snapshot, and the lab bins'
    NY = int(max(math.ceil(nx * np.max(np.abs(s_unw)) / L + nx) + 1, np.max(np.abs(ny_lab))))
    T = len(rows)
    b_lab = np.arange(-NY, NY + 1)
    A, Bn = np.meshgrid(a_lab, b_lab, indexing="ij")
    half = (A > 0) | (Bn > 0)
    rng = np.random.default_rng(seed)
    # synthetic convected field (controls): fixed coefficients on every computed label
    cfield = (rng.normal(size=(2,) + A.shape) + 1j * rng.normal(size=(2,) + A.shape)) * half
    n_par = None
    F = Fb = Fc = Fw = None
    for t, (g, path, off, _) in enumerate(rows):
        pos, du = _read_snapshot(path)
        if n_par is None:
            n_par = len(pos)
            F = np.zeros((T, 2) + A.shape, dtype=complex)
            if controls:
                Fb = np.zeros((T, 1) + A.shape, dtype=complex)
                Fc = np.zeros((T, 2) + A.shape, dtype=complex)
                Fw = np.zeros((T, 2) + A.shape, dtype=complex)
        s = s_unw[t]
        if controls:
            W = np.column_stack([du[:, 0], du[:, 1], np.sin(2 * math.pi * pos[:, 1] / L)])
            out = _modes(pos, W, s, L, nx, NY)
            F[t], Fb[t, 0] = out[:2], out[2]
            ns = min(n_control, n_par)
            ps = pos[:ns]
            u, v = (ps[:, 0] - s * ps[:, 1] / L) / L, ps[:, 1] / L
            Gu = np.exp(2j * math.pi * np.outer(u, a_lab))
            Hv = np.exp(2j * math.pi * np.outer(v, b_lab))
            gx = np.real(((Gu @ cfield[0]) * Hv).sum(1))
            gy = np.real(((Gu @ cfield[1]) * Hv).sum(1))
            wn = rng.normal(size=(ns, 2))
            out = _modes(ps, np.column_stack([gx, gy, wn[:, 0], wn[:, 1]]), s, L, nx, NY)
            Fc[t], Fw[t] = out[:2], out[2:]
        else:
            F[t] = _modes(pos, du, s, L, nx, NY)
    t_modes = time.time() - t_start
    # labels selected at each origin: |k(t0)| < k_used, half plane (F(-n) = F(n)* for real du)
    KX = dk * A
    KY = dk * (Bn[None] - A[None] * s_unw[:, None, None] / L)
    mask_conv = half[None] & (np.hypot(KX[None], KY) < k_used * (1 - 1e-12))
    mask_lab = ((Ab > 0) | (Bb > 0)) & (np.hypot(Ab, Bb) * dk < k_used * (1 - 1e-12))
    Flab = np.take_along_axis(F, (ny_lab + NY)[:, None].repeat(2, axis=1), axis=3)
    max_lag = min(T - 1, int(round(max_lag_strain / spacing)))
    lags = np.arange(max_lag + 1)
    lag_strain = lags * spacing
    # label groups: (mode group) x (class: 0 = n_x = 0, 1 = n_x > 0)
    perm = rng.permutation(A.size).reshape(A.shape) % mode_groups
    grp = perm * 2 + (A > 0)
    G = 2 * mode_groups
    class_of_group = np.arange(G) % 2
    mgroup_of_group = np.arange(G) // 2

    def summary(sums, classes, label):
        C, Cse, gd, se_m, se_t = _curve(sums, lag_strain, mgroup_of_group, time_blocks, class_of_group, classes)
        reached = bool(np.isfinite(gd))
        minC = float(np.nanmin(C))
        if reached and gd < spacing:
            verdict = "decorrelates within one snapshot spacing (upper bound)"
        elif reached:
            verdict = "transient (C falls below 1/e)"
        elif minC > 0.8:
            verdict = "permanent (C > 0.8 over the lags)"
        else:
            verdict = "slow (C above 1/e over the lags)"
        se = max(se_m, se_t) if (reached and np.isfinite(se_m) and np.isfinite(se_t)) else NAN
        return {"label": label, "decorrelation_strain": gd, "decorrelation_strain_se": se,
                "decorrelation_strain_se_modes": se_m, "decorrelation_strain_se_time": se_t,
                "reached": reached, "lower_bound": float(lag_strain[-1]) if not reached else NAN,
                "C": _fl(C), "C_se": _fl(Cse), "min_C": minC, "C_lag1": float(C[1]) if len(C) > 1 else NAN,
                "verdict": verdict,
                "se_note": ("" if np.isfinite(se) or not reached else
                            "NaN: a jackknife replicate (fewer labels or time origins) never falls below 1/e, or "
                            "fewer than 2 mode groups hold labels")}

    sums = _corr_sums(F, mask_conv, lags, grp, G)
    out = {"measures": "C(dgamma) of the nonaffine velocity Fourier modes with |k| d_m < k_max (convected wave "
                       "vectors); decorrelation strain = where C falls to 1/e",
           "k_max": float(k_max), "k_max_used": float(k_used), "n_max": int(nx), "box_length": float(L),
           "n_particles": int(n_par), "n_snapshots": int(T), "strain_first": float(strain[0]),
           "strain_last": float(strain[-1]), "spacing": spacing, "spacing_unevenness": uneven,
           "offset_unwrap_deviation": float(off_dev), "max_lag_strain": float(lag_strain[-1]),
           "labels_per_origin": float(mask_conv.sum((1, 2)).mean()), "lag_strain": _fl(lag_strain)}
    out["all"] = summary(sums, [0, 1], "all labels, convected")
    out["nx0"] = summary(sums, [0], "n_x = 0 labels (bands along x; the same in every frame)")
    out["nx_nonzero"] = summary(sums, [1], "n_x > 0 labels, convected")
    # lab-frame label groups: by bin (fixed in time)
    grp_lab = (rng.permutation(Ab.size).reshape(Ab.shape) % mode_groups) * 2 + (Ab > 0)
    sums_lab = _corr_sums(Flab, mask_lab, lags, grp_lab, G)
    out["lab_frame"] = summary(sums_lab, [0, 1], "all labels, the stage's fixed lab bins")
    for key in ("nx0", "nx_nonzero", "lab_frame"):
        out[key].pop("C_se")
    if controls:
        P_real = (sums[1, 0].sum())  # sum over origins and labels of |F|^2 at lag 0
        P_band = _corr_sums(Fb, mask_conv, [0], grp, G)[1, 0].sum()
        amp = math.sqrt(9.0 * P_real / P_band) if P_band > 0 else NAN
        Fsum = F.copy()
        Fsum[:, 0] += amp * Fb[:, 0]
        sb = summary(_corr_sums(Fsum, mask_conv, lags, grp, G), [0, 1], "real du + permanent band")
        sc = summary(_corr_sums(Fc, mask_conv, lags, grp, G), [0, 1], "fixed field in the convected frame")
        sc_lab = summary(_corr_sums(np.take_along_axis(Fc, (ny_lab + NY)[:, None].repeat(2, axis=1), axis=3),
                                    mask_lab, lags, grp_lab, G), [0, 1], "the same field in the lab bins")
        sw = summary(_corr_sums(Fw, mask_conv, lags, grp, G), [0, 1], "white noise in time")
        out["controls"] = {
            "band": {"amplitude": float(amp), "power_fraction": 0.9, "min_C": sb["min_C"],
                     "passed": bool(sb["min_C"] > 0.8)},
            "convected_field": {"min_C": sc["min_C"], "passed": bool(sc["min_C"] > 0.8),
                                "lab_frame_min_C": sc_lab["min_C"],
                                "lab_frame_decorrelation_strain": sc_lab["decorrelation_strain"]},
            "white": {"C_lag1": sw["C_lag1"], "decorrelation_strain": sw["decorrelation_strain"],
                      "passed": bool(sw["reached"] and sw["decorrelation_strain"] < spacing)},
            "n_particles_used": int(min(n_control, n_par))}
    out["paper"] = ("Appendix A: the fluidized bands 'dynamically change during steady state' and 'are not "
                    "permanent' (Fig. 4, gamma = 1.2 ... 1.8, N = 32768).")
    out["timing_s"] = {"modes": float(t_modes), "total": float(time.time() - t_start)}
    return out


# ---------------------------------------------------------------------------------------------
# 4. temperature trend

def tau_int(x, c=5.0):
    """Integrated autocorrelation time in rows, Sokal's self-consistent window (the first t >= c tau):
    the rule of src/core/stats.cpp integrated_autocorrelation_time (>= 0.5)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n < 4:
        return 0.5
    d = x - x.mean()
    c0 = float((d * d).sum() / n)
    if not c0 > 0:
        return 0.5
    f = np.fft.rfft(d, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n] / n / c0  # sum_i d_i d_(i+t) / n / c0
    tau = 0.5
    for t in range(1, n // 2):
        tau += acf[t]
        if t >= c * tau:
            break
    return max(0.5, float(tau))


def _ols(x, y):
    X = np.vstack([np.ones_like(x), x - x.mean()]).T
    cov = np.linalg.inv(X.T @ X)
    beta = cov @ (X.T @ y)
    r = y - X @ beta
    s2 = float((r * r).sum() / max(len(x) - 2, 1))
    return beta, math.sqrt(cov[1, 1] * s2), r


def temperature_trend(run_dir, strain_min=1.0, strain_max=2.0, blocks=10, column="temperature"):
    """dT/dgamma of the granular temperature (timeseries.h5 column `temperature`, T = sum m |c|^2 /
    2N) over strain_min <= strain <= strain_max: ordinary least squares slope; its se honest under
    time correlation, the larger of (a) the OLS se times sqrt(statistical inefficiency) of the
    residuals, g = (blocking_se / mean_se)^2 (tools/sheardem_stats.py blocking_se, >= `blocks`
    blocks), (b) the slope of a straight line through `blocks` consecutive block means with its
    se from their scatter, and (c) the OLS se times sqrt(2 tau_int) of the residuals (Sokal's window,
    as src/core/stats.cpp). se_reliable: n / (2 tau_int) >= 20 (with fewer independent samples all
    three underestimate). relative_change = slope (strain_max - strain_min) / <T>; relative_drift
    = (<T> of the second half - <T> of the first half) / <T>, se from block_se of each half (blocks /
    2 blocks). verdict 'constant within errors' when |slope| < 3 se, else 'trend'."""
    with h5py.File(os.path.join(run_dir, "timeseries.h5"), "r") as f:
        g = f["timeseries/strain"][:]
        T = f[f"timeseries/{column}"][:]
    out = trend_of_series(g, T, strain_min, strain_max, blocks)
    out["measures"] = f"slope dT/dgamma of timeseries column '{column}' over {strain_min} <= strain <= {strain_max}"
    return out


def trend_of_series(g, T, strain_min=1.0, strain_max=2.0, blocks=10):
    """temperature_trend on arrays (strain, value): the same numbers."""
    g, T = np.asarray(g, dtype=float), np.asarray(T, dtype=float)
    m = (g >= strain_min - 1e-9) & (g <= strain_max + 1e-9) & np.isfinite(T)
    g, T = g[m], T[m]
    n = len(g)
    if n < 2 * blocks:
        raise ValueError(f"{n} time-series rows in {strain_min} <= strain <= {strain_max}, fewer than 2 x {blocks}")
    beta, se_white, r = _ols(g, T)
    slope = float(beta[1])
    bse, level = st.blocking_se(r, blocks)
    ineff = max((bse / st.mean_se(r)) ** 2, 1.0) if st.mean_se(r) > 0 else 1.0
    se_a = se_white * math.sqrt(ineff)
    tau = tau_int(r)
    se_c = se_white * math.sqrt(max(2.0 * tau, 1.0))
    nb = n // blocks
    gb = np.array([g[i * nb:(i + 1) * nb].mean() for i in range(blocks)])
    Tb = np.array([T[i * nb:(i + 1) * nb].mean() for i in range(blocks)])
    bb, se_b, _ = _ols(gb, Tb)
    se = max(se_a, se_b, se_c)
    Tm = float(T.mean())
    width = float(strain_max - strain_min)
    h = n // 2
    d = float(T[h:].mean() - T[:h].mean())
    d_se = math.hypot(st.block_se(T[:h], max(blocks // 2, 2)), st.block_se(T[h:], max(blocks // 2, 2)))
    return {"measures": "", "slope": slope, "slope_se": float(se), "slope_se_white": float(se_white),
            "slope_se_blocking": float(se_a), "slope_se_block_means": float(se_b), "slope_se_tau": float(se_c),
            "tau_int_rows": float(tau), "n_effective": float(n / (2 * tau)),
            "statistical_inefficiency": float(ineff), "blocking_level": int(level),
            "slope_over_se": slope / se if se > 0 else NAN, "mean": Tm, "rows": int(n),
            "strain_min": float(g.min()), "strain_max": float(g.max()),
            "relative_change": slope * width / Tm, "relative_change_se": float(se) * width / Tm,
            "relative_drift": d / Tm, "relative_drift_se": float(d_se) / Tm,
            "verdict": "constant within errors" if abs(slope) < NSIG * se else "trend",
            "se_reliable": bool(n / (2 * tau) >= 20),
            "se_note": ("" if n / (2 * tau) >= 20 else
                        "the window holds fewer than 20 independent samples (n / 2 tau_int): tau_int and every "
                        "se here are then underestimated (by ~1.5x at n_eff ~ 10 in tests), a lower bound"),
            "paper": "Appendix A: 'the granular temperature stays constant' during 1 < gamma < 2."}


# ---------------------------------------------------------------------------------------------
# 5. profile

def _series_mean(x, blocks):
    """Mean of a per-snapshot series and its se: the larger of mean_se, block_se (`blocks` blocks) and
    the tau_int se, std sqrt(2 tau_int / n). Returns mean, se, se_independent, se_blocks, tau_int."""
    x = np.asarray(x, dtype=float)
    se_i = float(st.mean_se(x)) if len(x) > 1 else NAN
    se_b = float(st.block_se(x, blocks)) if len(x) >= 2 * blocks else NAN
    tau = tau_int(x)
    se_t = float(x.std(ddof=1) * math.sqrt(2 * tau / len(x))) if len(x) > 1 else NAN
    return float(x.mean()), float(np.nanmax([se_i, se_b, se_t])), se_i, se_b, tau


def profile(run_dir, strain_min=1.0, strain_max=2.0, nbins=16, blocks=10):
    """The velocity profile u_x(y) = c_x + rate y of every snapshot in the window, binned in `nbins`
    slabs and fitted by tools/plot/sheardem_plot/analysis.velocity_profile (weighted straight line
    through the bin means at the bin centres; R^2 of the bin means). slope_over_rate: the mean over
    snapshots of slope / rate; its se the larger of mean_se over snapshots and block_se over `blocks`
    consecutive blocks of snapshots (they are time-correlated; block_se needs >= 2 blocks snapshots)
    and std sqrt(2 tau_int / n) (tau_int: Sokal's window, as src/core/stats.cpp; se_reliable when n /
    (2 tau_int) >= 20);
    r2_min, r2_mean; the snapshot with the largest |slope / rate - 1|. The binned slope carries a
    binning offset, rate (mean y of a bin's particles - bin centre), that the slow particles do not
    average away; slope_over_rate_unbinned is the least-squares slope of u_x on y over all particles,
    1 + cov(y, c_x) / (rate var y), free of it (binning_offset = binned - unbinned). linear: R^2 >=
    0.99 in every snapshot; slope_matches_rate: |unbinned mean - 1| < 3 se."""
    rows = _snapshot_list(run_dir, strain_min, strain_max)
    if not rows:
        raise ValueError(f"{run_dir}: no snapshots in {strain_min} <= strain <= {strain_max}")
    rate = _rate(run_dir, rows[0][1])
    ratio, r2, ssl, unb = [], [], [], []
    for g, path, off, L in rows:
        pos, du = _read_snapshot(path)
        p = an.velocity_profile(pos[:, 1], du[:, 0], rate, L, nbins)
        ratio.append(p["slope"] / rate)
        ssl.append(p["slope_se"] / rate)
        r2.append(p["r2"])
        y = pos[:, 1] - pos[:, 1].mean()
        unb.append(1.0 + float((y * du[:, 0]).sum() / (y * y).sum()) / rate)
    ratio, r2, unb = np.array(ratio), np.array(r2), np.array(unb)
    m, se, se_i, se_b, tau = _series_mean(ratio, blocks)
    mu, seu, seu_i, seu_b, tau_u = _series_mean(unb, blocks)
    n_eff = len(unb) / (2 * tau_u)
    worst = int(np.argmax(np.abs(ratio - 1)))
    dev = abs(mu - 1)
    matches = bool(dev < NSIG * seu) if seu > 0 else bool(dev < 1e-12)
    lin = bool(np.nanmin(r2) >= R2_LINEAR)
    return {"measures": "u_x(y) binned per snapshot: slope / shear rate and R^2 of a straight line",
            "rate": rate, "n_snapshots": len(rows), "nbins": int(nbins),
            "slope_over_rate": m, "slope_over_rate_se": se,
            "slope_over_rate_se_independent": se_i, "slope_over_rate_se_blocks": se_b,
            "slope_over_rate_min": float(ratio.min()), "slope_over_rate_max": float(ratio.max()),
            "per_snapshot_slope_se_mean": float(np.mean(ssl)),
            "slope_over_rate_unbinned": mu, "slope_over_rate_unbinned_se": seu,
            "slope_over_rate_unbinned_se_independent": seu_i, "slope_over_rate_unbinned_se_blocks": seu_b,
            "binning_offset": float(m - mu), "tau_int_snapshots": tau_u, "n_effective": float(n_eff),
            "se_reliable": bool(n_eff >= 20),
            "se_note": ("" if n_eff >= 20 else "fewer than 20 independent snapshots (n / 2 tau_int): the se is "
                        "a lower bound"),
            "r2_min": float(np.nanmin(r2)), "r2_mean": float(np.nanmean(r2)),
            "worst_strain": float(rows[worst][0]), "worst_slope_over_rate": float(ratio[worst]),
            "unbinned_deviation_over_se": float((mu - 1) / seu) if seu > 0 else NAN,
            "linear": lin, "slope_matches_rate": matches,
            "verdict": (("linear (R^2 >= %g in every snapshot)" % R2_LINEAR if lin
                         else "not linear in every snapshot (R^2 < %g)" % R2_LINEAR)
                        + "; mean slope / rate = %.4f +- %.4f unbinned (%s), %.4f binned" % (
                            mu, seu, "= 1 within 3 se" if matches else
                            ("differs from 1 at %.1f se" % (dev / seu) if seu > 0 else "differs from 1"), m)),
            "paper": "Appendix A, Fig. 5: the global velocity profile remains linear during steady state."}


# ---------------------------------------------------------------------------------------------
# 6. structure factor

def structure_factor_summary(sk_file, edges=BAND_EDGES, k_low=1.0):
    """For a spectrum-format file whose /map/E is the static structure factor S(k) (`sheardem
    spectrum --field density`, root attribute field = "density"): S interpolated (linear in k) at
    the band centres (box: 1.5 dk; large: (dk + e0)/2; meso: (e0 + e1)/2; grain: (e1 + k_last)/2) and
    the band means of the shell S with se (the shells' se in quadrature / n); the shell S(k) at k d_m <
    k_low; the band anisotropy /anisotropy/bands/<name>/A, A_se (NaN when the file has none) and the
    j >= 3 index."""
    s = _spec(sk_file)
    k, S, Sse = s["k"], s["E"], s["E_se"]
    bands = standard_bands(k, edges)
    dk = float(k[0])
    centres = {"box": 1.5 * dk, "large": 0.5 * (dk + edges[0]), "meso": 0.5 * (edges[0] + edges[1]),
               "grain": 0.5 * (edges[1] + float(k[-1]))}
    out = {"measures": "static structure factor S(k) (the file's /shells/E, /anisotropy/bands)",
           "field": s["field"], "file": s["path"], "bands": {}}
    if s["field"] != "density":
        out["warning"] = f"root attribute field is '{s['field']}', not 'density': this may be E(k), not S(k)"
    for name, idx in bands.items():
        A, Ase = s["band_A"].get(name, (NAN, NAN))
        kc = centres[name]
        inside = len(idx) > 0 and k[0] <= kc <= k[-1]
        out["bands"][name] = {
            "k_centre": float(kc), "S_at_centre": float(np.interp(kc, k, S)) if inside else NAN,
            "S_mean": float(S[idx].mean()) if len(idx) else NAN,
            "S_mean_se": float(np.sqrt((Sse[idx] ** 2).sum()) / len(idx)) if len(idx) else NAN,
            "shells": [int(i) + 1 for i in idx], "A": A, "A_se": Ase}
    m = k < k_low
    out["low_k"] = {"k": _fl(k[m]), "S": _fl(S[m]), "S_se": _fl(Sse[m])}
    out["anisotropy_index"], out["anisotropy_index_se"] = s["index"], s["index_se"]
    out["paper"] = ("Sec. II: the static structure factor is 'quite insensitive to the area fraction and is more "
                    "isotropic if the shear rate is small' (data not shown).")
    return out


# ---------------------------------------------------------------------------------------------
# CLI

def run_all(run_dir, spectrum=None, sk=None, k_max=0.5, controls=True, only=None):
    """Every measurement of one run folder as one dict (a failing one gives {"error": message})."""
    if spectrum is None:
        for name in ("spectrum_snapshots.h5", "spectrum.h5"):
            if os.path.exists(os.path.join(run_dir, name)):
                spectrum = os.path.join(run_dir, name)
                break
    out = {"run_dir": os.path.abspath(run_dir), "spectrum": spectrum, "structure_factor_file": sk}
    spec = None
    jobs = [("exponent", lambda: exponent(spec)), ("tilt", lambda: tilt(spec)),
            ("decorrelation", lambda: decorrelation(run_dir, k_max=k_max, controls=controls)),
            ("temperature_trend", lambda: temperature_trend(run_dir)), ("profile", lambda: profile(run_dir)),
            ("structure_factor", lambda: structure_factor_summary(sk))]
    timing = {}
    for name, fn in jobs:
        if only and name not in only:
            continue
        if name in ("exponent", "tilt") and spectrum is None:
            out[name] = {"error": "no spectrum file (--spectrum, or spectrum_snapshots.h5 in the run folder)"}
            continue
        if name == "structure_factor" and sk is None:
            continue
        t0 = time.time()
        try:
            if name in ("exponent", "tilt") and spec is None:
                spec = load_spectrum(spectrum)
            out[name] = fn()
        except (OSError, ValueError, KeyError) as e:
            out[name] = {"error": f"{type(e).__name__}: {e}"}
        timing[name] = time.time() - t0
    out["timing_s"] = timing
    return out


def main(argv=None):
    import argparse
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir")
    p.add_argument("--spectrum", help="spectrum file of the run's snapshots (default RUN_DIR/spectrum_snapshots.h5)")
    p.add_argument("--sk", help="a `sheardem spectrum --field density` file (structure factor)")
    p.add_argument("--k-max", type=float, default=0.5, help="decorrelation: modes with |k| d_m below this")
    p.add_argument("--no-controls", action="store_true", help="decorrelation: skip the synthetic controls")
    p.add_argument("--only", help="comma-separated subset of: exponent,tilt,decorrelation,temperature_trend,"
                                  "profile,structure_factor")
    a = p.parse_args(argv)
    only = set(a.only.split(",")) if a.only else None
    print(json.dumps(run_all(a.run_dir, a.spectrum, a.sk, a.k_max, not a.no_controls, only), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
