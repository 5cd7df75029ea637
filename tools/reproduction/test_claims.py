#!/usr/bin/env python3
"""Synthetic checks of tools/reproduction/claims.py with known answers (plain python, no pytest):

    /usr/bin/python3 tools/reproduction/test_claims.py        # last line: "N passed, 0 failed"

Every input is made here (spectrum-format files from planted maps, snapshot folders with planted
velocity fields, time series with planted trends); nothing runs sheardem. A few seconds on one core.
"""
import math
import os
import shutil
import sys
import tempfile
import traceback

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import h5py  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import claims  # noqa: E402

TESTS = []
TMP = tempfile.mkdtemp(prefix="claims_tests_")  # every file the tests write; removed at the end


def test(fn):
    TESTS.append(fn)
    return fn


# ---------------------------------------------------------------------------------------------
# synthetic spectrum files (docs/spectrum.md layout, the datasets claims.py reads)

def planted_maps(grid, dk, fn, blocks=40, noise=0.1, seed=1):
    """blocks x grid x grid maps E[a+K][b+K] = fn(k, theta) x lognormal noise (independent per bin
    and block); the (0, 0) bin is 0."""
    rng = np.random.default_rng(seed)
    K = grid // 2
    a = np.arange(-K, K)
    A, B = np.meshgrid(a, a, indexing="ij")
    k = dk * np.hypot(A, B)
    th = np.arctan2(B, A)
    with np.errstate(divide="ignore", invalid="ignore"):
        E0 = np.where(k > 0, fn(np.where(k > 0, k, 1.0), th), 0.0)
    return E0[None] * np.exp(noise * rng.normal(size=(blocks, grid, grid)) - noise ** 2 / 2)


def le_smeared_maps(grid, dk, fn, offsets_over_L, blocks=40, noise=0.1, seed=1):
    """As planted_maps, but each bin (a, b) with a != 0 holds, per sample, the Lees-Edwards mode at
    k_y = dk (b + delta), delta = round-half-away(a s) - a s, s = offset / L mapped into [-1/2, 1/2)
    (docs/spectrum.md): the block maps average fn over the samples."""
    rng = np.random.default_rng(seed)
    K = grid // 2
    a = np.arange(-K, K)
    A, B = np.meshgrid(a, a, indexing="ij")
    E0 = np.zeros((grid, grid))
    for s in offsets_over_L:
        s = s - math.floor(s + 0.5)
        x = A * s
        delta = np.sign(x) * np.floor(np.abs(x) + 0.5) - x
        ky = B + delta
        k = dk * np.hypot(A, ky)
        with np.errstate(divide="ignore", invalid="ignore"):
            E0 += np.where(k > 0, fn(np.where(k > 0, k, 1.0), np.arctan2(ky, A)), 0.0)
    E0 /= len(offsets_over_L)
    return E0[None] * np.exp(noise * rng.normal(size=(blocks, grid, grid)) - noise ** 2 / 2)


def write_spectrum(path, maps, dk, field=None, bands=None, index=None, le_offset=None):
    """A spectrum-format file from independent block maps: the mean map, its reductions
    (claims.reduce_map), se = scatter over blocks / sqrt(blocks)."""
    nb, grid, _ = maps.shape
    L = 2 * math.pi / dk
    red = claims.reduce_map(maps)
    mean = {k: v.mean(0) for k, v in red.items()}
    se = {k: v.std(0, ddof=1) / math.sqrt(nb) for k, v in red.items()}
    K = grid // 2
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "sheardem-spectrum"
        f.attrs["format_version"] = 2
        f.attrs["grid"] = grid
        f.attrs["box_length"] = L
        f.attrs["n_samples"] = nb
        if field is not None:
            f.attrs["field"] = field
        f["grid/kx"] = dk * np.arange(-K, K)
        f["grid/ky"] = dk * np.arange(-K, K)
        f["map/E"] = maps.mean(0)
        f["map/E_se"] = maps.std(0, ddof=1) / math.sqrt(nb)
        f["blocks/E"] = maps.reshape(nb, -1)
        f["blocks/count"] = np.ones(nb)
        f["shells/k"] = dk * np.arange(1, K)
        f["shells/count"] = np.ones(K - 1)
        for name, key in (("E", "E"), ("harmonic_cos", "hc"), ("harmonic_sin", "hs")):
            f[f"shells/{name}"] = mean[key]
            f[f"shells/{name}_se"] = se[key]
        f["axes/k"] = dk * np.arange(1, K)
        f["axes/k_diagonal"] = math.sqrt(2) * dk * np.arange(1, K)
        for name in ("E_kx", "E_ky", "E_diagonal", "E_antidiagonal"):
            f[f"axes/{name}"] = mean[name]
            f[f"axes/{name}_se"] = se[name]
        if le_offset is not None:
            f["samples/le_offset"] = np.asarray(le_offset, dtype=float)
        if index is not None:
            f["anisotropy_index"] = np.array([index[0]])
            f["anisotropy_index_se"] = np.array([index[1]])
        for name, (A, Ase) in (bands or {}).items():
            f[f"anisotropy/bands/{name}/A"] = np.array([A])
            f[f"anisotropy/bands/{name}/A_se"] = np.array([Ase])
    return path


def spectrum_of(fn, dk=0.1, grid=32, **kw):
    d = tempfile.mkdtemp(prefix="claims_test_", dir=TMP)
    return claims.load_spectrum(write_spectrum(os.path.join(d, "spectrum.h5"), planted_maps(grid, dk, fn, **kw), dk))


# ---------------------------------------------------------------------------------------------
# synthetic run folders

def write_snapshot(path, pos, du, strain, offset, L, step):
    N = len(pos)
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "sheardem-snapshot"
        f.attrs["format_version"] = 1
        f.attrs["box_length"] = L
        f.attrs["strain"] = strain
        f.attrs["lees_edwards_offset"] = offset
        f.attrs["n_particles"] = N
        f.attrs["step"] = step
        f.attrs["time"] = float(step)
        p = f.create_group("particles")
        p["id"] = np.arange(N, dtype=np.uint64)
        p["species"] = (np.arange(N) % 2).astype(np.int32)
        p["diameter"] = np.where(np.arange(N) % 2, 7 / 6, 5 / 6)
        p["position"] = np.column_stack([pos, np.zeros(N)])
        p["nonaffine_velocity"] = np.column_stack([du, np.zeros(N)])
        p["spin"] = np.zeros(N)


def write_deck(run_dir, rate):
    with open(os.path.join(run_dir, "deck.resolved.toml"), "w") as f:
        f.write(f"[shear]\nrate = {rate!r}\n")


def run_folder(field, N=1024, L=32.0, strains=None, rate=1e-3, seed=3, jitter=0.0):
    """Snapshots of N particles advected affinely by the shear (x += dgamma y, LE offset gamma L mod L)
    whose nonaffine velocities are field(t, x0, y0, x, y, s_true) (t: snapshot index; x0, y0:
    positions at the first snapshot; s_true: the unwrapped offset gamma L)."""
    rng = np.random.default_rng(seed)
    strains = np.round(np.arange(1.0, 2.0 + 1e-9, 0.01), 10) if strains is None else strains
    d = tempfile.mkdtemp(prefix="claims_run_", dir=TMP)
    x0, y0 = rng.uniform(0, L, N), rng.uniform(0, L, N)
    for t, g in enumerate(strains):
        s_true = g * L
        x = np.mod(x0 + (g - strains[0]) * y0 + jitter * rng.normal(size=N), L)
        y = np.mod(y0 + jitter * rng.normal(size=N), L)
        du = field(t, x0, y0, x, y, s_true)
        write_snapshot(os.path.join(d, f"snapshot_{t:09d}.h5"), np.column_stack([x, y]), du, float(g),
                       float(np.mod(s_true, L)), L, t)
    write_deck(d, rate)
    return d


def smooth_lab_field(L, rng, nmax=3):
    """A fixed smooth random vector field of the lab coordinates (periodic on the square)."""
    modes = [(a, b) for a in range(-nmax, nmax + 1) for b in range(-nmax, nmax + 1) if (a, b) != (0, 0)]
    c = rng.normal(size=(len(modes), 2)) + 1j * rng.normal(size=(len(modes), 2))

    def f(x, y):
        out = np.zeros((len(x), 2))
        for (a, b), cc in zip(modes, c):
            ph = np.exp(2j * math.pi * (a * x + b * y) / L)
            out += np.real(ph[:, None] * cc[None, :])
        return out
    return f


# ---------------------------------------------------------------------------------------------
# 1. exponent

@test
def exponent_planted_k2():
    r = claims.exponent(spectrum_of(lambda k, t: 3.0 * k ** -2.0))
    for part in ("shells", "axes", "diagonals"):
        a, se = r[part]["alpha"], r[part]["alpha_se"]
        assert abs(a - 2.0) < 3 * se and se < 0.05, (part, a, se)
    assert r["band"] == [0.2, 1.5]
    assert abs(r["shells"]["k_first"] - 0.2) < 1e-9 and abs(r["shells"]["k_last"] - 1.5) < 1e-9, r["shells"]
    assert 0.3 < r["shells"]["alpha_se_jackknife"] / r["shells"]["alpha_se_fit"] < 3.0, r["shells"]
    assert r["axes_minus_diagonals"]["verdict"] == "no difference resolved", r["axes_minus_diagonals"]


@test
def exponent_lees_edwards_effective_k():
    # the stage's bins hold LE modes at k_y within half a bin: 101 samples over one period of the
    # offset (strain 1 .. 2); a planted k^-2 comes back only at the effective k
    dk, grid = 0.1, 32
    offs = np.linspace(0.0, 1.0, 101)
    maps = le_smeared_maps(grid, dk, lambda k, t: 3.0 * k ** -2.0, offs, noise=0.05)
    d = tempfile.mkdtemp(prefix="claims_test_", dir=TMP)
    L = 2 * math.pi / dk
    r = claims.exponent(write_spectrum(os.path.join(d, "s.h5"), maps, dk, le_offset=offs * L), band=(0.1, 1.5))
    for part in ("shells", "axes", "diagonals"):  # shell 1 included: there the LE modes matter most
        a, se = r[part]["alpha"], r[part]["alpha_se"]
        assert abs(a - 2.0) < 3 * se and se < 0.03 and r[part]["chi2_per_dof"] < 2.0, (part, r[part])
    sh = r["shells"]
    assert abs(sh["alpha_nominal_k"] - 2.0) > 3 * sh["alpha_se"], sh  # the nominal k would bias it
    assert sh["chi2_per_dof"] < 2.0, sh


@test
def exponent_axes_decay_faster():
    # alpha = 2 + 0.3 cos 4 theta: 2.3 along the axes, 1.7 along the diagonals
    r = claims.exponent(spectrum_of(lambda k, t: k ** -(2.0 + 0.3 * np.cos(4 * t))))
    d = r["axes_minus_diagonals"]
    assert abs(r["axes"]["alpha"] - 2.3) < 3 * r["axes"]["alpha_se"], r["axes"]
    assert abs(r["diagonals"]["alpha"] - 1.7) < 3 * r["diagonals"]["alpha_se"], r["diagonals"]
    assert abs(d["difference"] - 0.6) < 3 * d["difference_se"] and d["verdict"] == "axes decay faster", d


@test
def exponent_scan_finds_the_break():
    # k^-1 below k = 0.7, k^-3 above: no single power law across 0.7
    r = claims.exponent(spectrum_of(lambda k, t: np.where(k < 0.7, 1 / k, 0.49 / k ** 3), noise=0.05))
    assert r["shells"]["chi2_per_dof"] > 10, r["shells"]
    w = r["widest_single_power_law"]
    assert w and (w["k_first"] >= 0.69 or w["k_last"] <= 0.71), w
    assert abs(w["alpha"] - (1.0 if w["k_last"] <= 0.71 else 3.0)) < 3 * w["alpha_se"] + 0.05, w
    assert any(s["chi2_per_dof"] > 10 for s in r["scan"] if s["k_first"] < 0.5 and s["k_last"] > 1.0)


# ---------------------------------------------------------------------------------------------
# 2. tilt

@test
def tilt_planted_comes_back():
    # E = k^-2 (1 + 0.2 sin 2 theta): amplitude 2 t = 0.2 (lattice <sin^2 2t> over a shell ~ 1/2)
    r = claims.tilt(spectrum_of(lambda k, t: k ** -2.0 * (1 + 0.2 * np.sin(2 * t))))
    for name in ("meso", "grain"):
        b = r["bands"][name]
        assert abs(b["amplitude"] - 0.2) < 0.02 and b["verdict"] == "tilted", (name, b)
    assert r["bands"]["box"]["shells"] == [1, 2], r["bands"]["box"]
    assert r["bands"]["large"]["shells"] == [1, 2, 3, 4], r["bands"]["large"]  # k = 0.1 .. 0.4 < 0.5


@test
def tilt_zero_with_quadrupole_is_zero():
    # a strong cos 4 theta quadrupole and no sin 2 theta: t ~ 0 in every band, within 3 se
    r = claims.tilt(spectrum_of(lambda k, t: k ** -2.0 * (1 + 0.4 * np.cos(4 * t)), seed=7))
    for name, b in r["bands"].items():
        assert abs(b["t"]) < 3 * b["t_se"] and abs(b["t"]) < 0.02 and b["verdict"] == "no tilt resolved", (name, b)
    # the se is honest: the jackknife over blocks and the propagated se agree within a factor 2
    for name in ("meso", "grain"):
        b = r["bands"][name]
        assert 0.5 < b["t_se_jackknife"] / b["t_se_inverse_variance"] < 2.0, (name, b)


# ---------------------------------------------------------------------------------------------
# 3. decorrelation

@test
def decorrelation_advected_pattern_is_permanent():
    # a fixed lab pattern attached to the particles, carried affinely across an LE wrap (0.8 .. 1.2)
    rng = np.random.default_rng(11)
    L = 64.0
    f = smooth_lab_field(L, rng, nmax=5)
    strains = np.round(np.arange(0.8, 1.2 + 1e-9, 0.01), 10)
    d = run_folder(lambda t, x0, y0, x, y, s: f(x0, y0), N=2048, L=L, strains=strains)
    r = claims.decorrelation(d, strain_min=0.8, strain_max=1.2, max_lag_strain=0.3)
    a = r["all"]
    assert a["min_C"] > 0.8 and not a["reached"] and a["verdict"].startswith("permanent"), a
    assert r["nx_nonzero"]["min_C"] > 0.8, r["nx_nonzero"]
    assert r["lab_frame"]["min_C"] < 0.8, r["lab_frame"]  # the lab bins lose it: convection matters
    assert r["offset_unwrap_deviation"] < 1e-9
    c = r["controls"]
    assert c["band"]["passed"] and c["convected_field"]["passed"] and c["white"]["passed"], c


@test
def decorrelation_white_in_time():
    rng = np.random.default_rng(5)
    d = run_folder(lambda t, x0, y0, x, y, s: rng.normal(size=(len(x), 2)),
                   strains=np.round(np.arange(1.0, 1.5 + 1e-9, 0.01), 10))
    r = claims.decorrelation(d, strain_min=1.0, strain_max=1.5, max_lag_strain=0.2)
    a = r["all"]
    assert a["reached"] and a["decorrelation_strain"] < r["spacing"], a
    assert abs(a["C_lag1"]) < 0.2, a


@test
def decorrelation_planted_time():
    # AR(1) modes in the convected frame with C(lag) = exp(-lag / 0.1): decorrelation strain 0.1
    L, gc, dg = 32.0, 0.1, 0.01
    rng = np.random.default_rng(2)
    modes = [(a, b) for a in range(-3, 4) for b in range(-6, 7) if (a, b) != (0, 0)]
    rho = math.exp(-dg / gc)
    coef = [rng.normal(size=(len(modes), 2)) + 1j * rng.normal(size=(len(modes), 2))]
    for _ in range(200):
        coef.append(rho * coef[-1] + math.sqrt(1 - rho ** 2) *
                    (rng.normal(size=(len(modes), 2)) + 1j * rng.normal(size=(len(modes), 2))))

    def field(t, x0, y0, x, y, s):
        u = (x - s * y / L) / L  # convected coordinates (true unwrapped offset)
        v = y / L
        out = np.zeros((len(x), 2))
        for (a, b), cc in zip(modes, coef[t]):
            out += np.real(np.exp(2j * math.pi * (a * u + b * v))[:, None] * cc[None, :])
        return out
    d = run_folder(field, N=1024, L=L)
    r = claims.decorrelation(d, max_lag_strain=0.4, controls=False)
    a = r["all"]
    assert a["reached"] and abs(a["decorrelation_strain"] - gc) < 3 * a["decorrelation_strain_se"], a
    assert a["decorrelation_strain_se"] < 0.04, a
    C = np.array(a["C"])
    lag = np.array(r["lag_strain"])
    assert np.max(np.abs(C[:11] - np.exp(-lag[:11] / gc))) < 0.15, C[:11]


# ---------------------------------------------------------------------------------------------
# 4. temperature trend

def ar1(n, rho, sigma, rng):
    x = np.empty(n)
    x[0] = rng.normal() * sigma
    e = rng.normal(size=n) * sigma * math.sqrt(1 - rho ** 2)
    for i in range(1, n):
        x[i] = rho * x[i - 1] + e[i]
    return x


@test
def temperature_linear_trend_detected():
    rng = np.random.default_rng(4)
    g = np.linspace(0, 2, 2001)
    T = 1.0 + 0.2 * (g - 1.5) + ar1(len(g), 0.95, 0.02, rng)
    d = tempfile.mkdtemp(prefix="claims_ts_", dir=TMP)
    with h5py.File(os.path.join(d, "timeseries.h5"), "w") as f:
        f.attrs["format"] = "sheardem-timeseries"
        f["timeseries/strain"] = g
        f["timeseries/temperature"] = T
    r = claims.temperature_trend(d)
    assert r["verdict"] == "trend" and abs(r["slope"] - 0.2) < 3 * r["slope_se"], r
    assert abs(r["relative_change"] - 0.2) < 0.02 and r["relative_drift"] > 0.05, r
    assert r["rows"] == 1001


@test
def temperature_flat_not_detected_and_se_honest():
    rng = np.random.default_rng(6)
    g = np.linspace(1, 2, 1001)
    r = claims.trend_of_series(g, 1.0 + ar1(len(g), 0.95, 0.02, rng))
    assert r["verdict"] == "constant within errors", r
    # coverage over 100 realizations of correlated noise (tau_int 9.5 rows, n_eff ~ 50): |slope| / se
    # is half-normal (median 0.67, 5 % above 2) when the se is honest
    z, zw = [], []
    for _ in range(100):
        q = claims.trend_of_series(g, 1.0 + ar1(len(g), 0.9, 0.02, rng))
        z.append(abs(q["slope"]) / q["slope_se"])
        zw.append(abs(q["slope"]) / q["slope_se_white"])
        assert q["se_reliable"], q
    z, zw = np.array(z), np.array(zw)
    assert 0.45 < np.median(z) < 0.95 and np.mean(z > 2) <= 0.12 and np.mean(z > 3) <= 0.03, \
        (np.median(z), np.mean(z > 2))
    assert np.mean(zw > 3) > 0.3  # the white-noise se would call many flat runs a trend
    # too short a window for its correlation time (n_eff ~ 10): flagged
    q = claims.trend_of_series(g, 1.0 + ar1(len(g), 0.98, 0.02, rng))
    assert not q["se_reliable"] and q["se_note"], q


# ---------------------------------------------------------------------------------------------
# 5. profile

@test
def profile_linear_slope_one():
    rng = np.random.default_rng(8)
    rate = 1e-3
    d = run_folder(lambda t, x0, y0, x, y, s: 2e-3 * rng.normal(size=(len(x), 2)), rate=rate,
                   strains=np.round(np.arange(1.0, 1.3 + 1e-9, 0.01), 10))
    r = claims.profile(d, strain_max=1.3)
    u, use = r["slope_over_rate_unbinned"], r["slope_over_rate_unbinned_se"]
    assert abs(u - 1.0) < 3 * use and use < 0.01, r
    # the binned slope (velocity_profile) is 1 up to its binning offset
    assert abs(r["slope_over_rate"] - 1.0) < 3 * r["slope_over_rate_se"] + abs(r["binning_offset"]) + 3 * use, r
    assert r["linear"] and r["slope_matches_rate"] and r["r2_min"] > 0.99 and r["n_snapshots"] == 31, r


@test
def profile_planted_deviations():
    rate, L = 1e-3, 32.0
    # c_x = 0.1 rate (y - L/2): slope / rate = 1.1
    d = run_folder(lambda t, x0, y0, x, y, s: np.column_stack([0.1 * rate * (y - L / 2), 0 * y]), rate=rate, L=L,
                   strains=np.round(np.arange(1.0, 1.1 + 1e-9, 0.01), 10))
    r = claims.profile(d, strain_max=1.1)
    assert abs(r["slope_over_rate_unbinned"] - 1.1) < 1e-9 and abs(r["slope_over_rate"] - 1.1) < 0.02, r
    assert not r["slope_matches_rate"] and r["linear"], r
    # a shear band: c_x = rate L / 4 sin(2 pi y / L): not linear
    d = run_folder(lambda t, x0, y0, x, y, s: np.column_stack([0.25 * rate * L * np.sin(2 * math.pi * y / L), 0 * y]),
                   rate=rate, L=L, strains=np.round(np.arange(1.0, 1.1 + 1e-9, 0.01), 10))
    r = claims.profile(d, strain_max=1.1)
    assert not r["linear"] and r["r2_min"] < 0.9, r


# ---------------------------------------------------------------------------------------------
# 6. structure factor

@test
def structure_factor_reads_bands():
    dk = 0.1
    maps = planted_maps(32, dk, lambda k, t: 0.05 + 0.0 * k + 0.01 * k ** 2)
    d = tempfile.mkdtemp(prefix="claims_sk_", dir=TMP)
    p = write_spectrum(os.path.join(d, "sk.h5"), maps, dk, field="density",
                       bands={"large": (0.02, 0.01), "meso": (-0.01, 0.005)}, index=(0.003, 0.002))
    r = claims.structure_factor_summary(p)
    assert r["field"] == "density" and "warning" not in r
    b = r["bands"]
    assert b["large"]["A"] == 0.02 and b["large"]["A_se"] == 0.01 and b["meso"]["A"] == -0.01, b
    assert math.isnan(b["grain"]["A"]) and math.isnan(b["box"]["A_se"]), b
    assert abs(b["meso"]["k_centre"] - 1.0) < 1e-12 and abs(b["meso"]["S_at_centre"] - 0.06) < 0.002, b["meso"]
    assert abs(b["box"]["k_centre"] - 0.15) < 1e-12 and b["box"]["shells"] == [1, 2]
    assert len(r["low_k"]["k"]) == 9 and max(r["low_k"]["k"]) < 1.0, r["low_k"]
    assert r["anisotropy_index"] == 0.003
    # an older file without bands: NaN; a velocity file: a warning
    p2 = write_spectrum(os.path.join(d, "e.h5"), maps, dk)
    r2 = claims.structure_factor_summary(p2)
    assert all(math.isnan(v["A"]) for v in r2["bands"].values()) and "warning" in r2, r2


@test
def reduce_map_small_grid():
    # grid 6: shells 1, 2 by round-half-away |n|; axes and diagonals by hand
    K = 3
    a = np.arange(-K, K)
    A, B = np.meshgrid(a, a, indexing="ij")
    E = np.random.default_rng(9).uniform(1.0, 2.0, size=A.shape)
    r = claims.reduce_map(E)
    at = lambda x, y: E[x + K, y + K]  # noqa: E731
    s1 = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)]
    assert abs(r["E"][0] - np.mean([at(*p) for p in s1])) < 1e-12
    s2 = [(x, y) for x in range(-K, K) for y in range(-K, K) if 1.5 <= math.hypot(x, y) < 2.5]
    assert len(s2) == 12 and abs(r["E"][1] - np.mean([at(*p) for p in s2])) < 1e-12
    assert abs(r["hs"][0, 2] - np.mean([at(x, y) * math.sin(2 * math.atan2(y, x)) for x, y in s1])) < 1e-12
    assert abs(r["E_kx"][1] - 0.5 * (at(2, 0) + at(-2, 0))) < 1e-12
    assert abs(r["E_antidiagonal"][0] - 0.5 * (at(1, -1) + at(-1, 1))) < 1e-12


def main():
    passed = failed = 0
    for fn in TESTS:
        try:
            fn()
            passed += 1
            print(f"PASS {fn.__name__}")
        except Exception:  # noqa: BLE001  (report every failure, go on)
            failed += 1
            print(f"FAIL {fn.__name__}")
            traceback.print_exc(limit=3)
    shutil.rmtree(TMP, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
