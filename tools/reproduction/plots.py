#!/usr/bin/env python3
"""A(k d_m) of the reproduction points on common axes, from the committed JSON only (issue 24).

    /usr/bin/python3 tools/reproduction/plots.py [--json-dir docs/reproduction] [--out-dir docs/reproduction]

Writes
    fig1_A_of_k.png   the N series (phi0 0.84, 2.5e-5): per-shell A_j(k d_m) with se, one curve per N;
                      does A collapse at fixed k, does A(dk) grow with N?
    fig2_A_of_k.png   the grid: one panel per phi0, one curve per rate
    fig2_N131072_A_of_k.png   the grid at N 131072, with the N 16384 curves dashed
    dt_A_of_k.png     dt 4e-3 against 0.1 at 2.5e-5 (and 0.02 against 0.1 at 2.5e-4), if present
Each figure shades the bands (large < 0.5, meso 0.5-1.5) and marks k_half per curve.
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def load(d, name):
    p = os.path.join(d, name + ".json")
    return json.load(open(p))["points"] if os.path.exists(p) else []


def shade(ax):
    ax.axvspan(0.0, 0.5, color="tab:green", alpha=0.08, lw=0)
    ax.axvspan(0.5, 1.0, color="tab:orange", alpha=0.06, lw=0)
    ax.axhline(0, color="0.5", lw=0.6)
    ax.set_xlabel(r"$k d_\mathrm{m}$")
    ax.set_ylabel(r"$A_j$ ($\cos 4\theta$ amplitude of $E(\mathbf{k})$)")
    ax.set_xscale("log")
    ax.set_xlim(0.02, 1.0)
    ax.text(0.03, 0.02, "large", transform=ax.get_xaxis_transform(), color="tab:green", fontsize=8)
    ax.text(0.52, 0.02, "meso", transform=ax.get_xaxis_transform(), color="tab:orange", fontsize=8)


def curve(ax, p, label, color, fmt="o-", alpha=1.0):
    k, A, se = (np.asarray(p["A_k"][x], float) for x in ("k", "A", "A_se"))
    ax.errorbar(k, A, yerr=se, fmt=fmt, ms=3, lw=1, capsize=1.5, color=color, label=label, alpha=alpha)
    kh = p["k_half"]["k_half"]
    if kh is not None and np.isfinite(kh):
        ax.axvline(kh, color=color, ls=":", lw=1)


def one_axis(curves, title, out):
    """curves: (point, label, colour) on one A(k d_m) axis, written to out."""
    if not curves:
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    shade(ax)
    for p, label, c in curves:
        b = p["bands"]["large"]
        curve(ax, p, f"{label}: large {b['A']:+.2f} ± {b['A_se']:.2f}", c)
    ax.set_ylim(-0.3, 1.8)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    save(fig, out)


def save(fig, out):
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    print(f"wrote {out}")


def fig1(pts, out):
    pts = sorted(pts, key=lambda p: p["N"])
    one_axis([(p, f"N = {p['N']} ({len(p['seeds'])} seed{'s' * (len(p['seeds']) > 1)})", c)
              for p, c in zip(pts, plt.cm.viridis(np.linspace(0, 0.9, max(1, len(pts)))))],
             r"Fig. 1 series by scale: $\phi_0 = 0.84$, $\dot\gamma t_m = 2.5\times10^{-5}$; dotted: $k_{1/2}$", out)


def fig2(pts, out, reference=(), title="Fig. 2 grid by scale: per-shell A_j with se (seed means); dotted: k_half"):
    """reference: points of another N drawn dashed and faded beside the same phi0 and rate."""
    if not pts:
        return
    phis = sorted({p["phi0"] for p in pts}, reverse=True)
    fig, axs = plt.subplots(1, len(phis), figsize=(4.2 * len(phis), 3.8), sharey=True)
    axs = np.atleast_1d(axs)
    for ax, phi in zip(axs, phis):
        shade(ax)
        sel = sorted([p for p in pts if p["phi0"] == phi], key=lambda p: p["rate"])
        for p, c in zip(sel, ("tab:blue", "tab:red", "tab:gray")):
            b = p["bands"]["large"]
            curve(ax, p, rf"$\dot\gamma$ {p['rate']:g}: large {b['A']:+.2f} ± {b['A_se']:.2f} ({b['verdict']})", c)
            for q in reference:
                if q["phi0"] == phi and q["rate"] == p["rate"]:
                    curve(ax, q, f"  N {q['N']}: large {q['bands']['large']['A']:+.2f}", c, fmt="s--", alpha=0.45)
        ax.set_title(rf"$\phi_0 = {phi}$, N = {sel[0]['N']}", fontsize=9)
        ax.legend(fontsize=6.5, loc="upper right")
        ax.set_ylim(-0.4, 1.6)
    fig.suptitle(title, fontsize=9)
    save(fig, out)


def fig_dt(pts, out):
    pts = sorted(pts, key=lambda p: (p["rate"], p["dt"]))
    one_axis([(p, rf"$\dot\gamma$ {p['rate']:g}, dt {p['dt']:g}", c)
              for p, c in zip(pts, ("tab:blue", "tab:red", "tab:green", "tab:purple"))],
             r"time step: $\phi_0 = 0.84$, N = 2048", out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json-dir", default=os.path.join(ROOT, "docs", "reproduction"))
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "docs", "reproduction"))
    a = ap.parse_args()
    fig1(load(a.json_dir, "fig1"), os.path.join(a.out_dir, "fig1_A_of_k.png"))
    fig2(load(a.json_dir, "fig2"), os.path.join(a.out_dir, "fig2_A_of_k.png"))
    fig2(load(a.json_dir, "fig2_N131072"), os.path.join(a.out_dir, "fig2_N131072_A_of_k.png"), load(a.json_dir, "fig2"),
         "Fig. 2 grid at the paper's N = 131072 (solid, dk = 0.018) beside N = 16384 (dashed); dotted: k_half")
    fig_dt(load(a.json_dir, "dt_paper_rate") + load(a.json_dir, "dt_check"), os.path.join(a.out_dir, "dt_A_of_k.png"))


if __name__ == "__main__":
    main()
