#!/usr/bin/python3
"""Unit tests of sheardem-plot on synthetic HDF5 files in the documented layouts (no simulation).

  /usr/bin/python3 tools/plot/test_sheardem_plot.py        (or: -m unittest from tools/plot)

A known cos 4 theta map must give the right anisotropy and verdict; a linear velocity profile
passes `check`, a non-linear one fails; the theory checks see a quadrupole of the right sign;
the Fig. 3 angular comparison recovers a known amplitude ratio; every figure command writes its
PNG and JSON.
"""
import contextlib
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)

from sheardem_plot import analysis as an  # noqa: E402
from sheardem_plot import stage  # noqa: E402
from sheardem_plot.cli import main  # noqa: E402

RATE = 2.5e-3
DECK = """[system]
n_particles = {n}
phi = 0.84
[shear]
rate = {rate}
[spectrum]
enabled = true
file = "spectrum.h5"
"""


# ---------------------------------------------------------------------------------------------
# synthetic files (layouts of docs/output-format.md, docs/spectrum.md, docs/theory.md, docs/plots.md)

def write_snapshot(path, n=4096, L=60.0, strain=1.0, rate=RATE, profile=None, seed=0, noise=0.01):
    """Uniform positions; nonaffine velocity c_x = profile(y) - rate y + noise (profile None: the
    affine flow, c = noise)."""
    rng = np.random.default_rng(seed)
    pos = np.zeros((n, 3))
    pos[:, :2] = rng.uniform(0, L, (n, 2))
    vel = np.zeros((n, 3))
    vel[:, :2] = rng.normal(0, noise, (n, 2))
    if profile is not None:
        vel[:, 0] += profile(pos[:, 1]) - rate * pos[:, 1]
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "sheardem-snapshot"
        f.attrs["format_version"] = 1
        f.attrs["writer"] = "synthetic"
        f.attrs["deck"] = DECK.format(n=n, rate=rate)
        f.attrs["step"] = 100
        f.attrs["time"] = strain / rate
        f.attrs["strain"] = strain
        f.attrs["lees_edwards_offset"] = 0.0
        f.attrs["box_length"] = L
        f.attrs["n_particles"] = n
        g = f.create_group("particles")
        g["id"] = np.arange(n, dtype=np.uint64)
        g["species"] = (np.arange(n) % 2).astype(np.int32)
        g["diameter"] = np.where(np.arange(n) % 2, 1.4, 1.0) * 2 / 2.4
        g["position"] = pos
        g["nonaffine_velocity"] = vel
        g["spin"] = np.zeros(n)


def cos4_map(kx, ky, amp, base=1.0, slope=0.0):
    KX, KY = np.meshgrid(kx, ky, indexing="ij")
    K = np.hypot(KX, KY)
    th = np.arctan2(KY, KX)
    return base * (1 + amp * np.cos(4 * th)) * np.exp(-slope * K)


def band_shells(L, J, e0=0.5, e1=1.5):
    """{band: (k_min, k_max, first, last)} as the stage makes them (anisotropy.hpp standard_bands):
    box shells 1-2; large k < e0; meso e0 <= k < e1; grain k >= e1 (k_j = 2 pi j / L)."""
    dk = 2 * np.pi / L

    def rng(lo, hi):
        first = max(1, math.ceil(lo / dk * (1 - 1e-9)))
        last = min(math.ceil(hi / dk * (1 - 1e-9)) - 1 if math.isfinite(hi) else J, J)
        return (lo, hi if math.isfinite(hi) else dk * J, first, last)
    return {"box": (dk, 2 * dk, 1, min(2, J)), "large": rng(0.0, e0), "meso": rng(e0, e1),
            "grain": rng(e1, math.inf)}


def write_bands(f, L, J, bands, A, A_se, systematic, k_half):
    """/anisotropy/bands/<name> and /anisotropy/length. bands: {name: (A, se[, systematic])}; a band
    not given has A, A_se, systematic (the j >= 3 index's numbers); an empty band is NaN, "none"."""
    for name, (lo, hi, first, last) in band_shells(L, J).items():
        a, se, sy = (tuple(bands[name]) + (systematic,))[:3] if name in bands else (A, A_se, systematic)
        if last < first:
            a = se = sy = float("nan")
        g = f.create_group(f"anisotropy/bands/{name}")
        for k, v in (("A", a), ("A_se", se), ("A_se_fit", 0.8 * se), ("A_se_jackknife", se), ("systematic", sy)):
            g[k] = np.array([v])
        g.attrs["k_min"] = lo
        g.attrs["k_max"] = hi
        g.attrs["shell_first"] = np.int64(first)
        g.attrs["shell_last"] = np.int64(last)
        g.attrs["shells"] = f"{first}-{last}" if last >= first else "none"
    large_A = bands.get("large", (A,))[0]
    kh = k_half if large_A > 0 else float("nan")
    for k, v in (("k_half", kh), ("k_half_se", 0.05), ("k_half_systematic", 0.02)):
        f[f"anisotropy/length/{k}"] = np.array([v])


def write_spectrum(path, A=0.3, A_se=0.03, grid=64, L=50.0, rel_se=0.02, attrs=None, map_amp=None,
                   shell_A=None, shell_se=None, index_j1=None, systematic=0.005, tau_int=2.0,
                   blocks_long_enough=1.0, converged=1, legacy=0.45, version=2, bands=None, k_half=0.8):
    """A spectrum.h5 in the format_version 2 layout (the C++ stage's numbers are made up here:
    the plot tool must quote them, whatever the map). Map E = exp(-k) (1 + map_amp cos 4 theta),
    map_amp default A; the per-shell /anisotropy/A default A on every shell; A, A_se, systematic
    are the j >= 3 index's. bands: {name: (A, se[, systematic])} (write_bands; default every band
    A +- A_se), False: no /anisotropy/bands nor /anisotropy/length (a file written before them)."""
    K2 = grid // 2
    idx = np.arange(-K2, K2)
    kx = 2 * np.pi * idx / L
    E = cos4_map(kx, kx, A if map_amp is None else map_amp, slope=1.0)
    J = K2 - 1
    ks = 2 * np.pi * np.arange(1, J + 1) / L
    sA = np.full(J, A) if shell_A is None else np.asarray(shell_A, float)
    sse = np.full(J, 3 * A_se) if shell_se is None else np.asarray(shell_se, float)
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "sheardem-spectrum"
        f.attrs["format_version"] = version
        f.attrs["n_particles"] = 2048
        f.attrs["box_length"] = L
        f.attrs["grid"] = grid
        f.attrs["n_samples"] = 50
        f.attrs["strain_min"] = 0.5
        f.attrs["strain_max"] = 1.0
        f.attrs["source"] = "synthetic"
        for k, v in (attrs or {}).items():
            f.attrs[k] = v
        f["grid/kx"] = kx
        f["grid/ky"] = kx
        f["grid/index"] = idx.astype(np.int64)
        f["grid/ky_shift_mean"] = np.zeros(grid)
        f["map/E"] = E
        f["map/E_se"] = E * rel_se
        f["shells/k"] = ks
        f["shells/count"] = np.full(J, 8, dtype=np.int64)
        f["shells/E"] = np.exp(-ks)
        f["shells/E_se"] = np.exp(-ks) * rel_se
        if version == 1:
            f["shells/anisotropy"] = sA + legacy
            f["shells/anisotropy_se"] = sse
            f["anisotropy_index"] = np.array([legacy])
            f["anisotropy_index_se"] = np.array([A_se])
            return
        f["shells/anisotropy_legacy"] = sA + legacy
        f["shells/anisotropy_legacy_se"] = sse
        f["anisotropy_index"] = np.array([A])
        f["anisotropy_index_se"] = np.array([A_se])
        g = f.create_group("anisotropy")
        g["shell"] = np.arange(1, J + 1, dtype=float)
        g["k"] = ks
        g["A"] = sA
        g["A_se"] = sse
        g["A_se_fit"] = 0.8 * sse
        g["A_se_jackknife"] = sse
        j1 = A if index_j1 is None else index_j1
        for k, v in (("index_j1", j1), ("index_j1_se", A_se), ("index_j3", A), ("index_j3_se", A_se),
                     ("index_j3_h07", A + systematic), ("index_j3_h14", A - systematic / 2),
                     ("systematic", systematic), ("cross_check_index", A), ("cross_check_index_se", 2 * A_se),
                     ("legacy_index", legacy), ("legacy_index_se", A_se / 3)):
            g[k] = np.array([v])
        g.attrs["method"] = "spline-log-fit"
        g.attrs["knot_spacing"] = 1.0
        g.attrs["n_bins"] = 2 * K2 * K2
        g.attrs["converged"] = converged
        if bands is not False:
            write_bands(f, L, J, bands or {}, A, A_se, systematic, k_half)
        for k, v in (("tau_int", tau_int), ("n_effective", 50 / (2 * tau_int)), ("n_blocks", 10.0),
                     ("block_length", 5.0), ("blocks_long_enough", blocks_long_enough)):
            f[f"errors/{k}"] = np.array([v])
        f["blocks/E"] = np.tile(E.ravel(), (10, 1))
        f["blocks/count"] = np.full(10, 5.0)


def write_theory(path, amp=0.6, n_modes=32, L=100.0, tau_sign=1.0, validity=None, exact=False,
                 fluctuation=False, closure=None, omega_block=None):
    """exact: True, the old [4][nx][ny] stack /exact/E; "maps", /exact/E1..E4 as the stage writes
    them. closure: attributes of /closure (kinetic, mu_c, mu_c_se, mu_c_shift_se, mu_c_source)."""
    dk = 2 * np.pi / L
    k1 = dk * np.arange(-n_modes, n_modes + 1)
    E1 = cos4_map(k1, k1, amp, slope=0.5)
    E1[n_modes, n_modes] = np.nan
    k = dk * np.arange(1, n_modes + 1)
    lam = -np.outer(k ** 2, [1e-3, 1.0, 0.5, 0.5])
    with h5py.File(path, "w") as f:
        f.attrs["stage"] = "theory"
        f.attrs["resolved_deck"] = DECK.format(n=2048, rate=2.5e-5)
        c = f.create_group("coefficients")
        c.attrs["phi0"] = 0.84
        c.attrs["eps"] = 2.5e-5
        c.attrs["mode1_slowest"] = 1
        cg = f.create_group("closure")
        for kk, v in (closure or {}).items():
            cg.attrs[kk] = v
        f["relaxation/k"] = k
        f["relaxation/k"].attrs["dk"] = dk
        f["relaxation/lambda_re"] = lam
        f["relaxation/lambda_im"] = np.zeros_like(lam)
        f["relaxation/tau"] = -tau_sign / lam
        f["spectra/kx"] = k1
        f["spectra/ky"] = k1
        for l, M in ((1, E1), (2, np.ones_like(E1)), (3, 0.5 * np.ones_like(E1)), (4, 0.5 * np.ones_like(E1))):
            M = M.copy()
            M[n_modes, n_modes] = np.nan
            f[f"spectra/E{l}"] = M.T  # (ky rows) x (kx columns)
        if validity is not None:
            g = f.create_group("validity")
            for kk, v in validity.items():
                g.attrs[kk] = v
        if exact == "maps":
            for l in (1, 2, 3, 4):
                f[f"exact/E{l}"] = E1.T
        elif exact:
            f["exact/E"] = np.stack([E1, E1, E1, E1])
        if fluctuation:
            f["fluctuation/E"] = E1
            f["fluctuation"].attrs["E_equipartition"] = 1.0
        for g in ("exact", "fluctuation"):
            if omega_block is not None and g in f:
                f[g].attrs["omega_block"] = int(omega_block)


FAKE = """#!/usr/bin/python3
# a stand-in for `sheardem anisotropy` (tests only): answers from $FAKE_SHEARDEM_RESPONSES (JSON,
# keyed by the --map argument) and logs its argv to $FAKE_SHEARDEM_LOG
import json, os, sys
a = sys.argv[1:]
with open(os.environ["FAKE_SHEARDEM_LOG"], "a") as fh:
    fh.write(json.dumps(a) + "\\n")
if not a or a[0] != "anisotropy":
    sys.exit("fake sheardem: only the anisotropy command")
m = a[a.index("--map") + 1]
R = json.loads(os.environ["FAKE_SHEARDEM_RESPONSES"])
r = R.get(os.path.basename(a[1]) + ":" + m) or R[m]
if "exit" in r:
    print(r["message"], file=sys.stderr)
    sys.exit(r["exit"])
sh = [{"j": j + 1, "k": k, "A": A, "A_se": 0.01} for j, (k, A) in enumerate(zip(r["k"], r["A"]))]
out = {"file": a[1], "map": m, "shells": sh, "index_j1": {"A": r["A"][0], "se": 0.01},
       "index_j3": {"A": r["A"][2], "se": 0.01}, "systematic": 0.001,
       "cross_check": {"A": None, "se": None}, "converged": True}
out.update({k: r[k] for k in ("bands", "k_half", "k_half_systematic") if k in r})
print(json.dumps(out))
"""


class FakeStage:
    """SHEARDEM_BIN -> a fake `sheardem anisotropy` giving A(k) per map (callables of k)."""

    def __init__(self, d, responses):
        self.bin = os.path.join(d, "fake-sheardem")
        self.log = os.path.join(d, "fake.log")
        with open(self.bin, "w") as fh:
            fh.write(FAKE)
        os.chmod(self.bin, 0o755)
        self.responses = responses

    def __enter__(self):
        self.old = {k: os.environ.get(k) for k in ("SHEARDEM_BIN", "FAKE_SHEARDEM_LOG", "FAKE_SHEARDEM_RESPONSES")}
        os.environ["SHEARDEM_BIN"] = self.bin
        os.environ["FAKE_SHEARDEM_LOG"] = self.log
        os.environ["FAKE_SHEARDEM_RESPONSES"] = json.dumps(self.responses)
        return self

    def __exit__(self, *exc):
        for k, v in self.old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v

    def calls(self):
        if not os.path.exists(self.log):
            return []
        with open(self.log) as fh:
            return [json.loads(l) for l in fh]


def shells_response(L=100.0, n=31, A=lambda k: 0.5 + 0 * k):
    k = 2 * np.pi * np.arange(1, n + 1) / L
    return {"k": k.tolist(), "A": [float(x) for x in A(k)]}


def load_json(path):
    with open(path) as fh:
        return json.load(fh)


def run(argv):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        rc = main(argv)
    return rc, buf.getvalue()


class StageNumbers(unittest.TestCase):
    """The plot tool quotes the C++ stage's anisotropy (format_version 2) and computes none."""

    def test_no_python_anisotropy_estimator_left(self):
        import sheardem_plot
        pkg = os.path.dirname(sheardem_plot.__file__)
        src = ""
        for f in sorted(os.listdir(pkg)):
            if f.endswith(".py"):
                with open(os.path.join(pkg, f)) as fh:
                    src += fh.read()
        for name in ("set_anisotropy", "ratio_anisotropy", "map_shells", "lattice bias", "cos(4"):
            self.assertNotIn(name, src, f"a Python anisotropy estimator is back: {name!r}")

    def test_quotes_the_file_not_the_map(self):
        # the map is strongly anisotropic (cos 4 theta amplitude 0.5) but the stage says 0.001 +- 0.005:
        # every verdict must be the stage's ('absent'), never recomputed from the map
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, A=0.001, A_se=0.005, map_amp=0.5, systematic=0.002, tau_int=3.5, legacy=0.4)
            rc, out = run(["spectrum", p])
            self.assertEqual(rc, 0, out)
            s = load_json(os.path.join(d, "spectrum.json"))["spectra"][0]
            self.assertEqual(s["verdict"], "absent")
            self.assertEqual(s["anisotropy_index"], 0.001)
            self.assertEqual(s["anisotropy_index_se"], 0.005)
            self.assertEqual(s["systematic"], 0.002)
            self.assertEqual(s["tau_int_samples"], 3.5)
            self.assertAlmostEqual(s["n_effective"], 50 / 7.0)
            self.assertEqual(s["legacy_index_biased"], 0.4)
            self.assertEqual(s["shells"]["A"], [0.001] * 31)
            self.assertIn("quadrupole absent", out)
            self.assertIn("tau_int = 3.5 samples", out)
            self.assertIn("Legacy ratio (lattice-biased, not a verdict)", out)

    def test_version_1_refused_with_the_reason(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, version=1)
            r = subprocess.run([os.path.join(HERE, "sheardem-plot"), "spectrum", p], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("written by an older sheardem", r.stderr)
            self.assertIn("re-run sheardem spectrum", r.stderr)
            for cmd in (["fig2", p], ["check", d]):
                rc, out = run(cmd)
                self.assertNotEqual(rc, 0, out)

    def test_missing_v2_dataset_names_it(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p)
            with h5py.File(p, "r+") as f:
                del f["errors/tau_int"]
            r = subprocess.run([os.path.join(HERE, "sheardem-plot"), "spectrum", p], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("tau_int", r.stderr)

    def test_verdicts(self):
        self.assertEqual(an.anisotropy_verdict(0.3, 0.03)["verdict"], "present")
        self.assertEqual(an.anisotropy_verdict(-0.3, 0.03)["verdict"], "opposite")
        self.assertEqual(an.anisotropy_verdict(0.001, 0.005)["verdict"], "absent")
        self.assertEqual(an.anisotropy_verdict(0.1, 0.05)["verdict"], "inconclusive")
        self.assertEqual(an.anisotropy_verdict(0.1, float("nan"))["verdict"], "inconclusive")
        # 5 se, but a knot-spacing systematic of 0.03 brings it to 2.8 sigma
        self.assertEqual(an.anisotropy_verdict(0.1, 0.02, systematic=0.0)["verdict"], "present")
        v = an.anisotropy_verdict(0.1, 0.02, systematic=0.03)
        self.assertEqual(v["verdict"], "inconclusive")
        self.assertAlmostEqual(v["z"], 0.1 / math.hypot(0.02, 0.03))
        self.assertEqual(an.anisotropy_verdict(0.3, 0.01, converged=False)["verdict"], "inconclusive")

    def test_spectrum_require_quadrupole_exit_status(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, A=0.004, A_se=0.01)
            rc, out = run(["spectrum", p, "--require-quadrupole"])
            self.assertEqual(rc, 1, out)
            self.assertIn("REJECTED", out)
            write_spectrum(p, A=0.1, A_se=0.01)
            rc, out = run(["spectrum", p, "--require-quadrupole"])
            self.assertEqual(rc, 0, out)


def quadrupole_at_large_scales(path, **kw):
    """The brief's file: the large band 0.5 +- 0.02 (shells 1-3 of L = 50), the grain band 0.0 +-
    0.002, the grain-weighted j >= 3 index 0.03 +- 0.002 with a knot systematic 0.015 (so that, read
    as the headline, it would be 'inconclusive'); per shell 0.5 at k d_m < 0.5 falling to 0."""
    k = 2 * np.pi * np.arange(1, 32) / 50.0
    shell_A = np.clip(0.5 * (1.5 - k), 0.0, 0.5)
    write_spectrum(path, A=0.03, A_se=0.002, systematic=0.015, L=50.0, shell_A=shell_A,
                   shell_se=np.full(31, 0.03), k_half=0.95,
                   bands={"box": (0.5, 0.03, 0.01), "large": (0.5, 0.02, 0.005), "meso": (0.2, 0.01, 0.01),
                          "grain": (0.0, 0.002, 0.001)}, **kw)


class Bands(unittest.TestCase):
    """Every verdict, title, check and JSON headline is the large band's (k d_m < 0.5), never the
    grain-weighted j >= 3 index."""

    def test_large_band_is_the_verdict_not_the_j3_index(self):
        from sheardem_plot import h5io
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            quadrupole_at_large_scales(p)
            s = h5io.Spectrum(p)
            L = s.bands["large"]
            self.assertEqual((L["A"], L["A_se"], L["systematic"], L["shells"]), (0.5, 0.02, 0.005, "1-3"))
            self.assertEqual((L["shell_first"], L["shell_last"], L["k_min"], L["k_max"]), (1, 3, 0.0, 0.5))
            self.assertEqual((s.bands["grain"]["shells"], s.bands["meso"]["shells"]), ("12-31", "4-11"))
            self.assertEqual((s.k_half, s.k_half_se), (0.95, 0.05))
            self.assertIsNone(s.bands_note)
            v = an.spectrum_verdict(s)
            self.assertEqual((v["verdict"], v["band"], v["A"]), ("present", "large", 0.5))
            self.assertAlmostEqual(v["z"], 0.5 / math.hypot(0.02, 0.005))
            vs = an.band_verdicts(s)
            self.assertEqual({n: x["verdict"] for n, x in vs.items()},
                             {"box": "present", "large": "present", "meso": "present", "grain": "absent"})
            # the j >= 3 index read as the headline would not say 'present': the difference is the point
            j3 = an.anisotropy_verdict(s.A_j3, s.A_j3_se, systematic=s.systematic_j3)["verdict"]
            self.assertEqual(j3, "inconclusive")
            self.assertNotEqual(j3, v["verdict"])
            # the summary: the per-shell A(k) first, the bands, the length, the j >= 3 index by its name
            summ = s.anisotropy_summary()
            self.assertEqual(list(summ)[:5], ["shells", "bands", "bands_note", "headline", "anisotropy_length"])
            self.assertEqual(summ["headline"]["A"], 0.5)
            self.assertEqual(summ["grain_weighted_index_j3"]["A"], 0.03)
            self.assertIn("grain-weighted index, shells j >= 3", summ["grain_weighted_index_j3"]["label"])
            self.assertEqual(summ["anisotropy_length"]["k_half"], 0.95)

    def test_figures_and_check_print_the_large_band(self):
        with tempfile.TemporaryDirectory() as d:
            quadrupole_at_large_scales(os.path.join(d, "spectrum.h5"))
            for i, st in enumerate((0.5, 1.0)):
                write_snapshot(os.path.join(d, f"snapshot_{i:06d}.h5"), strain=st, seed=i)
            p = os.path.join(d, "spectrum.h5")
            rc, out = run(["spectrum", p, "--require-quadrupole"])
            self.assertEqual(rc, 0, out)
            self.assertIn("the large band large k d_m<0.5 (shells 1-3) A = 0.500 ± 0.020", out)
            self.assertIn("k_half d_m = 0.950 ± 0.050", out)
            self.assertIn("grain k d_m>=1.5: A = 0.0000 ± 0.0020, absent", out)
            js = load_json(os.path.join(d, "spectrum.json"))["spectra"][0]
            self.assertEqual((js["verdict"], js["verdict_band"], js["headline"]["A"]), ("present", "large", 0.5))
            self.assertEqual(js["bands"]["grain"]["A"], 0.0)
            self.assertEqual(js["band_verdicts"]["grain"]["verdict"], "absent")
            self.assertEqual(js["grain_weighted_index_j3"]["A"], 0.03)
            rc, out = run(["spectrum", p, "--require-no-quadrupole"])
            self.assertEqual(rc, 1, out)
            self.assertIn("REJECTED (--require-no-quadrupole)", out)
            rc, out = run(["fig2", p])
            self.assertEqual(rc, 0, out)
            self.assertIn("large k d_m<0.5: A = 0.500 ± 0.020, present", out)
            a = load_json(os.path.join(d, "fig2.json"))["panels"][0]
            self.assertEqual((a["verdict"]["verdict"], a["verdict"]["band"]), ("present", "large"))
            self.assertTrue(a["title"].endswith("\nlarge k d_m<0.5: A = 0.500 ± 0.020, present"), a["title"])
            self.assertEqual(a["bands"]["large"]["A"], 0.5)
            rc, out = run(["check", d, "--require-quadrupole", "--json", os.path.join(d, "c.json")])
            self.assertEqual(rc, 0, out)
            self.assertIn("[PASS] anisotropy: large k d_m<0.5 (shells 1-3): A = 0.500 ± 0.020", out)
            rc, out = run(["check", d, "--require-no-quadrupole"])
            self.assertEqual(rc, 1, out)
            self.assertIn("--require-no-quadrupole needs anything but 'present'", out)
            with self.assertRaises(SystemExit) as cm, contextlib.redirect_stderr(io.StringIO()):
                run(["check", d, "--require-quadrupole", "--require-no-quadrupole"])
            self.assertEqual(cm.exception.code, 2)  # argparse: the two exclude each other

    def test_null_file_is_not_present(self):
        # no quadrupole at large scales (0.01 +- 0.02); strong in the box shells 1-2 (0.3 +- 0.02) and
        # in the grain-weighted index (0.3 +- 0.01): neither may decide
        with tempfile.TemporaryDirectory() as d:
            for i, st in enumerate((0.5, 1.0)):
                write_snapshot(os.path.join(d, f"snapshot_{i:06d}.h5"), strain=st, seed=i)
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, A=0.3, A_se=0.01, bands={"large": (0.01, 0.02), "box": (0.3, 0.02)})
            rc, out = run(["spectrum", p, "--require-no-quadrupole"])
            self.assertEqual(rc, 0, out)
            v = load_json(os.path.join(d, "spectrum.json"))["spectra"][0]["verdict"]
            self.assertIn(v, ("absent", "inconclusive"))
            rc, out = run(["spectrum", p, "--require-quadrupole"])
            self.assertEqual(rc, 1, out)
            rc, out = run(["check", d, "--require-no-quadrupole"])
            self.assertEqual(rc, 0, out)
            self.assertIn("as --require-no-quadrupole asks", out)
            rc, out = run(["check", d, "--require-quadrupole"])
            self.assertEqual(rc, 1, out)
            # the band's knot systematic in quadrature: 0.1 +- 0.02 with 0.03 is 2.8 sigma
            write_spectrum(p, A=0.3, A_se=0.01, bands={"large": (0.1, 0.02, 0.03)})
            rc, out = run(["spectrum", p])
            self.assertEqual(load_json(os.path.join(d, "spectrum.json"))["spectra"][0]["verdict"], "inconclusive")

    def test_old_file_without_bands_loads(self):
        from sheardem_plot import h5io
        with tempfile.TemporaryDirectory() as d:
            for i, st in enumerate((0.5, 1.0)):
                write_snapshot(os.path.join(d, f"snapshot_{i:06d}.h5"), strain=st, seed=i)
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, A=0.3, A_se=0.01, bands=False)
            s = h5io.Spectrum(p)
            self.assertTrue(all(b["missing"] and math.isnan(b["A"]) for b in s.bands.values()))
            self.assertIn("no /anisotropy/bands", s.bands_note)
            self.assertTrue(math.isnan(s.k_half))
            v = an.spectrum_verdict(s)
            self.assertEqual(v["verdict"], "inconclusive")
            self.assertIn("no /anisotropy/bands", v["text"])
            rc, out = run(["spectrum", p])
            self.assertEqual(rc, 0, out)
            js = load_json(os.path.join(d, "spectrum.json"))["spectra"][0]
            self.assertIsNone(js["bands"]["large"]["A"])
            self.assertIn("no /anisotropy/bands", js["bands_note"])
            self.assertEqual(js["anisotropy_index"], 0.3)  # the j >= 3 index still read, under its name
            rc, out = run(["spectrum", p, "--require-no-quadrupole"])
            self.assertEqual(rc, 1, out)  # nothing to judge is no evidence of no quadrupole
            rc, out = run(["fig2", p])
            self.assertEqual(rc, 0, out)
            rc, out = run(["check", d])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] anisotropy", out)
            self.assertIn("no /anisotropy/bands", out)

    def test_partial_band_layout_names_it(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p)
            with h5py.File(p, "r+") as f:
                del f["anisotropy/bands/large/A_se"]
            r = subprocess.run([os.path.join(HERE, "sheardem-plot"), "spectrum", p], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("/anisotropy/bands/large/A_se", r.stderr)

    def test_stage_bands_of_a_theory_map(self):
        with tempfile.TemporaryDirectory() as d:
            tp = os.path.join(d, "theory.h5")
            write_theory(tp)
            resp = shells_response(100.0, 31)
            resp["bands"] = {n: {"A": 0.5, "A_se": 0.01, "systematic": 0.001, "k_min": 0.0, "k_max": 0.5,
                                 "shells": [1, 7]} for n in ("box", "large", "meso", "grain")}
            resp["k_half"] = 1.2
            with FakeStage(d, {"/spectra/E1": resp, "/old": shells_response(100.0, 31)}):
                r = stage.anisotropy_of_map(tp, "/spectra/E1")
                old = stage.anisotropy_of_map(tp, "/old")
            self.assertEqual(r["bands"]["large"]["A"], 0.5)
            self.assertEqual(r["bands"]["large"]["shells"], [1, 7])
            self.assertEqual(r["k_half"], 1.2)
            self.assertIsNone(old["bands"])  # an older binary: no bands, no crash
            self.assertTrue(math.isnan(old["k_half"]))


class TheoryFig3(unittest.TestCase):
    def test_fig3_ratio_from_stage_numbers_on_valid_shells(self):
        with tempfile.TemporaryDirectory() as d:
            sp, tp = os.path.join(d, "spectrum.h5"), os.path.join(d, "theory.h5")
            write_spectrum(sp, A=0.1, A_se=0.01, shell_se=np.full(31, 0.02), L=50.0)
            write_theory(tp, L=100.0, n_modes=64, exact=True,
                         validity={"k_exceptional": 1.0, "P": 0.1, "max_eps_a": 0.2})
            # paper E_1: A = 0.2 below k = 1.0 and -0.4 above; exact E_1: 0.4 everywhere
            resp = {"/spectra/E1": shells_response(100.0, 63, lambda k: np.where(k < 1.0, 0.2, -0.4)),
                    "/map": shells_response(100.0, 63, lambda k: 0.4 + 0 * k)}
            with FakeStage(d, resp) as fake:
                rc, out = run(["fig3", sp, tp, "--out", os.path.join(d, "f3.png")])
                self.assertEqual(rc, 0, out)
                maps = [c[c.index("--map") + 1] for c in fake.calls()]
            self.assertEqual(maps, ["/spectra/E1", "/map"])
            js = load_json(os.path.join(d, "f3.json"))
            paper = js["comparisons"]["paper E1"]["summary"]
            # MD shells of L = 50 with k < 1: j = 1..7 (k_j = 0.126 j)
            self.assertEqual(paper["n_valid_shells"], 7)
            self.assertAlmostEqual(paper["ratio"], 0.5, places=6)
            self.assertAlmostEqual(paper["ratio_se"], 0.02 / 0.2 / math.sqrt(7), places=6)
            self.assertAlmostEqual(js["comparisons"]["exact E1"]["summary"]["ratio"], 0.25, places=6)
            self.assertEqual((js["md_headline"]["band"], js["md_headline"]["A"]), ("large", 0.1))
            self.assertEqual(js["md_grain_weighted_index_j3"]["A"], 0.1)
            self.assertIn("Fig. 3: MD large k d_m<0.5: A = 0.100 ± 0.010, present", out)

    def test_fig3_without_validity_gives_no_agreement_number(self):
        with tempfile.TemporaryDirectory() as d:
            sp, tp = os.path.join(d, "spectrum.h5"), os.path.join(d, "theory.h5")
            write_spectrum(sp, A=0.1, A_se=0.01)
            write_theory(tp, L=100.0, n_modes=64)
            with FakeStage(d, {"/spectra/E1": shells_response(100.0, 63)}):
                rc, out = run(["fig3", sp, tp, "--out", os.path.join(d, "f3.png")])
            self.assertEqual(rc, 0, out)
            js = load_json(os.path.join(d, "f3.json"))
            self.assertFalse(js["summary"]["theory_usable"])
            self.assertEqual(js["summary"]["n_valid_shells"], 0)
            self.assertIsNone(js["summary"]["ratio"])
            self.assertIn("no /validity", out)

    def test_agreement_number_with_band_and_seeds(self):
        # MD A = 0.1 +- 0.02 on all 31 shells; nominal exact E1 A = 0.4 -> R = 0.25. Band members
        # (exact E1): JR mu_c -2 SE 0.5, +2 SE 0.2, omega off 0.4; GD +2 SE 0.5 (listed first), GD
        # nominal 0.25 (R = 0.4, the GD nominal whatever the order). Two seed spectra
        # with A = 0.08 and 0.12 give R_s = 0.2, 0.3. The fluctuation E has A = 0.01 (~0): no ratio.
        with tempfile.TemporaryDirectory() as d:
            sp = os.path.join(d, "spectrum.h5")
            write_spectrum(sp, A=0.1, A_se=0.01, shell_se=np.full(31, 0.02), L=50.0, attrs={"n_seeds": 2})
            seeds = []
            for i, a_s in enumerate((0.08, 0.12)):
                seeds.append(os.path.join(d, f"seed{i}.h5"))
                write_spectrum(seeds[-1], A=a_s, A_se=0.01, shell_se=np.full(31, 0.02), L=50.0)
            files = {"nominal.h5": ("jenkins_richman", 0, True, 0.4),
                     "jr_m2.h5": ("jenkins_richman", -2, True, 0.5), "jr_p2.h5": ("jenkins_richman", 2, True, 0.2),
                     "jr_off.h5": ("jenkins_richman", 0, False, 0.4), "gd_p2.h5": ("garzo_dufty", 2, True, 0.5),
                     "gd.h5": ("garzo_dufty", 0, True, 0.25)}
            resp = {"/spectra/E1": shells_response(100.0, 63, lambda k: 0.3 + 0 * k),
                    "/fluctuation/E": shells_response(100.0, 63, lambda k: 0.01 + 0 * k)}
            for name, (cl, sh, om, A_ex) in files.items():
                write_theory(os.path.join(d, name), L=100.0, n_modes=64, exact="maps", fluctuation=True,
                             validity={"k_exceptional": 1.0, "P": 0.1, "max_eps_a": 2.0}, omega_block=om,
                             closure={"kinetic": cl, "mu_c": 0.29 + 0.004 * sh, "mu_c_se": 0.004,
                                      "mu_c_shift_se": float(sh), "mu_c_source": "run/timeseries.h5"})
                resp[name + ":/exact/E1"] = shells_response(100.0, 63, lambda k, A=A_ex: A + 0 * k)
            band = [os.path.join(d, n) for n in files if n != "nominal.h5"]
            with FakeStage(d, resp):
                rc, out = run(["fig3", sp, os.path.join(d, "nominal.h5"), "--out", os.path.join(d, "f3.png"),
                               "--theory-band", *band, "--seeds", *seeds])
            self.assertEqual(rc, 0, out)
            js = load_json(os.path.join(d, "f3.json"))
            tab = {(c["construction"], c["closure"]): c for c in js["agreement"]}
            jr = tab[("exact E1", "jenkins_richman")]
            self.assertEqual(jr["measure"], "ratio")
            self.assertAlmostEqual(jr["R"], 0.25, places=6)
            self.assertAlmostEqual(jr["R_se_shells"], 0.02 / 0.4 / math.sqrt(31), places=6)
            self.assertAlmostEqual(jr["R_se_seeds"], np.std([0.2, 0.3], ddof=1) / math.sqrt(2), places=6)
            self.assertAlmostEqual(jr["R_se_md"], jr["R_se_seeds"], places=12)  # the larger of the two
            self.assertEqual(jr["n_band_members"], 3)
            self.assertAlmostEqual(jr["R_band"][0], 0.2, places=6)
            self.assertAlmostEqual(jr["R_band"][1], 0.5, places=6)
            self.assertAlmostEqual(jr["R_error_total"], math.hypot(jr["R_se_md"], 0.15), places=6)
            gd = tab[("exact E1", "garzo_dufty")]
            self.assertAlmostEqual(gd["R"], 0.4, places=6)
            self.assertEqual(gd["nominal"]["closure"], "garzo_dufty")
            self.assertEqual(gd["R_band"], [0.2, 0.4])
            self.assertAlmostEqual(tab[("exact E1", "all closures")]["R_band"][1], 0.5, places=6)
            # the fluctuation E is ~0: the difference, never a ratio
            fl = tab[("fluctuation E", "jenkins_richman")]
            self.assertEqual(fl["measure"], "difference")
            self.assertIsNone(fl["R"])
            self.assertAlmostEqual(fl["D"], 0.09, places=6)
            self.assertAlmostEqual(fl["D_se_shells"], 0.02 / math.sqrt(31), places=6)
            # paper E1 with max_eps_a >= 1: valid nowhere, no number
            self.assertIsNone(tab[("paper E1", "jenkins_richman")]["measure"])
            self.assertIn("exact E1 (jenkins_richman): R = A_MD/A_th = 0.25", out)
            self.assertIn("no ratio", out)

    def test_theory_near_zero_is_never_divided_by(self):
        k = 0.1 * np.arange(1, 11)
        for th in (np.full(10, 1e-3), np.zeros(10), np.full(10, -0.02)):
            rows = an.compare_shells(k, np.full(10, 0.1), np.full(10, 0.02), k, th, 2.0, 2.0)
            self.assertTrue(all(r["ratio"] is None and r["ratio_se"] is None for r in rows))
            ag = an.agreement(rows)
            self.assertEqual(ag["measure"], "difference")
            self.assertIsNone(ag["ratio"])
            self.assertAlmostEqual(ag["difference"], 0.1 - th[0])
            self.assertAlmostEqual(ag["difference_se"], 0.02 / math.sqrt(10))
            c = an.combine_agreement(ag)
            self.assertEqual(c["measure"], "difference")
            self.assertIsNone(c["R"])
            self.assertAlmostEqual(c["D_se_md"], 0.02 / math.sqrt(10))
        # the seed scatter: of the mean for an ensemble spectrum, of one seed for a seed's own
        seeds = [{"ratio": 0.2, "difference": 0.0}, {"ratio": 0.3, "difference": 0.0}]
        nom = {"measure": "ratio", "n_valid_shells": 3, "ratio": 0.25, "ratio_se": 0.01}
        sd = np.std([0.2, 0.3], ddof=1)
        self.assertAlmostEqual(an.combine_agreement(nom, seeds, main_is_mean=True)["R_se_md"], sd / math.sqrt(2))
        self.assertAlmostEqual(an.combine_agreement(nom, seeds, main_is_mean=False)["R_se_md"], sd)
        # a theory at 0.05 on 6 shells and ~0 on 4: the ratio over the 6 (a majority)
        th = np.where(np.arange(10) < 6, 0.05, 0.001)
        ag = an.agreement(an.compare_shells(k, np.full(10, 0.1), np.full(10, 0.02), k, th, 2.0, 2.0))
        self.assertEqual((ag["measure"], ag["n_ratio_shells"]), ("ratio", 6))
        self.assertAlmostEqual(ag["ratio"], 2.0)

    def test_stage_error_is_an_input_error(self):
        with tempfile.TemporaryDirectory() as d:
            tp = os.path.join(d, "theory.h5")
            write_theory(tp)
            with FakeStage(d, {"/spectra/E1": {"exit": 2, "message": "theory.h5: /spectra/E1 is not 2D"}}):
                with self.assertRaises(Exception) as cm:
                    stage.anisotropy_of_map(tp, "/spectra/E1")
            self.assertIn("is not 2D", str(cm.exception))
            self.assertIn("exited 2", str(cm.exception))


class Check(unittest.TestCase):
    def make_run(self, d, profile=None, amp=0.3, A_se=0.03, **kw):
        for i, s in enumerate((0.5, 1.0)):
            write_snapshot(os.path.join(d, f"snapshot_{i:06d}.h5"), strain=s, profile=profile, seed=i)
        write_spectrum(os.path.join(d, "spectrum.h5"), A=amp, A_se=A_se, **kw)

    def test_linear_profile_passes(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d)
            rc, out = run(["check", d, "--json", os.path.join(d, "c.json")])
            self.assertEqual(rc, 0, out)
            js = load_json(os.path.join(d, "c.json"))
            prof = [c for c in js["checks"] if c["check"] == "profile"]
            self.assertEqual(len(prof), 2)
            for c in prof:
                self.assertLess(abs(c["slope_rel_dev"]), 0.02)
                self.assertGreater(c["r2"], 0.99)

    def test_nonlinear_profile_fails(self):
        L = 60.0
        with tempfile.TemporaryDirectory() as d:
            # a shear band: u_x = rate y + 0.5 rate L sin(2 pi y / L)
            self.make_run(d, profile=lambda y: RATE * y + 0.5 * RATE * L * np.sin(2 * np.pi * y / L))
            rc, out = run(["check", d])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] profile", out)

    def test_wrong_slope_fails(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, profile=lambda y: 1.1 * RATE * y)  # linear, 10 % too steep
            rc, out = run(["check", d])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] profile", out)

    def test_opposite_anisotropy_fails_unresolved_passes(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, amp=-0.3, A_se=0.03)
            rc, out = run(["check", d])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] anisotropy", out)
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, amp=0.05, A_se=0.1)
            rc, out = run(["check", d])
            self.assertEqual(rc, 0, out)
            self.assertIn("inconclusive", out)
            rc, out = run(["check", d, "--require-quadrupole"])
            self.assertEqual(rc, 1, out)

    def test_require_quadrupole_uses_the_large_band(self):
        # shells 1-2 (index_j1 0.3) and the grain-weighted j >= 3 index (0.3 +- 0.01) are strong; the
        # verdict must use the large band (0.01 +- 0.01)
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, amp=0.3, A_se=0.01, index_j1=0.3, bands={"large": (0.01, 0.01)})
            rc, out = run(["check", d, "--require-quadrupole", "--json", os.path.join(d, "c.json")])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] anisotropy", out)
            self.assertIn("rejected", out)
            c = [c for c in load_json(os.path.join(d, "c.json"))["checks"] if c["check"] == "anisotropy"][0]
            self.assertEqual((c["A"], c["band"]), (0.01, "large"))
            self.assertEqual((c["index_j1"], c["anisotropy_index"]), (0.3, 0.3))
            self.assertEqual(c["bands"]["large"]["A"], 0.01)
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, amp=0.01, A_se=0.01, index_j1=-0.3, bands={"large": (0.1, 0.01)})
            rc, out = run(["check", d, "--require-quadrupole"])
            self.assertEqual(rc, 0, out)
            # n-sigma option kept: 10 sigma asked, 8.9 given (systematic 0.005 in quadrature)
            rc, out = run(["check", d, "--require-quadrupole", "--n-sigma", "10"])
            self.assertEqual(rc, 1, out)

    def test_sign_flip_must_be_consistent(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, amp=0.1, A_se=0.01)
            p = os.path.join(d, "spectrum.h5")
            with h5py.File(p, "r+") as f:  # only the root index flipped: the file contradicts itself
                f["anisotropy_index"][...] = -f["anisotropy_index"][...]
            rc, out = run(["check", d])
            self.assertEqual(rc, 1, out)
            self.assertIn("contradicts itself", out)
            with h5py.File(p, "r+") as f:  # j >= 3 both flipped, the bands not: the large band still +
                f["anisotropy/index_j3"][...] = -f["anisotropy/index_j3"][...]
            rc, out = run(["check", d])
            self.assertEqual(rc, 0, out)
            with h5py.File(p, "r+") as f:  # the bands flipped too (the CI's sign control): resolved, wrong sign
                for b in f["anisotropy/bands"]:
                    f[f"anisotropy/bands/{b}/A"][...] = -f[f"anisotropy/bands/{b}/A"][...]
            rc, out = run(["check", d])
            self.assertEqual(rc, 1, out)
            self.assertIn("sign opposite to the paper's", out)

    def test_short_blocks_and_unconverged_fit_are_said(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, amp=0.1, A_se=0.01, blocks_long_enough=0.0)
            rc, out = run(["check", d])
            self.assertIn("WARNING: blocks shorter than 5 tau_int", out)
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d, amp=0.1, A_se=0.01, converged=0)
            rc, out = run(["check", d, "--require-quadrupole"])
            self.assertEqual(rc, 1, out)
            self.assertIn("did not converge", out)

    def test_theory_checks(self):
        pos = lambda k: 0.5 + 0 * k  # noqa: E731
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d)
            tp = os.path.join(d, "theory.h5")
            ok = {"k_exceptional": 0.3, "P": 0.05, "max_eps_a": 0.4}
            # valid first order: E_1 positive below k* = 0.3, negative above (past k* it may be)
            write_theory(tp, validity=ok)
            resp = {"/spectra/E1": shells_response(100.0, 31, lambda k: np.where(k < 0.3, 0.5, -0.5))}
            with FakeStage(d, resp) as fake:
                rc, out = run(["check", d, "--theory", tp, "--json", os.path.join(d, "c.json")])
                self.assertEqual(rc, 0, out)
                self.assertIn("[PASS] theory E1 quadrupole", out)
                self.assertEqual(fake.calls()[0], ["anisotropy", tp, "--map", "/spectra/E1", "--kx", "/spectra/kx",
                                                   "--ky", "/spectra/ky"])
            c = [c for c in load_json(os.path.join(d, "c.json"))["checks"]
                 if c["check"] == "theory E1 quadrupole"][0]
            self.assertEqual(c["shells"], 4)  # k_j = 0.0628 j < 0.3: j = 1..4
            # --theory-k-max narrows further
            with FakeStage(d, resp):
                rc, out = run(["check", d, "--theory", tp, "--theory-k-max", "0.15", "--json", os.path.join(d, "c.json")])
            c = [c for c in load_json(os.path.join(d, "c.json"))["checks"]
                 if c["check"] == "theory E1 quadrupole"][0]
            self.assertEqual(c["shells"], 2)
            # negative below k*: fails
            with FakeStage(d, {"/spectra/E1": shells_response(100.0, 31, lambda k: np.where(k < 0.2, 0.5, -0.5))}):
                rc, out = run(["check", d, "--theory", tp])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] theory E1 quadrupole", out)
            # first order invalid (issue 12: max |eps a| = 192 at the CI deck): skipped, said why
            write_theory(tp, validity={"k_exceptional": 0.3, "P": 0.05, "max_eps_a": 192.0})
            with FakeStage(d, {"/spectra/E1": shells_response(100.0, 31, lambda k: -0.5 + 0 * k)}):
                rc, out = run(["check", d, "--theory", tp])
            self.assertEqual(rc, 0, out)
            self.assertIn("[SKIP] theory E1 quadrupole", out)
            self.assertIn("max |eps a| = 192 >= 1", out)
            self.assertNotIn("[PASS] theory E1 quadrupole", out)
            # no /validity (older theory.h5): skipped, said why
            write_theory(tp)
            with FakeStage(d, {"/spectra/E1": shells_response(100.0, 31, pos)}):
                rc, out = run(["check", d, "--theory", tp])
            self.assertEqual(rc, 0, out)
            self.assertIn("[SKIP] theory E1 quadrupole", out)
            self.assertIn("no /validity", out)
            self.assertIn("1 skipped", out)
            write_theory(tp, tau_sign=-1.0, validity=ok)
            with FakeStage(d, {"/spectra/E1": shells_response(100.0, 31, pos)}):
                rc, out = run(["check", d, "--theory", tp])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] theory tau", out)

    def test_a_check_of_skips_only_fails(self):
        rep = __import__("sheardem_plot.checks", fromlist=["Report"]).Report()
        with contextlib.redirect_stdout(io.StringIO()):
            rep.skip("x", "nothing applied")
        self.assertFalse(rep.ok)


class Figures(unittest.TestCase):
    def test_fig1_fig5_small_and_coarse(self):
        with tempfile.TemporaryDirectory() as d:
            write_snapshot(os.path.join(d, "snapshot_000001.h5"), n=2048, L=50.0, strain=0.5)
            write_snapshot(os.path.join(d, "snapshot_000002.h5"), n=2048, L=50.0, strain=1.0, seed=1)
            rc, out = run(["fig1", d])
            self.assertEqual(rc, 0)
            js = load_json(os.path.join(d, "fig1.json"))
            self.assertEqual([p["strain"] for p in js["panels"]], [0.5, 1.0])
            self.assertEqual(js["panels"][0]["drawn"], "all particles")
            rc, out = run(["fig1", d, "--max-arrows", "1024", "--out", os.path.join(d, "c.png")])
            self.assertIn("coarse-grained", load_json(os.path.join(d, "c.json"))["panels"][0]["drawn"])
            rc, out = run(["fig5", d])
            self.assertEqual(rc, 0)
            js = load_json(os.path.join(d, "fig5.json"))
            for p in js["panels"]:
                self.assertAlmostEqual(p["slope"] / p["rate"], 1.0, delta=0.03)

    def test_fig2_sweep_layout_rows_phi_columns_rate(self):
        with tempfile.TemporaryDirectory() as d:
            pts, vals = [], []
            for phi in (0.80, 0.84):
                for rate in (2.5e-5, 2.5e-3):
                    name = f"p{len(pts)}"
                    os.makedirs(os.path.join(d, name))
                    write_spectrum(os.path.join(d, name, "spectrum.h5"), A=0.3 if phi > 0.82 else 0.0,
                                   A_se=0.03, tau_int=4.0)
                    pts.append(name)
                    vals.append([phi, rate])
            with h5py.File(os.path.join(d, "sweep.h5"), "w") as f:
                f.attrs["format"] = "sheardem-sweep"
                f.attrs["format_version"] = 1
                f.attrs["parameters"] = "system.phi,shear.rate"
                f.attrs["point_dirs"] = ",".join(pts)
                f["points/values"] = np.array(vals)
            rc, out = run(["fig2", d])
            self.assertEqual(rc, 0, out)
            js = load_json(os.path.join(d, "fig2.json"))
            self.assertEqual(js["layout"], [2, 2])
            a = [p for p in js["panels"] if p["panel"] == "a"][0]
            self.assertEqual((a["phi0"], a["rate"]), (0.84, 2.5e-5))
            self.assertEqual(a["label_source"], "sweep index")
            self.assertEqual(a["verdict"]["verdict"], "present")
            # the stage's numbers, quoted: index, se, systematic, tau_int, n_effective
            self.assertEqual((a["anisotropy_index"], a["anisotropy_index_se"], a["systematic"]), (0.3, 0.03, 0.005))
            self.assertEqual((a["tau_int_samples"], a["n_effective"]), (4.0, 6.25))
            self.assertIn("tau_int = 4 samples", out)

    def test_fig1_json_quotes_the_run_spectrum(self):
        with tempfile.TemporaryDirectory() as d:
            write_snapshot(os.path.join(d, "snapshot_000001.h5"), n=512, L=25.0, strain=1.0)
            write_spectrum(os.path.join(d, "spectrum.h5"), A=0.07, A_se=0.011, tau_int=5.0)
            rc, out = run(["fig1", d])
            self.assertEqual(rc, 0, out)
            r = load_json(os.path.join(d, "fig1.json"))["panels"][0]["run_spectrum"]
            self.assertEqual((r["anisotropy_index"], r["anisotropy_index_se"], r["tau_int_samples"]), (0.07, 0.011, 5.0))
            self.assertEqual(r["verdict"]["verdict"], "present")
            self.assertEqual((r["verdict"]["band"], r["bands"]["large"]["A"]), ("large", 0.07))
            self.assertEqual(set(r["band_verdicts"]), {"box", "large", "meso", "grain"})

    def test_fig2_labels_from_attributes(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, attrs={"phi": 0.7, "rate": 2.5e-4})
            rc, out = run(["fig2", p])
            js = load_json(os.path.join(d, "fig2.json"))
            self.assertEqual((js["panels"][0]["phi0"], js["panels"][0]["rate"]), (0.7, 2.5e-4))
            self.assertEqual(js["panels"][0]["label_source"], "attributes")

    def test_fig6(self):
        with tempfile.TemporaryDirectory() as d:
            tp = os.path.join(d, "theory.h5")
            write_theory(tp)
            rc, out = run(["fig6", tp])
            self.assertEqual(rc, 0)
            js = load_json(os.path.join(d, "fig6.json"))
            self.assertTrue(js["mode1_slowest_everywhere"])
            for s in js["tau_loglog_slope_small_k"]:
                self.assertAlmostEqual(s, -2.0, places=6)

    def test_executable_bad_input_exit_2(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "x.h5")
            with h5py.File(p, "w") as f:
                f.attrs["format"] = "sheardem-timeseries"
            r = subprocess.run([os.path.join(HERE, "sheardem-plot"), "spectrum", p], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("expected 'sheardem-spectrum'", r.stderr)


class SyntheticField(unittest.TestCase):
    """tools/synthetic/gaussian_field.py: the null/planted input of the CI negative control."""

    @staticmethod
    def gf():
        sys.path.insert(0, os.path.join(HERE, "..", "synthetic"))
        import gaussian_field
        return gaussian_field

    def mode_power(self, A0, frames=120, seed=3):
        """<|sum_i u_i exp(-i k.r_i)|^2> at the |n| = 5 lattice vectors on the axes, (5, 0) (0, 5),
        and at 53 deg, (3, 4) (4, 3) (3, -4) (4, -3): a test helper reading two mode groups, not an
        anisotropy estimator."""
        gf = self.gf()
        L = 40.0
        axes = np.array([[5, 0], [0, 5]])
        off = np.array([[3, 4], [4, 3], [3, -4], [4, -3]])
        pa = po = 0.0
        for pos, vel in gf.frames(2048, frames, L=L, spectrum="flat", a0=A0, n_max=8, seed=seed):
            u = vel[:, 0] + 1j * vel[:, 1]
            for grp, acc in ((axes, "a"), (off, "o")):
                F = np.exp(-1j * pos @ (2 * np.pi * grp.T / L)).T @ u
                if acc == "a":
                    pa += float(np.mean(np.abs(F) ** 2))
                else:
                    po += float(np.mean(np.abs(F) ** 2))
        return pa / po

    def test_planted_and_isotropic_mode_variances(self):
        gf = self.gf()
        n = np.array([[5, 0], [3, 4], [0, 5]])
        v = gf.mode_variance(n, 40.0, "k-2", a0=0.0)
        self.assertAlmostEqual(v[0], v[1], places=12)
        c = math.cos(4 * math.atan2(4, 3))
        v = gf.mode_variance(n, 40.0, "flat", a0=0.5)
        self.assertAlmostEqual(v[0] / v[1], 1.5 / (1 + 0.5 * c), places=12)
        self.assertAlmostEqual(v[2], v[0], places=12)
        # the modes: half plane, circle |n| <= n_max, no k = 0, no mirror pair twice
        m = gf.modes(8)
        self.assertTrue(np.all(np.hypot(m[:, 0], m[:, 1]) <= 8) and len(m) == len({tuple(x) for x in m}))
        self.assertFalse(any((-a, -b) in {tuple(x) for x in m} for a, b in m))
        with self.assertRaises(ValueError):
            gf.mode_variance(n, 40.0, "flat", a0=1.2)

    def test_field_at_particles_has_the_planted_ratio(self):
        c = math.cos(4 * math.atan2(4, 3))
        r0 = self.mode_power(0.0)
        r5 = self.mode_power(0.5)
        # white floor of random positions: ~ N u^2 per mode against ~ N^2 sigma^2 (N / modes ~ 20)
        self.assertAlmostEqual(r0, 1.0, delta=0.2)
        self.assertAlmostEqual(r5, 1.5 / (1 + 0.5 * c), delta=0.4)

    def test_dump_layout_and_seed(self):
        gf = self.gf()
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "f.dump")
            r = subprocess.run([sys.executable, os.path.join(HERE, "..", "synthetic", "gaussian_field.py"),
                                "--n", "64", "--frames", "3", "--n-max", "4", "--seed", "5", "--out", p],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(p) as fh:
                lines = fh.read().splitlines()
            self.assertEqual(len(lines), 3 * (9 + 64))
            L = gf.box_length(64, 0.84)
            self.assertEqual(lines[4], "ITEM: BOX BOUNDS xy xz yz pp pp pp")
            lo, hi, xy = (float(x) for x in lines[5].split())
            self.assertEqual((lo, xy), (0.0, 0.0))
            self.assertAlmostEqual(hi, L, places=12)
            self.assertEqual(lines[8], "ITEM: ATOMS id x y vx vy")
            rows = np.array([[float(x) for x in l.split()] for l in lines[9:73]])
            self.assertEqual(rows.shape, (64, 5))
            self.assertTrue(np.all((rows[:, 1:3] >= 0) & (rows[:, 1:3] < L)))
            pos, vel = next(gf.frames(64, 1, n_max=4, seed=5))
            self.assertTrue(np.allclose(rows[:, 3:5], vel, rtol=1e-9, atol=1e-15))
            pos2, vel2 = next(gf.frames(64, 1, n_max=4, seed=6))
            self.assertFalse(np.allclose(vel, vel2))


if __name__ == "__main__":
    unittest.main()
