"""`sheardem-plot check RUNDIR [--theory THEORY.h5]`: the CI check of the figure data.

Checks (thresholds and why: docs/plots.md):
 1. profile: for every snapshot at strain >= min_strain, u_x(y) binned in y is a straight line
    with slope within slope_tol of the deck's shear rate and R^2 >= r2_min;
 2. anisotropy: the run's spectrum.h5 (format_version 2) has /anisotropy_index equal to
    /anisotropy/index_j3 (the grain-weighted j >= 3 index: a self-consistency check, not the
    verdict) and a large band (/anisotropy/bands/large, k d_m < 0.5) with a finite A and se > 0;
    the verdict is the large band's: if |A|/sigma >= nsig (sigma: se and the band's knot-spacing
    systematic in quadrature) its sign must be the paper's (A > 0); unresolved it passes as
    'inconclusive' with A/sigma printed. --require-quadrupole makes anything but 'present' a
    failure, --require-no-quadrupole makes 'present' one (the CI deck's rate, where the paper has
    no quadrupole);
 3. theory (with --theory): E_1 finite at every k != 0; where first order holds (theory.h5
    /validity: max_eps_a < 1) the stage's per-shell cos 4 theta amplitude of E_1
    (`sheardem anisotropy`) positive on every shell with k < k_exceptional (and <= --theory-k-max);
    else that requirement is SKIPPED with the reason printed; tau finite and positive.
"""
import json
import math
import os

import numpy as np

from . import analysis as an
from . import h5io, stage
from .common import band_text, clean, pm


class Report:
    def __init__(self):
        self.items = []

    def add(self, name, ok, msg, **num):
        self.items.append({"check": name, "ok": bool(ok), "message": msg, **num})
        print(f"[{'PASS' if ok else 'FAIL'}] {name}: {msg}", flush=True)

    def skip(self, name, msg, **num):
        """A requirement not applied, with the reason (never a silent pass)."""
        self.items.append({"check": name, "ok": True, "skipped": True, "message": msg, **num})
        print(f"[SKIP] {name}: {msg}", flush=True)

    @property
    def ok(self):
        return all(i["ok"] for i in self.items) and any(not i.get("skipped") for i in self.items)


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


def _j3_consistent(s):
    """/anisotropy_index == /anisotropy/index_j3 (both the grain-weighted j >= 3 index), or both NaN."""
    a, j3 = s.A_j3, s.aniso["index_j3"]
    if not (math.isfinite(a) or math.isfinite(j3)):
        return True
    return math.isfinite(a) and math.isfinite(j3) and abs(j3 - a) <= 1e-9 * max(1.0, abs(a))


def _large_band_problem(s):
    """Why the large band gives no number to judge (None when it does)."""
    b = s.large
    if b["missing"]:
        return s.bands_note
    if b["shells"] == "none":
        return (f"the large band ({an.band_label('large', b)}) holds no shell of this box "
                f"(L = {s.box_length:g} d_m): no headline number")
    if not (math.isfinite(b["A"]) and math.isfinite(b["A_se"]) and b["A_se"] > 0):
        return (f"large band A = {b['A']}, se = {b['A_se']} (need finite, se > 0)"
                + ("; the stage's fit did not converge (/anisotropy@converged = 0)" if not s.aniso["converged"] else ""))
    return None


def _anisotropy_outcome(v, require, nsig):
    """(ok, tail of the message) of the large-band verdict under a requirement (None, 'present',
    'not present'). 'opposite' always fails: resolved with the sign opposite to the paper's."""
    if v["verdict"] == "opposite":
        return False, " — resolved with the sign opposite to the paper's (A > 0)"
    if v["verdict"] == "present":
        if require == "not present":
            return False, (" — --require-no-quadrupole needs anything but 'present' (the paper has no "
                           "quadrupole at this rate): rejected")
        return True, " — the paper's sign"
    if require == "present":
        return False, f" — --require-quadrupole needs 'present' (A/sigma >= {nsig:g}): rejected"
    if require == "not present":
        return True, f" — no quadrupole resolved ({v['verdict']}), as --require-no-quadrupole asks"
    sign = "positive" if v["A"] > 0 else "negative"
    return True, (f" — sign {sign} but not resolved at {nsig:g} sigma; the verdict is reported as a number "
                  "(use --require-quadrupole on a run long/large enough to resolve it)")


def check_anisotropy(rep, spec_path, nsig, a_min, require=None):
    """The anisotropy check on the large band's verdict; require: None, 'present' or 'not present'
    (True: 'present')."""
    require = "present" if require is True else (require or None)
    if not os.path.exists(spec_path):
        rep.add("anisotropy", False, f"{spec_path}: no spectrum file (run with [spectrum] enabled = true)")
        return
    s = h5io.Spectrum(spec_path)
    num = s.anisotropy_summary()
    num.pop("shells")
    num["requirement"] = require
    if not _j3_consistent(s):
        rep.add("anisotropy", False, f"{spec_path}: /anisotropy_index = {s.A_j3!r} but /anisotropy/index_j3 = "
                f"{s.aniso['index_j3']!r}: the file contradicts itself (docs/spectrum.md: both are the j >= 3 index)",
                **num)
        return
    why = _large_band_problem(s)
    if why:
        rep.add("anisotropy", False, f"{spec_path}: {why}", **num)
        return
    v = an.spectrum_verdict(s, nsig, a_min)
    vs = an.band_verdicts(s, nsig, a_min)
    b = s.large
    others = "; ".join(band_text(x) for n, x in vs.items() if n != "large")
    base = (f"{v['label']} (shells {b['shells']}): A = {pm(b['A'], b['A_se'])} (fit se {b['A_se_fit']:.2g}, "
            f"jackknife {b['A_se_jackknife']:.2g}; knot systematic {b['systematic']:.2g}), A/sigma = {v['z']:.2f} "
            f"over {s.n_samples} samples (strain {s.strain_min:g}..{s.strain_max:g}; {s.error_note()}): {v['text']}. "
            f"Other bands: {others}; k_half d_m = {pm(s.k_half, s.k_half_se)}; {h5io.GRAIN_WEIGHTED} (not the "
            f"verdict): {pm(s.A_j3, s.A_j3_se)}")
    num.update({k: v[k] for k in ("A", "se", "sigma", "z", "n_sigma", "a_min", "verdict", "text", "band")})
    num["band_verdicts"] = {n: x["verdict"] for n, x in vs.items()}
    ok, tail = _anisotropy_outcome(v, require, nsig)
    rep.add("anisotropy", ok, base + tail, **num)


def check_theory(rep, theory_path, kmax=None):
    t = h5io.Theory(theory_path)
    K = np.hypot(*np.meshgrid(t.kx, t.ky, indexing="ij"))
    E1 = t.E[1]
    nz = K > 0
    nfin = int(np.isfinite(E1[nz]).sum())
    rep.add("theory E1 finite", nfin == nz.sum(), f"{nfin} of {int(nz.sum())} wave vectors k != 0 finite "
            f"(E1 in [{np.nanmin(E1[nz]):.3g}, {np.nanmax(E1[nz]):.3g}])", finite=nfin, total=int(nz.sum()))
    val = an.theory_validity(t.validity, kmax)
    if not val["usable"]:
        rep.skip("theory E1 quadrupole", f"requirement not applied: {val['reason']}; a first-order E_1 there "
                 "proves nothing about the quadrupole (issue 12)", validity=t.validity, reason=val["reason"])
    else:
        r = stage.anisotropy_of_map(theory_path, "/spectra/E1", "/spectra/kx", "/spectra/ky")
        k, A, se = r["shells"]["k"], r["shells"]["A"], r["shells"]["A_se"]
        use = an.shells_below(k, val["k_limit"])
        nuse = int(use.sum())
        if not r["converged"]:
            rep.add("theory E1 quadrupole", False, f"sheardem anisotropy of {theory_path}:/spectra/E1 did not "
                    "converge", validity=t.validity)
        elif nuse == 0:
            rep.skip("theory E1 quadrupole", f"requirement not applied: no shell of the theory grid below "
                     f"k = {val['k_limit']:.4g} (first shell k d_m = {k.min() if k.size else float('nan'):.4g}); "
                     f"{val['reason']}", validity=t.validity, k_limit=val["k_limit"])
        else:
            pos = A[use] > 0
            bad = k[use][~pos]
            rep.add("theory E1 quadrupole", bool(pos.all()),
                    f"stage cos 4 theta amplitude of E1 (sheardem anisotropy) > 0 on {int(pos.sum())} of {nuse} "
                    f"shells with k d_m < {val['k_limit']:.4g} ({val['reason']}; A from {np.nanmin(A[use]):+.3f} "
                    f"to {np.nanmax(A[use]):+.3f}, first {A[use][0]:+.3f} ± {se[use][0]:.2g})"
                    + (f"; not positive at k d_m = {', '.join(f'{x:.3g}' for x in bad[:5])}" if bad.size else ""),
                    validity=t.validity, k_limit=val["k_limit"], positive=int(pos.sum()), shells=nuse,
                    k=k[use], A=A[use], A_se=se[use], index_j3=r["index_j3"],
                    k_first_nonpositive=float(bad.min()) if bad.size else None)
    tau = t.tau
    ok = bool(np.all(np.isfinite(tau)) and np.all(tau > 0))
    rep.add("theory tau", ok, f"{int((np.isfinite(tau) & (tau > 0)).sum())} of {tau.size} relaxation times finite and "
            f"positive (range {np.nanmin(tau):.3g} .. {np.nanmax(tau):.3g} t_m)",
            tau_min=float(np.nanmin(tau)), tau_max=float(np.nanmax(tau)))


def run_check(rundir, theory=None, spectrum=None, slope_tol=0.05, r2_min=0.95, nbins=16, min_strain=None,
              nsig=3.0, a_min=0.05, require_quadrupole=False, json_out=None, theory_kmax=None,
              require_no_quadrupole=False):
    """Every check of a run directory; exit status 0 / 1. require_quadrupole: the large band must be
    'present'; require_no_quadrupole: it must not be (not both)."""
    if require_quadrupole and require_no_quadrupole:
        raise ValueError("--require-quadrupole and --require-no-quadrupole exclude each other")
    require = "present" if require_quadrupole else ("not present" if require_no_quadrupole else None)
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
        try:
            smin = h5io.Spectrum(spec_path).strain_min
        except h5io.InputError:
            smin = None  # reported by the anisotropy check below
        min_strain = smin if smin is not None and smin >= 0 else 0.0
    try:
        check_profile(rep, rundir, slope_tol, r2_min, nbins, min_strain)
    except h5io.InputError as e:
        rep.add("profile", False, str(e))
    try:
        check_anisotropy(rep, spec_path, nsig, a_min, require)
    except h5io.InputError as e:
        rep.add("anisotropy", False, str(e))
    if theory:
        try:
            check_theory(rep, theory, theory_kmax)
        except h5io.InputError as e:
            rep.add("theory", False, str(e))
    nfail = sum(not i["ok"] for i in rep.items)
    nskip = sum(bool(i.get("skipped")) for i in rep.items)
    print(f"check {rundir}: {len(rep.items) - nfail - nskip} passed, {nfail} failed, {nskip} skipped", flush=True)
    if json_out:
        with open(json_out, "w") as fh:
            json.dump(clean({"rundir": os.path.abspath(rundir), "ok": rep.ok, "checks": rep.items,
                             "thresholds": {"slope_tol": slope_tol, "r2_min": r2_min, "bins": nbins,
                                            "min_strain": min_strain, "n_sigma": nsig, "a_min": a_min,
                                            "verdict_band": "large", "requirement": require}}),
                      fh, indent=1)
    return 0 if rep.ok else 1
