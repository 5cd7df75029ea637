"""The figures (Fig. 3 in fig3.py). Each function writes one PNG and its JSON and returns the verdict
paragraph."""
import math
import os

import numpy as np
from matplotlib import colors, patches
from matplotlib.gridspec import GridSpec

from . import analysis as an
from . import h5io
from .common import KD, KXD, KYD, band_text, out_paths, plt, pm, save, sci_tex

GAMMADOT = r"\dot\gamma t_\mathrm{m}"


def _deck_label(phi, rate):
    parts = []
    if phi is not None:
        parts.append(rf"$\phi_0 = {phi:g}$")
    if rate is not None:
        parts.append(rf"${GAMMADOT} = {sci_tex(rate)}$")
    return ", ".join(parts) if parts else "(phi0, rate unknown)"


# =============================================================================================
# Fig. 1 / Fig. 4: nonaffine velocity arrows

def coarse_grain(pos, du, L, G):
    """Mean nonaffine velocity on a G x G grid of square cells (cell centres, mean du)."""
    ij = np.clip(np.floor(pos / L * G).astype(int), 0, G - 1)
    lin = ij[:, 0] * G + ij[:, 1]
    cnt = np.bincount(lin, minlength=G * G).astype(float)
    ux = np.bincount(lin, weights=du[:, 0], minlength=G * G)
    uy = np.bincount(lin, weights=du[:, 1], minlength=G * G)
    ok = cnt > 0
    ux[ok] /= cnt[ok]
    uy[ok] /= cnt[ok]
    c = (np.arange(G) + 0.5) * L / G
    X, Y = np.meshgrid(c, c, indexing="ij")
    return np.column_stack([X.ravel()[ok], Y.ravel()[ok]]), np.column_stack([ux[ok], uy[ok]])


def _run_spectrum_numbers(rundir, _cache={}):
    """The stage's anisotropy of the run's spectrum.h5 beside a snapshot (for the JSON), or why
    there is none."""
    if rundir not in _cache:
        p = os.path.join(rundir, "spectrum.h5")
        if not os.path.exists(p):
            _cache[rundir] = {"file": None, "note": "no spectrum.h5 in the run directory"}
        else:
            try:
                sp = h5io.Spectrum(p)
                d = sp.anisotropy_summary()
                d.pop("shells")
                d["file"] = p
                d["verdict"] = an.spectrum_verdict(sp)
                d["band_verdicts"] = _verdict_names(an.band_verdicts(sp))
                _cache[rundir] = d
            except h5io.InputError as e:
                _cache[rundir] = {"file": p, "note": str(e)}
    return _cache[rundir]


def _verdict_names(vs):
    """{band: verdict word} of band_verdicts (the JSON's compact form)."""
    return {n: v["verdict"] for n, v in vs.items()}


def _bands_text(spec, vs, skip=("large",)):
    """'box shells 1-2: A = ..., present; meso ...; grain ...' for the bands not in skip."""
    return "; ".join(band_text(v) for n, v in vs.items() if n not in skip)


def _length_text(spec):
    """'k_half d_m = 0.61 ± 0.05 (systematic 0.02)', or why there is none."""
    L = spec.length
    if spec.length_note:
        return spec.length_note
    if not np.isfinite(L["k_half"]):
        return "k_half: none (the large band is not positive, or A(k) never falls to half of it)"
    return f"k_half d_m = {pm(L['k_half'], L['k_half_se'])} (systematic {L['k_half_systematic']:.2g})"


def _grain_weighted_text(spec):
    return (f"{h5io.GRAIN_WEIGHTED} (not a verdict): {pm(spec.A_j3, spec.A_j3_se)} "
            f"(systematic {spec.systematic_j3:.2g})")


def fig1(inputs, out=None, strains=None, max_arrows=8192, title=None):
    snaps = h5io.load_snapshots(inputs, strains=strains, last_only=not strains and len(inputs) > 1)
    n = len(snaps)
    ncol = min(n, 4)
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.6 * ncol + 0.6, 3.9 * nrow), squeeze=False)
    fig.subplots_adjust(wspace=0.25, hspace=0.35)
    # grey scale as the paper (black = the largest); start at light grey so slow particles show
    cmap = colors.LinearSegmentedColormap.from_list("grey", [(0.78, 0.78, 0.78), (0, 0, 0)])
    norm = colors.Normalize(0.0, 1.0)
    panels = []
    for i, s in enumerate(snaps):
        ax = axes[i // ncol][i % ncol]
        L = s.box_length
        pos = np.mod(s.position, L)
        du = s.velocity
        mode = "all particles"
        if s.n > max_arrows:
            G = int(math.sqrt(max_arrows))
            pos, du = coarse_grain(pos, du, L, G)
            mode = f"coarse-grained, {G}x{G} cells"
        mag = np.hypot(du[:, 0], du[:, 1])
        umax = float(mag.max()) if mag.size else 1.0
        spacing = L / math.sqrt(len(mag))
        # the longest arrow is 2.5 mean spacings long; colour |du| / max |du| (grey scale, paper)
        order = np.argsort(mag)  # dark (large) arrows drawn last
        ax.quiver(pos[order, 0], pos[order, 1], du[order, 0], du[order, 1], mag[order] / umax,
                  cmap=cmap, norm=norm, angles="xy", scale_units="xy",
                  scale=umax / (2.5 * spacing), width=0.0025 if len(mag) < 3000 else 0.0015,
                  headwidth=3, headlength=4, headaxislength=3.5, pivot="middle")
        ax.add_patch(patches.Rectangle((0, 0), L, L, fill=False, lw=1.0, ec="k", clip_on=False))
        for sp in ax.spines.values():
            sp.set_visible(False)
        ax.set_xlim(-0.03 * L, 1.03 * L)
        ax.set_ylim(-0.03 * L, 1.03 * L)
        ax.set_aspect("equal")
        ax.set_xlabel(r"$x / d_\mathrm{m}$")
        if i % ncol == 0:
            ax.set_ylabel(r"$y / d_\mathrm{m}$")
        letter = "abcdefghijklmnopqrstuvwxyz"[i] if n > 1 else ""
        ax.set_title((f"({letter}) " if letter else "") + rf"$N = {s.n}$, $\gamma = {s.strain:.2f}$"
                     + "\n" + _deck_label(s.phi, s.rate)
                     + ("" if mode == "all particles" else f"\n{mode}"), fontsize=9)
        panels.append({"file": os.path.abspath(s.path), "n_particles": s.n, "strain": s.strain,
                       "box_length": L, "phi0": s.phi, "rate": s.rate, "arrows": len(mag),
                       "drawn": mode, "max_abs_du": umax,
                       "rms_du": float(np.sqrt((s.velocity ** 2).sum(1).mean())),
                       "run_spectrum": _run_spectrum_numbers(os.path.dirname(os.path.abspath(s.path)))})
    for j in range(n, nrow * ncol):
        axes[j // ncol][j % ncol].set_visible(False)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=axes.ravel().tolist(), fraction=0.025 / ncol ** 0.3,
                 pad=0.02, label=r"$|\delta\mathbf{u}_i| / |\delta\mathbf{u}_\mathrm{m}|$")
    if title:
        fig.suptitle(title)
    png, _ = out_paths(out, inputs[0], "fig1.png")
    desc = "; ".join(f"N = {p['n_particles']}, strain {p['strain']:.2f}: max|du| = {p['max_abs_du']:.3g}, "
                     f"rms |du| = {p['rms_du']:.3g} d_m/t_m ({p['drawn']})" for p in panels)
    verdict = (f"Nonaffine velocity arrows of {n} snapshot(s), grey scale |du_i|/max|du| per panel: "
               f"{desc}. Wrote {png}.")
    save(fig, png, {"figure": "fig1", "panels": panels}, verdict)
    return verdict, 0


# =============================================================================================
# Fig. 2: log10 E(k) maps

def _spectra_for_fig2(inputs):
    """[(Spectrum, row key, col key)] and whether they form a phi x rate grid."""
    if len(inputs) == 1 and os.path.isdir(inputs[0]):
        d = inputs[0]
        if os.path.exists(os.path.join(d, "sweep.h5")):
            sw = h5io.Sweep(d)
            specs = []
            for p, params in sw.points():
                if not os.path.exists(p):
                    raise h5io.InputError(f"{sw.path}: point spectrum {p} is missing")
                specs.append(h5io.label_spectrum(h5io.Spectrum(p), params))
            return specs, sw
        if os.path.exists(os.path.join(d, "spectrum.h5")):
            return [h5io.label_spectrum(h5io.Spectrum(os.path.join(d, "spectrum.h5")))], None
        raise h5io.InputError(f"{d}: neither sweep.h5 nor spectrum.h5 in this directory")
    specs = []
    for p in inputs:
        if os.path.isdir(p):
            p = os.path.join(p, "spectrum.h5")
        specs.append(h5io.label_spectrum(h5io.Spectrum(p)))
    return specs, None


def _layout(specs):
    """Rows phi (descending, as the paper: 0.84 on top), columns rate (ascending) when every
    spectrum has both and they form more than one row or column; else one row."""
    phis = [s.phi for s in specs]
    rates = [s.rate for s in specs]
    if all(v is not None for v in phis + rates):
        up = sorted(set(phis), reverse=True)
        ur = sorted(set(rates))
        cells = {}
        for s in specs:
            key = (up.index(s.phi), ur.index(s.rate))
            if key in cells:
                break
            cells[key] = s
        else:
            if len(up) * len(ur) <= 4 * len(specs):
                return len(up), len(ur), cells
    n = len(specs)
    ncol = min(n, 4)
    return math.ceil(n / ncol), ncol, {(i // ncol, i % ncol): s for i, s in enumerate(specs)}


def fig2(inputs, out=None, nsig=3.0, a_min=0.05, kmax=None):
    specs, sweep = _spectra_for_fig2(inputs)
    nrow, ncol, cells = _layout(specs)
    logs = []
    for s in specs:
        K = np.hypot(*np.meshgrid(s.kx, s.ky, indexing="ij"))
        with np.errstate(divide="ignore", invalid="ignore"):
            lg = np.log10(s.E)
        lg[(K == 0) | ~np.isfinite(lg)] = np.nan
        if kmax:
            lg[K > kmax] = np.nan
        logs.append(lg)
    allv = np.concatenate([l[np.isfinite(l)] for l in logs])
    vmin, vmax = np.percentile(allv, 0.5), np.percentile(allv, 99.9)
    fig = plt.figure(figsize=(3.3 * ncol + 0.9, 3.35 * nrow + 0.2))
    gs = GridSpec(nrow, ncol + 1, figure=fig, width_ratios=[1] * ncol + [0.05], wspace=0.35, hspace=0.5)
    panels = []
    letters = "abcdefghijklmnopqrstuvwxyz"
    index = {id(s): i for i, s in enumerate(specs)}
    im = None
    for (r, c), s in sorted(cells.items()):
        ax = fig.add_subplot(gs[r, c])
        lg = logs[index[id(s)]]
        im = ax.pcolormesh(s.kx, s.ky, lg.T, cmap="viridis", vmin=vmin, vmax=vmax, shading="nearest")
        km = kmax or float(min(-s.kx.min(), s.kx.max()))
        ax.set_xlim(-km, km)
        ax.set_ylim(-km, km)
        ax.set_aspect("equal")
        if r == nrow - 1 or (r + 1, c) not in cells:
            ax.set_xlabel(KXD)
        if c == 0:
            ax.set_ylabel(KYD)
        v = an.spectrum_verdict(s, nsig, a_min)
        vs = an.band_verdicts(s, nsig, a_min)
        li = letters[r * ncol + c]
        title = f"({li}) " + _deck_label(s.phi, s.rate) + "\n" + band_text(v)
        ax.set_title(title, fontsize=9)
        num = s.anisotropy_summary()
        num.pop("shells")
        panels.append({"panel": li, "title": title, "file": os.path.abspath(s.path), "phi0": s.phi, "rate": s.rate,
                       "label_source": s.label_source, "n_particles": s.n_particles,
                       "box_length": s.box_length, **num, "error_note": s.error_note(), "verdict": v,
                       "band_verdicts": _verdict_names(vs), "other_bands_text": _bands_text(s, vs),
                       "length_text": _length_text(s), "grain_weighted_text": _grain_weighted_text(s)})
    cax = fig.add_subplot(gs[:, ncol])
    fig.colorbar(im, cax=cax, label=r"$\log_{10} E(\mathbf{k})$  [$m\,d_\mathrm{m}^4/t_\mathrm{m}^2$]")
    png, _ = out_paths(out, inputs[0], "fig2.png")
    desc = "; ".join(f"({p['panel']}) phi0 = {p['phi0']}, gammadot t_m = {p['rate']}: {band_text(p['verdict'])} "
                     f"(shells {p['verdict']['shells']}, knot systematic {p['verdict']['systematic']:.2g}, "
                     f"A/sigma = {p['verdict']['z']:.2f}; {p['error_note']}), {p['verdict']['text']}; other bands: "
                     f"{p['other_bands_text']}; {p['length_text']}; {p['grain_weighted_text']}"
                     for p in panels)
    verdict = (f"log10 E(k) of {len(panels)} spectrum file(s) on one colour scale "
               f"[{vmin:.2f}, {vmax:.2f}]: {desc}. Wrote {png}.")
    save(fig, png, {"figure": "fig2", "colour_range_log10": [vmin, vmax], "layout": [nrow, ncol],
                    "sweep": sweep.path if sweep else None, "panels": panels}, verdict)
    return verdict, 0


# =============================================================================================
# the spectrum subcommand: isotropic E(k), shell anisotropy, verdict

BAND_STYLE = {"box": ("0.55", ":"), "large": ("tab:green", "-"), "meso": ("tab:orange", "--"),
              "grain": ("tab:purple", "-.")}


def _shell_span(spec, b):
    """k range drawn for a band: half a shell spacing beyond its first and last shells (None if empty)."""
    if b["missing"] or b["shells"] == "none" or b["shell_first"] is None:
        return None
    a = spec.aniso
    dk = float(a["k"][0] / a["shell"][0]) if len(a["k"]) else float("nan")
    return (b["shell_first"] - 0.5) * dk, (b["shell_last"] + 0.5) * dk


def _draw_bands(ax, spec, vs, col, prefix, shade):
    """Panel (b): the bands shaded (shade: for the first file only), each band's index ± se as a
    segment over its shells (colour col; None: the band's), k_half as a vertical line."""
    for n, v in vs.items():
        span = _shell_span(spec, spec.bands[n])
        if span is None:
            continue
        bc, ls = BAND_STYLE[n]
        if shade and n != "box":
            ax.axvspan(*span, color=bc, alpha=0.08, lw=0, zorder=0)
        if shade and n == "box":
            ax.axvspan(*span, facecolor="none", edgecolor=bc, hatch="//", alpha=0.4, lw=0, zorder=0)
        if np.isfinite(v["A"]):
            ax.hlines(v["A"], *span, color=col or bc, ls=ls, lw=1.8, label=prefix + band_text(v))
            if np.isfinite(v["se"]):
                ax.fill_between(span, v["A"] - v["se"], v["A"] + v["se"], color=bc, alpha=0.25, lw=0)
    if np.isfinite(spec.k_half):
        ax.axvline(spec.k_half, color=col or "k", ls=(0, (4, 2)), lw=1.0,
                   label=prefix + rf"$k_{{1/2}} d_\mathrm{{m}}$ = {pm(spec.k_half, spec.k_half_se)}")


def _require_mode(require):
    """None, 'present' (--require-quadrupole) or 'not present' (--require-no-quadrupole)."""
    return "present" if require is True else (require or None)


def _rejections(out_specs, require):
    """The files a requirement on the large-band verdict rejects: [(spec json, why)]."""
    bad = []
    for o in out_specs:
        if require == "present" and o["verdict"] != "present":
            bad.append((o, f"verdict {o['verdict']}, --require-quadrupole needs 'present'"))
        elif require == "not present" and o["verdict"] == "present":
            bad.append((o, "verdict present, --require-no-quadrupole needs anything but 'present'"))
        elif require == "not present" and not np.isfinite(o["headline"]["A"]):
            bad.append((o, "no finite large-band A: nothing to judge, --require-no-quadrupole needs a number"))
    return bad


def spectrum_fig(inputs, out=None, nsig=3.0, a_min=0.05, require=None):
    """(a) the isotropic E(k), (b) the stage's per-shell A_j(k d_m) with the bands shaded, each
    band's index and k_half; the verdict, from the large band. require: 'present' (or True) ->
    exit status 1 unless every file's large band is 'present'; 'not present' -> exit 1 if one is
    'present' or has no finite large-band A."""
    require = _require_mode(require)
    specs = [h5io.label_spectrum(h5io.Spectrum(os.path.join(p, "spectrum.h5") if os.path.isdir(p) else p))
             for p in inputs]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.0))
    fig.subplots_adjust(wspace=0.3)
    out_specs = []
    for i, s in enumerate(specs):
        col = f"C{i}"
        lab = (os.path.basename(os.path.dirname(os.path.abspath(s.path))) + ": " if len(specs) > 1 else "") \
            + _deck_label(s.phi, s.rate)
        ok = s.shell_E > 0
        ax1.errorbar(s.shell_k[ok], s.shell_E[ok], yerr=s.shell_E_se[ok], fmt="o", ms=3, color=col,
                     capsize=2, lw=0.8, label=lab)
        a = s.aniso
        v = an.spectrum_verdict(s, nsig, a_min)
        vs = an.band_verdicts(s, nsig, a_min)
        fa = np.isfinite(a["A"]) & np.isfinite(a["A_se"]) & (a["k"] > 0)
        ax2.errorbar(a["k"][fa], a["A"][fa], yerr=a["A_se"][fa], fmt="o", ms=3, color=col, capsize=2, lw=0.8,
                     label=r"stage $A_j$ per shell" + (f" ({i + 1})" if len(specs) > 1 else ""), zorder=3)
        many = len(specs) > 1
        _draw_bands(ax2, s, vs, col if many else None, f"({i + 1}) " if many else "", shade=(i == 0))
        fl = np.isfinite(s.shell_A_legacy) & (s.shell_k > 0)
        ax2.plot(s.shell_k[fl], s.shell_A_legacy[fl], "x", color=col, ms=3, alpha=0.45,
                 label="legacy ratio 2<E cos4θ>/<E> (biased)" if i == 0 else None)
        z_sh = np.asarray(a["A"]) / np.asarray(a["A_se"])
        sig = np.isfinite(z_sh) & (np.abs(z_sh) > 2)
        summ = s.anisotropy_summary()
        out_specs.append({"file": os.path.abspath(s.path), "phi0": s.phi, "rate": s.rate,
                          "label_source": s.label_source, "n_particles": s.n_particles,
                          "strain_window": [s.strain_min, s.strain_max], **summ,
                          "error_note": s.error_note(), "verdict_band": "large",
                          "z": v["z"], "verdict": v["verdict"], "verdict_text": v["text"], "verdict_detail": v,
                          "band_verdicts": vs, "other_bands_text": _bands_text(s, vs),
                          "length_text": _length_text(s), "grain_weighted_text": _grain_weighted_text(s),
                          "isotropic_shells": {"k": s.shell_k, "E": s.shell_E, "E_se": s.shell_E_se},
                          "legacy_shells_biased": {"k": s.shell_k, "anisotropy": s.shell_A_legacy,
                                                   "anisotropy_se": s.shell_A_legacy_se},
                          "shells_significant_2se": int(sig.sum()),
                          "shells_significant_positive": int((sig & (z_sh > 0)).sum()),
                          "shells_total": int(len(a["A"]))})
    ax1.set_xscale("log")
    ax1.set_yscale("log")
    ax1.set_xlabel(KD)
    ax1.set_ylabel(r"$E(k)$  [$m\,d_\mathrm{m}^4/t_\mathrm{m}^2$]")
    ax1.set_title("(a) isotropic spectrum (shell means)")
    ax1.legend(loc="best")
    ax2.axhline(0, color="k", lw=0.6)
    if any(np.isfinite(s.aniso["A"]).any() or np.isfinite(s.shell_A_legacy).any() for s in specs):
        ax2.set_xscale("log")
    else:
        ax2.text(0.5, 0.5, "no finite per-shell A in the file(s)", transform=ax2.transAxes, ha="center")
    if specs[0].bands_note:
        ax2.text(0.02, 0.02, "no bands in the file (older sheardem)", transform=ax2.transAxes, fontsize=7)
    ax2.set_xlabel(KD)
    ax2.set_ylabel(r"shell anisotropy $A_j$")
    ax2.set_title(r"(b) $\ln E = s(\ln|n|) + \ln(1 + A_j\cos 4\theta)$; $A > 0$: quadrupole" + "\n"
                  "shaded: bands (hatched: box); lines: band index ± se", fontsize=8.5)
    ax2.legend(loc="upper left", bbox_to_anchor=(-0.05, -0.16), fontsize=6.5, ncol=2)
    for a_ in (ax1, ax2):
        a_.xaxis.set_major_formatter(plt.FuncFormatter(lambda v, _: f"{v:g}"))
        a_.xaxis.set_minor_formatter(plt.FuncFormatter(lambda v, _: f"{v:g}" if f"{v:g}".lstrip("0.")[:1] in ("2", "5") else ""))
    png, _ = out_paths(out, inputs[0], "spectrum.png")
    verdict = " ".join(
        f"{o['file']}: the large band {o['verdict_detail']['label']} (shells {o['verdict_detail']['shells']}) "
        f"A = {pm(o['headline']['A'], o['headline']['A_se'])} (knot-spacing systematic "
        f"{o['headline']['systematic']:.2g}; {o['error_note']}), A/sigma = {o['z']:.2f} -> {o['verdict_text']}. "
        f"Other bands: {o['other_bands_text']}. {o['length_text']}. Per shell: {o['shells_significant_2se']} of "
        f"{o['shells_total']} shells beyond 2 se, {o['shells_significant_positive']} of them positive. "
        f"{o['grain_weighted_text']}; over j >= 1: {pm(o['index_j1'], o['index_j1_se'])}; model-free "
        f"cross-check (shells >= 5): {pm(o['cross_check_index'], o['cross_check_index_se'])}. "
        f"Legacy ratio (lattice-biased, not a verdict): {pm(o['legacy_index_biased'], o['legacy_index_biased_se'])}."
        for o in out_specs) + f" Wrote {png}."
    save(fig, png, {"figure": "spectrum", "n_sigma": nsig, "a_min": a_min, "requirement": require,
                    "spectra": out_specs}, verdict)
    bad = _rejections(out_specs, require)
    flag = "--require-quadrupole" if require == "present" else "--require-no-quadrupole"
    for o, why in bad:
        verdict += (f" REJECTED ({flag}): {o['file']}: large band A = "
                    f"{pm(o['headline']['A'], o['headline']['A_se'])}, {why}.")
    return verdict, 1 if bad else 0


# =============================================================================================
# Fig. 5: u_x(y) against the affine profile

def fig5(inputs, out=None, strains=None, nbins=16):
    snaps = h5io.load_snapshots(inputs, strains=strains)
    n = len(snaps)
    ncol = min(n, 4)
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.6 * ncol, 3.4 * nrow), squeeze=False)
    fig.subplots_adjust(wspace=0.35, hspace=0.55)
    panels = []
    for i, s in enumerate(snaps):
        ax = axes[i // ncol][i % ncol]
        if s.rate is None:
            raise h5io.InputError(f"{s.path}: the deck attribute has no [shear] rate")
        L = s.box_length
        y = np.mod(s.position[:, 1], L)
        p = an.velocity_profile(y, s.velocity[:, 0], s.rate, L, nbins)
        yy = np.array([0, L])
        ax.plot(yy, s.rate * yy, "r-", lw=1.2, label=r"$\dot\gamma y$")
        ax.errorbar(p["y"], p["u_x"], yerr=p["u_x_se"], fmt="o", mfc="none", mec="C0", ecolor="C0", ms=5,
                    label=r"$u_x(y)$")
        ax.set_xlabel(r"$y / d_\mathrm{m}$")
        if i % ncol == 0:
            ax.set_ylabel(r"$u_x\ [d_\mathrm{m}/t_\mathrm{m}]$")
        ax.set_xlim(0, L)
        ax.set_title(f"({'abcdefghijklmnop'[i]}) " + rf"$\gamma = {s.strain:.2f}$, $N = {s.n}$" + "\n"
                     + rf"slope$/\dot\gamma = {p['slope'] / s.rate:.3f} \pm {p['slope_se'] / s.rate:.3f}$, "
                     + rf"$R^2 = {p['r2']:.4f}$", fontsize=9)
        if i == 0:
            ax.legend(loc="upper left")
        p.update({"file": os.path.abspath(s.path), "strain": s.strain, "n_particles": s.n,
                  "phi0": s.phi, "box_length": L})
        panels.append(p)
    for j in range(n, nrow * ncol):
        axes[j // ncol][j % ncol].set_visible(False)
    fig.suptitle(r"velocity profile $u_x(y)$ and the affine line $\dot\gamma y$, "
                 + _deck_label(snaps[0].phi, snaps[0].rate), y=1.0 + 0.12 / nrow)
    png, _ = out_paths(out, inputs[0], "fig5.png")
    desc = "; ".join(f"strain {p['strain']:.2f}: slope/rate = {p['slope'] / p['rate']:.4f} +- "
                     f"{p['slope_se'] / p['rate']:.4f}, R^2 = {p['r2']:.4f}" for p in panels)
    verdict = f"u_x(y) in {nbins} bins against gammadot y: {desc}. Wrote {png}."
    save(fig, png, {"figure": "fig5", "bins": nbins, "panels": panels}, verdict)
    return verdict, 0


# =============================================================================================
# Fig. 6: Re lambda_0 and tau of the four modes

STYLE = {1: ("C3", "-", 1.6), 2: ("C0", ":", 1.8), 3: ("C2", "--", 1.6), 4: ("0.5", "-.", 0.9)}


def fig6(theory_path, out=None, inset_modes=8):
    t = h5io.Theory(theory_path)
    k = t.k
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10.5, 4.2))
    fig.subplots_adjust(wspace=0.3)
    ins = ax1.inset_axes([0.12, 0.1, 0.4, 0.4])
    # the paper: Re lambda^(3) = Re lambda^(4) (a complex pair); beyond the small-k regime the pair
    # can split into two real (overdamped) eigenvalues: say where
    re34 = np.abs(t.lambda_re[:, 2] - t.lambda_re[:, 3]) <= 1e-6 * np.abs(t.lambda_re[:, 2:]).max(axis=1)
    split_k = float(k[np.argmin(re34)]) if not re34.all() else None
    for l in (1, 2, 3, 4):
        c, ls, lw = STYLE[l]
        lab = rf"$l = {l}$" + (" (Re = that of 3)" if l == 4 and split_k is None else "")
        ax1.plot(k, t.lambda_re[:, l - 1], color=c, ls=ls, lw=lw, label=lab)
        ins.plot(k[:inset_modes], t.lambda_re[:inset_modes, l - 1], color=c, ls=ls, lw=lw)
        ax2.plot(k, t.tau[:, l - 1], color=c, ls=ls, lw=lw, label=lab)
    dk = t.dk
    for a in (ax1, ax2, ins):
        a.axvline(dk, color="k", lw=0.6, ls=(0, (1, 2)))
    ax2.text(dk * 1.08, 0.03, r"$\Delta k = 2\pi/L$", transform=ax2.get_xaxis_transform(), fontsize=8)
    ax1.text(dk, 1.01, r"$\Delta k$", transform=ax1.get_xaxis_transform(), fontsize=8, ha="center")
    ins.set_title("small k", fontsize=7)
    ins.tick_params(labelsize=6)
    ax1.set_xlabel(KD)
    ax1.set_ylabel(r"$\mathrm{Re}\,\lambda_0^{(l)}\ [t_\mathrm{m}^{-1}]$")
    ax1.set_title("(a) " + _deck_label(t.phi0, t.eps) + rf", $L = {t.box_length:.1f}\,d_\mathrm{{m}}$", fontsize=9)
    ax1.legend(loc="lower right")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlabel(KD)
    ax2.set_ylabel(r"$\tau^{(l)} = -1/\mathrm{Re}\,\lambda_0^{(l)}\ [t_\mathrm{m}]$")
    ax2.set_title(r"(b) relaxation times", fontsize=9)
    ax2.legend(loc="upper right")
    slowest = np.argmax(t.tau, axis=1) + 1
    png, _ = out_paths(out, theory_path, "fig6.png")
    m1 = bool(np.all(slowest == 1))
    frac = float(np.mean(slowest == 1))
    # power law of tau at small k (first decade), expected tau ~ k^-2
    sel = k <= 10 * k[0]
    slopes = [float(np.polyfit(np.log(k[sel]), np.log(t.tau[sel, l]), 1)[0]) if sel.sum() > 2 else float("nan")
              for l in range(4)]
    verdict = (f"Fig. 6 from {theory_path}: {len(k)} wave numbers, Delta k = {dk:.4g} (L = {t.box_length:.4g}); "
               f"tau at Delta k: " + ", ".join(f"tau{l} = {t.tau[0, l - 1]:.3g}" for l in (1, 2, 3, 4))
               + f"; mode 1 the slowest at {frac * 100:.0f} % of the k values"
               + f"; d ln tau / d ln k over the first decade: " + ", ".join(f"{x:.2f}" for x in slopes)
               + " (paper: -2)"
               + (f"; Re lambda3 = Re lambda4 (a complex pair) only below k d_m = {split_k:.3g}, beyond it "
                  "two real (overdamped) eigenvalues" if split_k is not None else "; Re lambda3 = Re lambda4 everywhere")
               + f". Wrote {png}.")
    save(fig, png, {"figure": "fig6", "theory": os.path.abspath(theory_path), "dk": dk,
                    "box_length": t.box_length, "k": k, "lambda_re": t.lambda_re, "tau": t.tau,
                    "slowest_mode": slowest, "mode1_slowest_everywhere": m1,
                    "re_lambda3_eq_re_lambda4": re34, "modes34_split_at_k": split_k,
                    "tau_loglog_slope_small_k": slopes,
                    "mode1_slowest_attribute": t.coefficients.get("mode1_slowest")}, verdict)
    return verdict, 0
