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


def write_spectrum(path, amp=0.3, A=None, A_se=0.03, grid=64, L=50.0, rel_se=0.02, attrs=None):
    """Map E = exp(-k) (1 + amp cos 4 theta); the stored index is A (default amp)."""
    K2 = grid // 2
    idx = np.arange(-K2, K2)
    kx = 2 * np.pi * idx / L
    E = cos4_map(kx, kx, amp, slope=1.0)
    sh = an.map_shells(kx, kx, E, E * rel_se)
    nsh = K2 - 1
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "sheardem-spectrum"
        f.attrs["format_version"] = 1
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
        f["shells/k"] = 2 * np.pi * np.arange(1, nsh + 1) / L
        f["shells/count"] = np.array(sh["count"][:nsh], dtype=np.int64)
        f["shells/E"] = np.array(sh["E"][:nsh])
        f["shells/E_se"] = np.array(sh["E"][:nsh]) * rel_se
        f["shells/anisotropy"] = np.array(sh["anisotropy"][:nsh])
        f["shells/anisotropy_se"] = np.array(sh["anisotropy_se"][:nsh])
        f["anisotropy_index"] = np.array([amp if A is None else A])
        f["anisotropy_index_se"] = np.array([A_se])


def write_theory(path, amp=0.6, n_modes=32, L=100.0, tau_sign=1.0):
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
        f.create_group("closure")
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


def run(argv):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main(argv)
    return rc, buf.getvalue()


class Anisotropy(unittest.TestCase):
    def test_cos4_map_gives_its_amplitude_and_sign(self):
        kx = 2 * np.pi * np.arange(-32, 32) / 50.0
        for amp in (0.3, -0.2):
            sh = an.map_shells(kx, kx, cos4_map(kx, kx, amp))
            # the least-squares estimator is exact on every lattice shell (shell 1 included)
            self.assertTrue(np.allclose(sh["anisotropy"], amp, atol=1e-12), (amp, sh["anisotropy"]))
            self.assertAlmostEqual(sh["index"], amp, delta=1e-12)
            # the stage's ratio estimator 2<E cos4>/<E> is only right on average over many shells
            self.assertAlmostEqual(sh["ratio_index"], amp, delta=0.05 * abs(amp))
            # with a k-dependent amplitude E = exp(-k) (...) the shells are still close
            sh2 = an.map_shells(kx, kx, cos4_map(kx, kx, amp, slope=1.0))
            err = np.abs(np.array(sh2["anisotropy"]) - amp)
            self.assertTrue(np.all(err < 0.15 * abs(amp)), (amp, sh2["anisotropy"]))

    def test_lattice_bias_of_the_ratio_estimator(self):
        kx = 2 * np.pi * np.arange(-32, 32) / 50.0
        sh = an.map_shells(kx, kx, cos4_map(kx, kx, 0.0))
        # shell 2 (|n| in [1.5, 2.5)): 4 axis bins (cos 4 theta = 1) and 8 at 26.6 deg
        self.assertAlmostEqual(sh["ratio"][1], 2 * (4 - 8 * 0.28) / 12, delta=0.01)
        self.assertAlmostEqual(sh["ratio"][1], sh["ratio_bias"][1], places=12)
        self.assertLess(abs(sh["anisotropy"][1]), 1e-12)

    def test_isotropic_map_has_zero_anisotropy(self):
        kx = 2 * np.pi * np.arange(-32, 32) / 50.0
        sh = an.map_shells(kx, kx, cos4_map(kx, kx, 0.0, slope=1.0))
        self.assertLess(abs(sh["index"]), 0.02)

    def test_verdicts(self):
        self.assertEqual(an.anisotropy_verdict(0.3, 0.03)["verdict"], "present")
        self.assertEqual(an.anisotropy_verdict(-0.3, 0.03)["verdict"], "opposite")
        self.assertEqual(an.anisotropy_verdict(0.001, 0.005)["verdict"], "absent")
        self.assertEqual(an.anisotropy_verdict(0.1, 0.05)["verdict"], "inconclusive")
        self.assertEqual(an.anisotropy_verdict(0.1, float("nan"))["verdict"], "inconclusive")

    def test_spectrum_command_verdict_in_json(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, amp=0.3, A_se=0.03)
            rc, out = run(["spectrum", p])
            self.assertEqual(rc, 0)
            js = json.load(open(os.path.join(d, "spectrum.json")))
            s = js["spectra"][0]
            self.assertEqual(s["verdict"], "present")
            self.assertAlmostEqual(s["z"], 10.0, places=6)
            self.assertAlmostEqual(s["ls_anisotropy_index"], 0.3, delta=0.03)
            self.assertIn("quadrupole present", out)
            self.assertTrue(os.path.getsize(os.path.join(d, "spectrum.png")) > 1000)


class AngularComparison(unittest.TestCase):
    def test_harmonic_ratio_and_correlation(self):
        kx = 2 * np.pi * np.arange(-32, 32) / 50.0
        md = an.angular_profile(kx, kx, cos4_map(kx, kx, 0.3), 1.0, 1.3, 8, 0.01 * np.ones((64, 64)))
        th = an.angular_profile(kx, kx, cos4_map(kx, kx, 0.6), 1.0, 1.3, 8)
        c = an.compare_profiles(md, th)
        self.assertAlmostEqual(c["harmonic_ratio"], 0.5, delta=0.02)
        self.assertGreater(c["correlation"], 0.99)
        # same shape and amplitude: chi^2 ~ 0
        c2 = an.compare_profiles(md, md)
        self.assertLess(c2["chi2_per_bin"], 1e-12)
        # axes (theta = 0, 90 deg) above the diagonals for A > 0
        p = np.array(md["profile"])
        self.assertGreater(p[0], p[2])
        self.assertGreater(p[4], p[6])

    def test_fig3_json(self):
        with tempfile.TemporaryDirectory() as d:
            sp, tp = os.path.join(d, "spectrum.h5"), os.path.join(d, "theory.h5")
            write_spectrum(sp, amp=0.3, L=50.0)
            write_theory(tp, amp=0.6, L=100.0, n_modes=64)
            rc, out = run(["fig3", sp, tp, "--out", os.path.join(d, "f3.png")])
            self.assertEqual(rc, 0)
            js = json.load(open(os.path.join(d, "f3.json")))
            self.assertGreater(js["summary"]["n_shells"], 3)
            self.assertEqual(js["summary"]["sign_agrees"], js["summary"]["n_shells"])
            self.assertAlmostEqual(js["summary"]["median_harmonic_ratio"], 0.5, delta=0.05)
            self.assertGreater(js["summary"]["median_correlation"], 0.95)


class Check(unittest.TestCase):
    def make_run(self, d, profile=None, amp=0.3, A_se=0.03):
        for i, s in enumerate((0.5, 1.0)):
            write_snapshot(os.path.join(d, f"snapshot_{i:06d}.h5"), strain=s, profile=profile, seed=i)
        write_spectrum(os.path.join(d, "spectrum.h5"), amp=amp, A_se=A_se)

    def test_linear_profile_passes(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d)
            rc, out = run(["check", d, "--json", os.path.join(d, "c.json")])
            self.assertEqual(rc, 0, out)
            js = json.load(open(os.path.join(d, "c.json")))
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

    def test_theory_checks(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d)
            tp = os.path.join(d, "theory.h5")
            write_theory(tp, amp=0.6)
            rc, out = run(["check", d, "--theory", tp])
            self.assertEqual(rc, 0, out)
            self.assertIn("[PASS] theory E1 quadrupole", out)
            write_theory(tp, amp=-0.6)
            rc, out = run(["check", d, "--theory", tp])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] theory E1 quadrupole", out)
            write_theory(tp, amp=0.6, tau_sign=-1.0)
            rc, out = run(["check", d, "--theory", tp])
            self.assertEqual(rc, 1, out)
            self.assertIn("[FAIL] theory tau", out)


class Figures(unittest.TestCase):
    def test_fig1_fig5_small_and_coarse(self):
        with tempfile.TemporaryDirectory() as d:
            write_snapshot(os.path.join(d, "snapshot_000001.h5"), n=2048, L=50.0, strain=0.5)
            write_snapshot(os.path.join(d, "snapshot_000002.h5"), n=2048, L=50.0, strain=1.0, seed=1)
            rc, out = run(["fig1", d])
            self.assertEqual(rc, 0)
            js = json.load(open(os.path.join(d, "fig1.json")))
            self.assertEqual([p["strain"] for p in js["panels"]], [0.5, 1.0])
            self.assertEqual(js["panels"][0]["drawn"], "all particles")
            rc, out = run(["fig1", d, "--max-arrows", "1024", "--out", os.path.join(d, "c.png")])
            self.assertIn("coarse-grained", json.load(open(os.path.join(d, "c.json")))["panels"][0]["drawn"])
            rc, out = run(["fig5", d])
            self.assertEqual(rc, 0)
            js = json.load(open(os.path.join(d, "fig5.json")))
            for p in js["panels"]:
                self.assertAlmostEqual(p["slope"] / p["rate"], 1.0, delta=0.03)

    def test_fig2_sweep_layout_rows_phi_columns_rate(self):
        with tempfile.TemporaryDirectory() as d:
            pts, vals = [], []
            for phi in (0.80, 0.84):
                for rate in (2.5e-5, 2.5e-3):
                    name = f"p{len(pts)}"
                    os.makedirs(os.path.join(d, name))
                    write_spectrum(os.path.join(d, name, "spectrum.h5"), amp=0.3 if phi > 0.82 else 0.0,
                                   A=None, A_se=0.03)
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
            js = json.load(open(os.path.join(d, "fig2.json")))
            self.assertEqual(js["layout"], [2, 2])
            a = [p for p in js["panels"] if p["panel"] == "a"][0]
            self.assertEqual((a["phi0"], a["rate"]), (0.84, 2.5e-5))
            self.assertEqual(a["label_source"], "sweep index")
            self.assertEqual(a["verdict"]["verdict"], "present")

    def test_fig2_labels_from_attributes(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "spectrum.h5")
            write_spectrum(p, attrs={"phi": 0.7, "rate": 2.5e-4})
            rc, out = run(["fig2", p])
            js = json.load(open(os.path.join(d, "fig2.json")))
            self.assertEqual((js["panels"][0]["phi0"], js["panels"][0]["rate"]), (0.7, 2.5e-4))
            self.assertEqual(js["panels"][0]["label_source"], "attributes")

    def test_fig6(self):
        with tempfile.TemporaryDirectory() as d:
            tp = os.path.join(d, "theory.h5")
            write_theory(tp)
            rc, out = run(["fig6", tp])
            self.assertEqual(rc, 0)
            js = json.load(open(os.path.join(d, "fig6.json")))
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


if __name__ == "__main__":
    unittest.main()
