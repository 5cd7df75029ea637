"""Fig. 3: the MD spectrum E(k) beside the theory's E_1, E_2 - 1, E_3 - 1/2, and their agreement
over angle (the stage's per-shell cos 4 theta amplitude A_j of both; docs/plots.md). `fig3` reads
the inputs and the agreement numbers (`_fig3_inputs`), draws panels (a)-(i), one helper each, and
writes the PNG, its JSON and the verdict paragraph."""
import os
from types import SimpleNamespace

import numpy as np
from matplotlib.gridspec import GridSpec

from . import analysis as an
from . import h5io, stage
from .common import KD, KXD, KYD, band_text, out_paths, plt, pm, save
from .figures import _deck_label, _grain_weighted_text, _verdict_names

CONSTRUCTIONS = ("paper E1", "exact E1", "fluctuation E")


def _unavailable(M, name):
    """Why a theory map has no anisotropy (non-finite values at k != 0), or None."""
    bad = int((~np.isfinite(M)).sum()) - 1  # k = 0 is NaN by layout
    if bad > 0:
        why = ("no steady covariance there (a growing mode: L0 + eps L1 without the omega block)"
               if name == "fluctuation E" else "non-finite values")
        return f"{name}: {bad} k points without a value, {why}"
    return None


def _theory_anisotropies(t, theory_path):
    """The stage's per-shell A of each theory construction in the file (sheardem anisotropy);
    {"unavailable": why} for a map with non-finite values at k != 0 (the stage refuses those)."""
    out = {"paper E1": stage.anisotropy_of_map(theory_path, "/spectra/E1", "/spectra/kx", "/spectra/ky")}
    if t.exact_E:
        why = _unavailable(t.exact_E1, "exact E1")
        out["exact E1"] = {"unavailable": why} if why else (
            stage.anisotropy_of_map(theory_path, t.exact_E1_map, "/spectra/kx", "/spectra/ky")
            if t.exact_E1_map else stage.anisotropy_of_array(t.kx, t.ky, t.exact_E1))
    if t.fluctuation_E:
        why = _unavailable(t.fluctuation_map, "fluctuation E")
        out["fluctuation E"] = {"unavailable": why} if why else stage.anisotropy_of_map(
            theory_path, "/fluctuation/E", "/spectra/kx", "/spectra/ky")
    return out


def _valid_limit(name, val, km_th):
    """Paper E1: below k_exceptional where first order holds; the consistent constructions: all k."""
    valid = val["k_limit"] if (val["usable"] and name == "paper E1") else (km_th if name != "paper E1" else None)
    return valid


def _member_label(t, path):
    return {"file": os.path.abspath(path), "closure": t.kinetic, "mu_c": t.mu_c, "mu_c_shift_se": t.mu_c_shift_se,
            "mu_c_source": t.closure.get("mu_c_source"), "mu_c_se": t.closure.get("mu_c_se"),
            "omega_block": t.omega_block}


def _agreements(t, path, md_list, km_th=None):
    """For one theory file: per construction, the stage's shell A and agreement() against each
    MD spectrum in md_list (the main one first)."""
    km = km_th if km_th is not None else float(min(-t.kx.min(), t.kx.max()))
    val = an.theory_validity(t.validity)
    th = _theory_anisotropies(t, path)
    res = {}
    for name, r in th.items():
        if "unavailable" in r:
            res[name] = {"unavailable": r["unavailable"]}
            continue
        valid = _valid_limit(name, val, km)
        ags = []
        for s in md_list:
            a = s.aniso
            rows = an.compare_shells(a["k"], a["A"], a["A_se"], r["shells"]["k"], r["shells"]["A"], km, valid, a["shell"])
            ags.append((rows, an.agreement(rows)))
        res[name] = {"th": r, "valid_limit": valid, "md": ags,
                     "validity": val["reason"] if name == "paper E1" else "consistent construction (issue 12)"}
    return res, val


def agreement_table(nominal_t, nominal_res, members, main_is_mean=True):
    """Per construction and closure: combine_agreement of the nominal (the main file for its
    closure; for another closure the band member with shift 0 and the omega block on) with the
    seed spectra and that closure's band members. members: [(Theory, res)]. Also one entry per
    construction over all members ("all closures")."""
    closures = [nominal_t.kinetic] + sorted({m.kinetic for m, _ in members} - {nominal_t.kinetic})
    table = []
    for name in CONSTRUCTIONS:
        if name not in nominal_res or "unavailable" in nominal_res[name]:
            continue
        for cl in closures + ["all closures"]:
            ofcl = [(m, r) for m, r in members if (cl == "all closures" or m.kinetic == cl) and name in r]
            mine = [(m, r) for m, r in ofcl if "unavailable" not in r[name]]
            lost = [dict(_member_label(m, m.path), unavailable=r[name]["unavailable"]) for m, r in ofcl
                    if "unavailable" in r[name]]
            if cl == nominal_t.kinetic or cl == "all closures":
                nom_t, nom = nominal_t, nominal_res[name]
            else:
                cand = [(m, r) for m, r in mine if m.mu_c_shift_se == 0 and m.omega_block]
                if not cand:
                    continue
                nom_t, nom = cand[0][0], cand[0][1][name]
            seeds = [ag for _, ag in nom["md"][1:]]
            band = [r[name]["md"][0][1] for _, r in mine]
            c = an.combine_agreement(nom["md"][0][1], seeds, band, main_is_mean)
            c.update({"construction": name, "closure": cl, "nominal": _member_label(nom_t, nom_t.path),
                      "validity": nom["validity"],
                      "members": [dict(_member_label(m, m.path), **{k: r[name]["md"][0][1][k] for k in
                                  ("measure", "ratio", "ratio_se", "difference", "difference_se", "n_valid_shells")})
                                  for m, r in mine],
                      "members_unavailable": lost})
            c["n_band_members_unavailable"] = len(lost)
            table.append(c)
    return table


def _agreement_text(c):
    """'R = 0.8 ± 0.1 (MD), band [0.6, 1.1]' or the difference, for one table entry."""
    if c["measure"] is None:
        return f"no agreement number: {c['note']} ({c['validity']})"
    key = "R" if c["measure"] == "ratio" else "D"
    lab = "R = A_MD/A_th" if key == "R" else "D = A_MD - A_th"
    s = f"{lab} = {pm(c[key], c[key + '_se_md'])} (MD)"
    if c[key + "_band"] and c["n_band_members"]:
        b = c[key + "_band"]
        s += f", band [{b[0]:.3g}, {b[1]:.3g}] over {c['n_band_members']}"
        if c[key + "_band_members_missing"]:
            s += f" ({c[key + '_band_members_missing']} without one)"
    if c.get("n_band_members_unavailable"):
        s += f"; {c['n_band_members_unavailable']} members without this map"
    if key == "D":
        s += f"; |A_th| < {an.A_FLOOR:g}: no ratio"
    return s


def _mu_c_text(t):
    if t.mu_c is None:
        return "nominal mu_c: not in the file (option A, or an older theory file)"
    if t.closure.get("mu_c_source") in (None, "deck"):
        return f"nominal mu_c = {t.mu_c:.4g} (a deck value, not from the MD run)"
    return (f"nominal mu_c = {t.mu_c:.4g} = steady sigma_xy/p of the MD run "
            f"(SE {t.closure.get('mu_c_se', float('nan')):.2g}, shift {t.mu_c_shift_se:+g} SE)")


SHORT = {"jenkins_richman": "JR", "garzo_dufty": "GD", "all closures": "JR+GD", None: "?"}


def _agreement_line(c):
    """One compact line of panel (i)."""
    head = f"{c['construction']:<13s} {SHORT.get(c['closure'], c['closure']):<5s} "
    if c["measure"] is None:
        return head + "no number: " + (c["note"] or "") + (" (paper E1 invalid here)" if c["construction"] == "paper E1" else "")
    key = "R" if c["measure"] == "ratio" else "D"
    s = head + f"{key} = {pm(c[key], c[key + '_se_md'])}"
    if c[key + "_band"] and c["n_band_members"]:
        b = c[key + "_band"]
        s += f"  band [{b[0]:.3g}, {b[1]:.3g}] ({c['n_band_members']})"
        if _finite_num(c[key + "_error_total"]):
            s += f"  total ± {c[key + '_error_total']:.2g}"
    if c.get("n_band_members_unavailable"):
        s += f"  {c['n_band_members_unavailable']} w/o map"
    return s


def _finite_num(x):
    return x is not None and np.isfinite(x)


# the marker style of each theory construction in panels (g) and (h)
STYLES = {"paper E1": ("C3", "s-"), "exact E1": ("C2", "^-"), "fluctuation E": ("C4", "d-")}


def _fig3_inputs(spec_path, theory_path, band_paths, seed_paths):
    """The spectra, the theory, the k range both cover and the agreement numbers of the figure."""
    s = h5io.label_spectrum(h5io.Spectrum(spec_path))
    seeds = [h5io.label_spectrum(h5io.Spectrum(p)) for p in seed_paths]
    t = h5io.Theory(theory_path)
    km_md = float(min(-s.kx.min(), s.kx.max()))
    km_th = float(min(-t.kx.min(), t.kx.max()))
    res, val = _agreements(t, theory_path, [s] + seeds)
    res_ok = {n: r for n, r in res.items() if "unavailable" not in r}
    comps = {n: {"shells": r["md"][0][0], "summary": r["md"][0][1], "theory_grain_weighted_index_j3": r["th"]["index_j3"],
                 "theory_bands": r["th"]["bands"],
                 "theory_converged": r["th"]["converged"], "validity": r["validity"]} for n, r in res_ok.items()}
    members = []
    for p in band_paths:
        bt = h5io.Theory(p)
        members.append((bt, _agreements(bt, p, [s] + seeds)[0]))
    return SimpleNamespace(
        s=s, seeds=seeds, t=t, km_md=km_md, km_th=km_th, km=min(km_md, km_th), val=val,
        unavailable={n: r["unavailable"] for n, r in res.items() if "unavailable" in r},
        th={n: r["th"] for n, r in res_ok.items()}, comps=comps, members=members,
        table=agreement_table(t, res, members, main_is_mean=bool(s.n_seeds)),
        md_v=an.spectrum_verdict(s),  # the MD headline: the large band
        kex=t.validity.get("k_exceptional") if t.validity else None)


def _panel_md_map(fig, gs, d):
    """(a) MD log10 E: the bins themselves (pcolormesh) with contour lines over them."""
    s, km = d.s, d.km
    ax = fig.add_subplot(gs[0, 0])
    K = np.hypot(*np.meshgrid(s.kx, s.ky, indexing="ij"))
    with np.errstate(divide="ignore"):
        lg = np.log10(s.E)
    lg[K == 0] = np.nan
    sel_x = np.abs(s.kx) <= km + 1e-12
    sel_y = np.abs(s.ky) <= km + 1e-12
    sub = lg[np.ix_(sel_x, sel_y)].T
    fin = sub[np.isfinite(sub)]
    pc = ax.pcolormesh(s.kx[sel_x], s.ky[sel_y], sub, cmap="viridis", shading="nearest",
                       vmin=np.percentile(fin, 1), vmax=np.percentile(fin, 99.5))
    ax.contour(s.kx[sel_x], s.ky[sel_y], np.nan_to_num(sub, nan=np.nanmax(sub)), levels=6, colors="k",
               linewidths=0.4, alpha=0.5)
    fig.colorbar(pc, ax=ax, shrink=0.8, pad=0.03)
    ax.set_title("(a) MD " + r"$\log_{10} E(\mathbf{k})$" + rf", $N = {s.n_particles}$" + "\n"
                 + _deck_label(s.phi, s.rate) + (f", {s.n_seeds} seeds" if s.n_seeds else ""), fontsize=9)
    return ax


def _log10(M):
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log10(M)


def _theory_maps(d):
    """Panels (b)-(f): (grid cell, map, title, colour map, JSON key) of each theory map in the file."""
    t, kex = d.t, d.kex
    maps = [((0, 1), _log10(t.E[1]), r"(b) paper $\log_{10} E_1$ (first order, App. C-D)"
             + ("" if not kex else rf"; valid $k < k^* = {kex:.3g}$" if d.val["usable"] else "; first order invalid here"),
             "magma", "E1")]
    if t.exact_E:
        maps.append(((0, 2), _log10(t.exact_E1), r"(c) exact $\log_{10} E_1$: eigenvectors of "
                     + (r"$L(\mathbf{k})$" if t.omega_block else r"$L_0 + \epsilon L_1$"), "magma", "exact E1"))
    if t.fluctuation_E:
        eq = t.E_equipartition or 1.0
        maps.append(((0, 3), t.fluctuation_map / eq - 1.0, r"(d) fluctuation $E / (L^2\theta_0) - 1$"
                     + "\n(linear fluctuating hydrodynamics)", "RdBu_r", "fluctuation E"))
    maps += [((1, 0), t.E[2] - 1.0, r"(e) paper $E_2(\mathbf{k}) - 1$", "RdBu_r", "E2"),
             ((1, 1), t.E[3] - 0.5, r"(f) paper $E_3(\mathbf{k}) - 1/2$", "RdBu_r", "E3")]
    return maps


def _panels_theory_maps(fig, gs, d):
    """(b)-(f) as filled contours on the k range both cover; their axes and each map's range (JSON)."""
    t, km = d.t, d.km
    tsx = np.abs(t.kx) <= km + 1e-12
    tsy = np.abs(t.ky) <= km + 1e-12
    th_stats = {}
    axes = []
    for (r_, c_), M, ttl, cmap, key in _theory_maps(d):
        ax2 = fig.add_subplot(gs[r_, c_])
        axes.append(ax2)
        Z = M[np.ix_(tsx, tsy)].T
        fin = Z[np.isfinite(Z)]
        if cmap == "RdBu_r":
            # symmetric range from the 98th percentile of |Z|: the k -> 0 peak would flatten the rest
            v = float(np.percentile(np.abs(fin), 98)) if fin.size else 1.0
            v = v if v > 0 else 1.0
            lev = np.linspace(-v, v, 15)
        else:
            lev = np.linspace(np.percentile(fin, 0.5), np.percentile(fin, 99.5), 15) if fin.size else np.linspace(0, 1, 15)
        cs2 = ax2.contourf(t.kx[tsx], t.ky[tsy], np.clip(Z, lev[0], lev[-1]), levels=lev, cmap=cmap, extend="both")
        fig.colorbar(cs2, ax=ax2, shrink=0.8, pad=0.03, format="%.2g")
        ax2.set_title(ttl + ("\n" + _deck_label(t.phi0, t.eps) if "\n" not in ttl else ""), fontsize=8.5)
        th_stats[key] = {"min": float(np.nanmin(M)), "max": float(np.nanmax(M)),
                         "finite_fraction_k_ne_0": float(np.isfinite(M).sum() / (M.size - 1))}
    return axes, th_stats


def _panel_shell_amplitudes(fig, gs, d):
    """(g) the stage's per-shell A_j of the MD and of each theory construction."""
    s, kex = d.s, d.kex
    ax3 = fig.add_subplot(gs[1, 2:4])
    ax3.errorbar(s.aniso["k"], s.aniso["A"], yerr=s.aniso["A_se"], fmt="o", ms=4, color="C0", capsize=2,
                 label=rf"MD $A_j$ ({band_text(d.md_v)})")
    for name, r in d.th.items():
        c, fmt_ = STYLES[name]
        ok = np.isfinite(r["shells"]["A"])
        ax3.plot(r["shells"]["k"][ok], r["shells"]["A"][ok], fmt_, color=c, ms=3, lw=1, label=f"theory {name}")
    ax3.axhspan(-an.A_FLOOR, an.A_FLOOR, color="0.85", lw=0, zorder=0,
                label=rf"$|A| < {an.A_FLOOR:g}$: no ratio to such a theory")
    if kex:
        ax3.axvline(kex, color="k", ls=":", lw=0.8)
        ax3.text(kex, 1.01, r"$k^*$", transform=ax3.get_xaxis_transform(), ha="center", fontsize=8)
    ax3.axhline(0, color="k", lw=0.5)
    ax3.set_xscale("log")
    ax3.set_xlim(right=d.km)
    ax3.set_yscale("symlog", linthresh=0.1)
    ax3.set_xlabel(KD)
    ax3.set_ylabel(r"$A_j$ (spectrum stage)")
    ax3.yaxis.set_label_position("right")  # the left side is (f)'s colour bar
    ax3.yaxis.tick_right()
    ax3.set_title(r"(g) $\cos 4\theta$ amplitude per shell: MD and theory, one estimator", fontsize=9)
    ax3.legend(loc="best", fontsize=7)


def _panel_ratios(fig, gs, d):
    """(h) per-shell ratio where the theory is not ~0, with the band of R over the members."""
    ax4 = fig.add_subplot(gs[2, 0:2])
    nominal_rows = {c["construction"]: c for c in d.table if c["closure"] == d.t.kinetic}
    for name, cmp_ in d.comps.items():
        c, fmt_ = STYLES[name]
        rows = [r for r in cmp_["shells"] if r["ratio"] is not None]
        if not rows:
            continue
        kk = np.array([r["k"] for r in rows])
        rr = np.array([r["ratio"] for r in rows])
        ee = np.array([r["ratio_se"] for r in rows])
        vv = np.array([r["theory_valid"] for r in rows])
        tab = nominal_rows.get(name, {})
        if vv.any():
            ax4.errorbar(kk[vv], rr[vv], yerr=ee[vv], fmt=fmt_[0], ms=4, color=c, capsize=2,
                         label=f"MD / {name}: " + (_agreement_text(tab) if tab else ""))
            if tab.get("R_band") and tab["measure"] == "ratio":
                ax4.fill_between([kk[vv].min(), kk[vv].max()], *tab["R_band"], color=c, alpha=0.15, lw=0)
        if (~vv).any():
            ax4.plot(kk[~vv], rr[~vv], fmt_[0], ms=4, mfc="none", color=c, alpha=0.5,
                     label=f"MD / {name}, theory not valid there")
    ax4.axhline(1, color="k", lw=0.5)
    ax4.axhline(0, color="k", lw=0.5, ls=":")
    ax4.set_xscale("log")
    ax4.set_yscale("symlog", linthresh=1.0)
    ax4.set_xlabel(KD)
    ax4.set_ylabel(r"$A_j^\mathrm{MD} / A_j^\mathrm{theory}$")
    ax4.set_title(rf"(h) ratio per shell where $|A_\mathrm{{th}}| \geq {an.A_FLOOR:g}$ (MD errors); "
                  "shaded: R over the theory band", fontsize=9)
    if ax4.get_legend_handles_labels()[0]:
        ax4.legend(loc="best", fontsize=6.5)
    else:
        ax4.text(0.5, 0.5, "no shell with a theory amplitude to divide by", transform=ax4.transAxes, ha="center")


def _shown_agreements(d):
    """The table's entries the figure and the verdict quote ("all closures" only with a band)."""
    return [c for c in d.table if not (c["closure"] == "all closures" and not d.members)]


def _panel_agreement_numbers(fig, gs, d):
    """(i) the agreement numbers: per construction and closure."""
    ax5 = fig.add_subplot(gs[2, 2:4])
    ax5.axis("off")
    lines = ["(i) agreement number: R = A_MD / A_th (least squares over the valid shells), or",
             f"    D = A_MD - A_th where |A_th| < {an.A_FLOOR:g}; ± MD error, band over the theory files",
             f"MD errors: {d.s.error_note()}" + (f"; scatter of {len(d.seeds)} seed spectra" if d.seeds else ""),
             f"theory band: {len(d.members)} files (mu_c +- 2 SE, JR / GD, omega block on / off)" if d.members
             else "theory band: none given (--theory-band)",
             _mu_c_text(d.t), ""]
    lines += [_agreement_line(c) for c in _shown_agreements(d)]
    lines += [f"{n}: no number ({why})" for n, why in d.unavailable.items()]
    ax5.text(-0.05, 1.05, "\n".join(lines), transform=ax5.transAxes, va="top", ha="left", fontsize=7,
             family="monospace")


def _fig3_summary(d):
    """paper E1's shells inside the theory's k range and how many the MD resolves, for the JSON."""
    paper = d.comps["paper E1"]
    rows = paper["shells"]
    resolved = [r for r in rows if r["md_resolved_2se"]]
    return rows, {"n_shells": len(rows), "n_md_resolved_2se": len(resolved),
                  "sign_agrees_resolved": int(sum(r["sign_agrees"] for r in resolved)),
                  "theory_usable": d.val["usable"], "theory_validity": d.val["reason"], **paper["summary"]}


def _fig3_verdict(d, summ, png):
    s, md_v = d.s, d.md_v
    parts = [f"Fig. 3: MD {band_text(md_v)} (shells {md_v['shells']}, knot systematic {md_v['systematic']:.2g}; "
             f"{s.error_note()}; {_grain_weighted_text(s)}); "
             f"{summ['n_shells']} MD shells inside the theory's k d_m <= {d.km_th:.3g}, "
             f"{summ['n_md_resolved_2se']} resolved at 2 se; "
             f"the sign of paper E_1's cos 4 theta amplitude (same stage estimator) agrees on "
             f"{summ['sign_agrees_resolved']} of the resolved ones."]
    parts += [f"Agreement, {c['construction']} ({c['closure']}): {_agreement_text(c)}." for c in _shown_agreements(d)]
    parts += [f"Agreement, {n}: no number ({why})." for n, why in d.unavailable.items()]
    return " ".join(parts) + f" Wrote {png}."


def _fig3_json(d, spec_path, theory_path, band_paths, seed_paths, th_stats, rows, summ):
    s, t = d.s, d.t
    return {"figure": "fig3", "spectrum": os.path.abspath(spec_path),
            "theory": os.path.abspath(theory_path), "theory_band": [os.path.abspath(p) for p in band_paths],
            "seed_spectra": [os.path.abspath(p) for p in seed_paths],
            "k_range": d.km, "md_k_max": d.km_md,
            "theory_k_max": d.km_th, "md_box_length": s.box_length, "theory_box_length": t.box_length,
            "md": {k: v for k, v in s.anisotropy_summary().items()},
            "md_headline": d.md_v, "md_band_verdicts": _verdict_names(an.band_verdicts(s)),
            "md_grain_weighted_index_j3": {"A": s.A_j3, "A_se": s.A_j3_se, "label": h5io.GRAIN_WEIGHTED},
            "theory_validity_attributes": t.validity, "theory_maps": th_stats,
            "theory_anisotropy": {n: {"k": r["shells"]["k"], "A": r["shells"]["A"], "A_se": r["shells"]["A_se"],
                                      "bands": r["bands"], "k_half": r["k_half"],
                                      "k_half_systematic": r["k_half_systematic"],
                                      "grain_weighted_index_j3": r["index_j3"], "converged": r["converged"]}
                                  for n, r in d.th.items()},
            "a_floor": an.A_FLOOR, "agreement": d.table, "theory_maps_unavailable": d.unavailable,
            "comparisons": d.comps, "shells": rows, "summary": summ}


def fig3(spec_path, theory_path, out=None, band_paths=(), seed_paths=()):
    d = _fig3_inputs(spec_path, theory_path, band_paths, seed_paths)
    fig = plt.figure(figsize=(15, 11.5))
    gs = GridSpec(3, 4, figure=fig, height_ratios=[1.0, 1.0, 0.9], hspace=0.42, wspace=0.5)
    ax = _panel_md_map(fig, gs, d)
    theory_axes, th_stats = _panels_theory_maps(fig, gs, d)
    for ax_ in [ax] + theory_axes:
        ax_.set_xlim(-d.km, d.km)
        ax_.set_ylim(-d.km, d.km)
        ax_.set_aspect("equal")
        ax_.set_xlabel(KXD)
    ax.set_ylabel(KYD)
    _panel_shell_amplitudes(fig, gs, d)
    _panel_ratios(fig, gs, d)
    _panel_agreement_numbers(fig, gs, d)
    png, _ = out_paths(out, spec_path, "fig3.png")
    rows, summ = _fig3_summary(d)
    verdict = _fig3_verdict(d, summ, png)
    save(fig, png, _fig3_json(d, spec_path, theory_path, band_paths, seed_paths, th_stats, rows, summ), verdict)
    return verdict, 0
