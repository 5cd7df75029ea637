"""Command line of sheardem-plot (see docs/plots.md)."""
import argparse
import sys


def _floats(s):
    return [float(x) for x in s.split(",") if x.strip()]


def require_flags(p, yes, no):
    """--require-quadrupole / --require-no-quadrupole (exclusive): requirements on the large band's verdict."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--require-quadrupole", action="store_true", help=yes)
    g.add_argument("--require-no-quadrupole", action="store_true", help=no)


def _requirement(a):
    """'present', 'not present' or None from the two flags."""
    return "present" if a.require_quadrupole else ("not present" if a.require_no_quadrupole else None)


def build_parser():
    ap = argparse.ArgumentParser(
        prog="sheardem-plot",
        description="The paper's figures (PNG + JSON of the numbers shown + a verdict) and the CI check "
                    "of figure data, from sheardem's documented HDF5 outputs.")
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p, default):
        p.add_argument("--out", help=f"output PNG (default: {default} in the first input's directory); "
                                     "the JSON goes beside it with .json")

    p = sub.add_parser("fig1", help="nonaffine velocity arrows of snapshots (Fig. 1: N series; Fig. 4: strain series)")
    p.add_argument("inputs", nargs="+", metavar="RUNDIR|SNAPSHOT")
    p.add_argument("--strains", type=_floats, help="comma-separated strains: the snapshot nearest each, per run "
                   "dir (default: every snapshot of one run dir, or the last of each of several)")
    p.add_argument("--max-arrows", type=int, default=8192,
                   help="above this N the mean nonaffine velocity on sqrt(M) x sqrt(M) cells is drawn (default 8192)")
    common(p, "fig1.png")

    p = sub.add_parser("fig2", help="log10 E(k) maps of spectrum files or of a sweep directory")
    p.add_argument("inputs", nargs="+", metavar="SPECTRUM.h5|SWEEPDIR")
    p.add_argument("--k-max", type=float, help="show |k_x|, |k_y| <= K (units 1/d_m)")
    p.add_argument("--n-sigma", type=float, default=3.0)
    p.add_argument("--a-min", type=float, default=0.05)
    common(p, "fig2.png")

    p = sub.add_parser("fig3", help="MD E(k) beside theory E_1, E_2 - 1, E_3 - 1/2; per-shell cos 4 theta amplitude of both (the stage estimator) and their ratio")
    p.add_argument("spectrum", metavar="SPECTRUM.h5")
    p.add_argument("theory", metavar="THEORY.h5", help="the nominal theory (mu_c from the MD run, omega block on)")
    p.add_argument("--theory-band", nargs="+", default=[], metavar="THEORY.h5",
                   help="the theory band: more theory files (scripts/theory-band: mu_c +- 2 SE, JR / GD, omega block "
                        "on / off); the agreement number gets their spread")
    p.add_argument("--seeds", nargs="+", default=[], metavar="SPECTRUM.h5",
                   help="the seeds' own spectra: the agreement number's MD error includes their scatter")
    common(p, "fig3.png")

    p = sub.add_parser("fig5", help="velocity profile u_x(y) against gammadot y")
    p.add_argument("inputs", nargs="+", metavar="RUNDIR|SNAPSHOT")
    p.add_argument("--strains", type=_floats)
    p.add_argument("--bins", type=int, default=16, help="bins in y (default 16)")
    common(p, "fig5.png")

    p = sub.add_parser("fig6", help="Re lambda_0^(l)(k) and tau^(l)(k) of the theory")
    p.add_argument("theory", metavar="THEORY.h5")
    common(p, "fig6.png")

    p = sub.add_parser("spectrum", help="isotropic E(k), the stage's shell anisotropy and the anisotropy verdict")
    p.add_argument("inputs", nargs="+", metavar="SPECTRUM.h5|RUNDIR")
    p.add_argument("--n-sigma", type=float, default=3.0, help="A/se needed for 'present' (default 3)")
    p.add_argument("--a-min", type=float, default=0.05,
                   help="'absent' when |A| + 2 se < A_MIN (default 0.05)")
    require_flags(p, "exit 1 unless every file's large band (k d_m < 0.5) is 'present' (A > 0 at n-sigma)",
                  "exit 1 if a file's large band is 'present', or has no finite A")
    common(p, "spectrum.png")

    p = sub.add_parser("check", help="CI check of the figure data of a run (exit 1 if a check fails)")
    p.add_argument("rundir", metavar="RUNDIR")
    p.add_argument("--theory", metavar="THEORY.h5")
    p.add_argument("--spectrum", metavar="SPECTRUM.h5", help="default: RUNDIR/<[spectrum] file of the deck>")
    p.add_argument("--slope-tol", type=float, default=0.05, help="allowed |slope/rate - 1| (default 0.05)")
    p.add_argument("--r2-min", type=float, default=0.95, help="smallest R^2 of u_x(y) (default 0.95)")
    p.add_argument("--bins", type=int, default=16)
    p.add_argument("--min-strain", type=float,
                   help="profile only for snapshots at strain >= this (default: the spectrum's strain_min)")
    p.add_argument("--n-sigma", type=float, default=3.0)
    p.add_argument("--a-min", type=float, default=0.05)
    require_flags(p, "fail unless the large band (k d_m < 0.5) is 'present': A > 0 at n-sigma",
                  "fail if the large band is 'present' (the CI deck's rate, where the paper has no quadrupole)")
    p.add_argument("--theory-k-max", type=float,
                   help="require the E_1 quadrupole only on shells with k d_m <= this as well as below "
                        "/validity@k_exceptional (default: k_exceptional alone)")
    p.add_argument("--json", help="write the checks and their numbers here")
    return ap


def main(argv=None):
    from . import checks, fig3, figures, h5io
    a = build_parser().parse_args(argv)
    try:
        if a.cmd == "fig1":
            v, rc = figures.fig1(a.inputs, a.out, a.strains, a.max_arrows)
        elif a.cmd == "fig2":
            v, rc = figures.fig2(a.inputs, a.out, a.n_sigma, a.a_min, a.k_max)
        elif a.cmd == "fig3":
            v, rc = fig3.fig3(a.spectrum, a.theory, a.out, a.theory_band, a.seeds)
        elif a.cmd == "fig5":
            v, rc = figures.fig5(a.inputs, a.out, a.strains, a.bins)
        elif a.cmd == "fig6":
            v, rc = figures.fig6(a.theory, a.out)
        elif a.cmd == "spectrum":
            v, rc = figures.spectrum_fig(a.inputs, a.out, a.n_sigma, a.a_min, _requirement(a))
        elif a.cmd == "check":
            return checks.run_check(a.rundir, a.theory, a.spectrum, a.slope_tol, a.r2_min, a.bins,
                                    a.min_strain, a.n_sigma, a.a_min, a.require_quadrupole, a.json,
                                    a.theory_k_max, require_no_quadrupole=a.require_no_quadrupole)
    except (h5io.InputError, OSError) as e:
        print(f"sheardem-plot {a.cmd}: {e}", file=sys.stderr)
        return 2
    print(v)
    return rc
