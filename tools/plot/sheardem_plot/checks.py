"""`sheardem-plot check RUNDIR [--theory THEORY.h5]`: the CI check of the figure data.

Checks (thresholds and why: docs/plots.md):
 1. profile: for every snapshot at strain >= min_strain, u_x(y) binned in y is a straight line
    with slope within slope_tol of the deck's shear rate and R^2 >= r2_min;
 2. anisotropy: the run's spectrum.h5 has a finite anisotropy_index and a finite, positive se;
    if |A|/se >= nsig its sign must be the paper's (A > 0); if it is not resolved the check
    passes with the verdict 'inconclusive' and A/se printed (--require-quadrupole makes that a
    failure);
 3. theory (with --theory): E_1 finite at every k != 0, the least-squares cos 4 theta anisotropy
    of E_1 positive on every full shell (or those with k <= --theory-k-max), tau finite and positive.
"""
import json
import math
import os

import numpy as np

from . import analysis as an
from . import h5io
from .common import clean, pm


class Report:
    def __init__(self):
        self.items = []

    def add(self, name, ok, msg, **num):
        self.items.append({"check": name, "ok": bool(ok), "message": msg, **num})
        print(f"[{'PASS' if ok else 'FAIL'}] {name}: {msg}", flush=True)

    @property
    def ok(self):
        return all(i["ok"] for i in self.items) and bool(self.items)


def check_profile(rep, rundir, slope_tol, r2_min, nbins, min_strain):
    files = h5io.snapshot_files(rundir)
    snaps = sorted((h5io.Snapshot(p) for p in files), key=lambda s: s.strain)
    if min_strain is None:
        min_strain = 0.0
    use = [s for s in snaps if s.strain >= min_strain - 1e-12]
    if not use:
        rep.add("profile", False, f"no snapshot at strain >= {min_strain:g} in {rundir} "
                f"(strains: {', '.join(f'{s.strain:.3g}' for s in snaps)})")
        return
    for s in use:
        if s.rate is None or not s.rate:
            rep.add("profile", False, f"{os.path.basename(s.path)}: deck attribute has no nonzero [shear] rate")
            continue
        L = s.box_length
        p = an.velocity_profile(np.mod(s.position[:, 1], L), s.velocity[:, 0], s.rate, L, nbins)
        dev = p["slope_rel_dev"]
        ok = abs(dev) <= slope_tol and p["r2"] >= r2_min
        rep.add("profile", ok,
                f"{os.path.basename(s.path)} (strain {s.strain:.3f}, N = {s.n}): fitted slope / rate = "
                f"{p['slope'] / s.rate:.4f} +- {p['slope_se'] / s.rate:.4f} (|dev| {abs(dev) * 100:.2f} % "
                f"{'<=' if abs(dev) <= slope_tol else '>'} {slope_tol * 100:g} %), R^2 = {p['r2']:.4f} "
                f"({'>=' if p['r2'] >= r2_min else '<'} {r2_min:g}), {nbins} bins",
                strain=s.strain, slope=p["slope"], slope_se=p["slope_se"], rate=s.rate, r2=p["r2"],
                slope_rel_dev=dev)


def check_anisotropy(rep, spec_path, nsig, a_min, require):
    if not os.path.exists(spec_path):
        rep.add("anisotropy", False, f"{spec_path}: no spectrum file (run with [spectrum] enabled = true)")
        return
    s = h5io.Spectrum(spec_path)
    finite = math.isfinite(s.A) and math.isfinite(s.A_se) and s.A_se > 0
    if not finite:
        rep.add("anisotropy", False, f"{spec_path}: anisotropy_index = {s.A}, se = {s.A_se} (need finite, se > 0)",
                A=s.A, se=s.A_se)
        return
    v = an.anisotropy_verdict(s.A, s.A_se, nsig, a_min)
    base = (f"A = {pm(s.A, s.A_se)}, A/se = {v['z']:.2f} over {s.n_samples} samples "
            f"(strain {s.strain_min:g}..{s.strain_max:g}): {v['text']}")
    if v["verdict"] == "present":
        rep.add("anisotropy", True, base + " — the paper's sign", **v)
    elif v["verdict"] == "opposite":
        rep.add("anisotropy", False, base + " — resolved with the sign opposite to the paper's (A > 0)", **v)
    elif require:
        rep.add("anisotropy", False, base + f" — --require-quadrupole needs A/se >= {nsig:g}", **v)
    else:
        sign = "positive" if s.A > 0 else "negative"
        rep.add("anisotropy", True, base + f" — sign {sign} but not resolved at {nsig:g} sigma; the verdict is "
                "reported as a number (use --require-quadrupole on a run long/large enough to resolve it)", **v)


def check_theory(rep, theory_path, kmax=None):
    t = h5io.Theory(theory_path)
    K = np.hypot(*np.meshgrid(t.kx, t.ky, indexing="ij"))
    E1 = t.E[1]
    nz = K > 0
    nfin = int(np.isfinite(E1[nz]).sum())
    rep.add("theory E1 finite", nfin == nz.sum(), f"{nfin} of {int(nz.sum())} wave vectors k != 0 finite "
            f"(E1 in [{np.nanmin(E1[nz]):.3g}, {np.nanmax(E1[nz]):.3g}])", finite=nfin, total=int(nz.sum()))
    sh = an.map_shells(t.kx, t.ky, E1)
    k = np.array(sh["k"])
    A = np.array(sh["anisotropy"])
    use = k <= kmax + 1e-12 if kmax else np.ones_like(k, dtype=bool)
    npos = int((A[use] > 0).sum())
    neg = k[use & ~(A > 0)]
    where = f"; not positive from k d_m = {neg.min():.3g} (shell {int(np.argmax(use & ~(A > 0))) + 1})" if neg.size else ""
    rep.add("theory E1 quadrupole", npos == int(use.sum()) and use.any(),
            f"least-squares cos 4 theta anisotropy of E1 > 0 on {npos} of {int(use.sum())} full shells"
            + (f" with k d_m <= {kmax:g}" if kmax else "") + f" (first shell {A[0]:+.3f}, min {np.nanmin(A[use]):+.3f}, "
            f"max {np.nanmax(A[use]):+.3f}; E1-weighted index {sh['index']:+.3f}){where}",
            positive=npos, shells=int(use.sum()), A_first=float(A[0]), A_min=float(np.nanmin(A[use])),
            A_index=sh["index"], k_first_nonpositive=float(neg.min()) if neg.size else None)
    tau = t.tau
    ok = bool(np.all(np.isfinite(tau)) and np.all(tau > 0))
    rep.add("theory tau", ok, f"{int((np.isfinite(tau) & (tau > 0)).sum())} of {tau.size} relaxation times finite and "
            f"positive (range {np.nanmin(tau):.3g} .. {np.nanmax(tau):.3g} t_m)",
            tau_min=float(np.nanmin(tau)), tau_max=float(np.nanmax(tau)))


def run_check(rundir, theory=None, spectrum=None, slope_tol=0.05, r2_min=0.95, nbins=16, min_strain=None,
              nsig=3.0, a_min=0.05, require_quadrupole=False, json_out=None, theory_kmax=None):
    rep = Report()
    spec_path = spectrum
    if spec_path is None:
        # the run's in-situ spectrum: [spectrum] file of its resolved deck (default spectrum.h5)
        name = "spectrum.h5"
        try:
            snap = h5io.Snapshot(h5io.snapshot_files(rundir)[0])
            name = h5io.deck_value(snap.deck, "spectrum", "file", name) or name
        except h5io.InputError:
            pass
        spec_path = os.path.join(rundir, name)
    if min_strain is None and os.path.exists(spec_path):
        # by default the profile is checked on the snapshots inside the spectrum's strain window
        smin = h5io.Spectrum(spec_path).strain_min
        min_strain = smin if smin is not None and smin >= 0 else 0.0
    try:
        check_profile(rep, rundir, slope_tol, r2_min, nbins, min_strain)
    except h5io.InputError as e:
        rep.add("profile", False, str(e))
    try:
        check_anisotropy(rep, spec_path, nsig, a_min, require_quadrupole)
    except h5io.InputError as e:
        rep.add("anisotropy", False, str(e))
    if theory:
        try:
            check_theory(rep, theory, theory_kmax)
        except h5io.InputError as e:
            rep.add("theory", False, str(e))
    nfail = sum(not i["ok"] for i in rep.items)
    print(f"check {rundir}: {len(rep.items) - nfail} passed, {nfail} failed", flush=True)
    if json_out:
        with open(json_out, "w") as fh:
            json.dump(clean({"rundir": os.path.abspath(rundir), "ok": rep.ok, "checks": rep.items,
                             "thresholds": {"slope_tol": slope_tol, "r2_min": r2_min, "bins": nbins,
                                            "min_strain": min_strain, "n_sigma": nsig, "a_min": a_min}}),
                      fh, indent=1)
    return 0 if rep.ok else 1
