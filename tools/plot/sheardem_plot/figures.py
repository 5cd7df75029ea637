"""The figures. Each function writes one PNG and its JSON and returns the verdict paragraph."""
import math
import os

import numpy as np
from matplotlib import colors, patches
from matplotlib.gridspec import GridSpec

from . import analysis as an
from . import h5io
from .common import KD, KXD, KYD, out_paths, plt, pm, save, sci_tex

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
                       "rms_du": float(np.sqrt((s.velocity ** 2).sum(1).mean()))})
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
        v = an.anisotropy_verdict(s.A, s.A_se, nsig, a_min)
        li = letters[r * ncol + c]
        ax.set_title(f"({li}) " + _deck_label(s.phi, s.rate) + "\n" + f"A = {pm(s.A, s.A_se)}"
                     + (f"  ({v['z']:.1f}σ)" if np.isfinite(v["z"]) else ""), fontsize=9)
        panels.append({"panel": li, "file": os.path.abspath(s.path), "phi0": s.phi, "rate": s.rate,
                       "label_source": s.label_source, "n_particles": s.n_particles,
                       "box_length": s.box_length, "n_samples": s.n_samples,
                       "anisotropy_index": s.A, "anisotropy_index_se": s.A_se, "verdict": v})
    cax = fig.add_subplot(gs[:, ncol])
    fig.colorbar(im, cax=cax, label=r"$\log_{10} E(\mathbf{k})$  [$m\,d_\mathrm{m}^4/t_\mathrm{m}^2$]")
    png, _ = out_paths(out, inputs[0], "fig2.png")
    desc = "; ".join(f"({p['panel']}) phi0 = {p['phi0']}, gammadot t_m = {p['rate']}: A = "
                     f"{pm(p['anisotropy_index'], p['anisotropy_index_se'])}, {p['verdict']['text']}"
                     for p in panels)
    verdict = (f"log10 E(k) of {len(panels)} spectrum file(s) on one colour scale "
               f"[{vmin:.2f}, {vmax:.2f}]: {desc}. Wrote {png}.")
    save(fig, png, {"figure": "fig2", "colour_range_log10": [vmin, vmax], "layout": [nrow, ncol],
                    "sweep": sweep.path if sweep else None, "panels": panels}, verdict)
    return verdict, 0


# =============================================================================================
# the spectrum subcommand: isotropic E(k), shell anisotropy, verdict

def spectrum_fig(inputs, out=None, nsig=3.0, a_min=0.05):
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
        mapA = an.map_shells(s.kx, s.ky, s.E, s.E_se)
        ax2.errorbar(s.shell_k, s.shell_A, yerr=s.shell_A_se, fmt="o", ms=3, color=col, capsize=2, lw=0.8,
                     label=f"file (stage): A = {pm(s.A, s.A_se)} over all shells")
        ax2.plot(mapA["k"], mapA["ratio_bias"], "--", color="0.6", lw=0.8,
                 label="stage estimator for an isotropic E (lattice bias)" if i == 0 else None)
        ax2.errorbar(mapA["k"], mapA["anisotropy"], yerr=mapA["anisotropy_se"], fmt="s", ms=3, mfc="none",
                     color=col, capsize=2, lw=0.6, alpha=0.8,
                     label=f"least squares on the map: A = {pm(mapA['index'], mapA['index_se'])}")
        ax2.axhspan(s.A - s.A_se, s.A + s.A_se, color=col, alpha=0.15, lw=0)
        v = an.anisotropy_verdict(s.A, s.A_se, nsig, a_min)
        sig = np.abs(np.array(mapA["anisotropy"])) > 2 * np.array(mapA["anisotropy_se"])
        posi = np.array(mapA["anisotropy"]) > 0
        out_specs.append({"file": os.path.abspath(s.path), "phi0": s.phi, "rate": s.rate,
                          "label_source": s.label_source, "n_particles": s.n_particles,
                          "n_samples": s.n_samples, "strain_window": [s.strain_min, s.strain_max],
                          "anisotropy_index": s.A, "anisotropy_index_se": s.A_se,
                          "z": v["z"], "verdict": v["verdict"], "verdict_text": v["text"],
                          "stage_index_from_mean_map": mapA["ratio_index"],
                          "stage_index_lattice_bias": mapA["ratio_index_bias"],
                          "ls_anisotropy_index": mapA["index"], "ls_anisotropy_index_se": mapA["index_se"],
                          "shells": {"k": s.shell_k, "E": s.shell_E, "E_se": s.shell_E_se,
                                     "anisotropy": s.shell_A, "anisotropy_se": s.shell_A_se},
                          "ls_shells": {"k": mapA["k"], "anisotropy": mapA["anisotropy"],
                                        "anisotropy_se": mapA["anisotropy_se"], "lattice_bias": mapA["ratio_bias"]},
                          "shells_significant_2se": int(sig.sum()),
                          "shells_significant_positive": int((sig & posi).sum()),
                          "shells_total": len(mapA["k"])})
    ax1.set_xscale("log")
    ax1.set_yscale("log")
    ax1.set_xlabel(KD)
    ax1.set_ylabel(r"$E(k)$  [$m\,d_\mathrm{m}^4/t_\mathrm{m}^2$]")
    ax1.set_title("(a) isotropic spectrum (shell means)")
    ax1.legend(loc="best")
    ax2.axhline(0, color="k", lw=0.6)
    ax2.set_xscale("log")
    ax2.set_xlabel(KD)
    ax2.set_ylabel(r"shell anisotropy $A(k)$")
    ax2.set_title(r"(b) $E(\theta) \approx \langle E\rangle(1 + A\cos 4\theta)$; $A > 0$: quadrupole")
    ax2.legend(loc="best")
    for a_ in (ax1, ax2):
        a_.xaxis.set_major_formatter(plt.FuncFormatter(lambda v, _: f"{v:g}"))
        a_.xaxis.set_minor_formatter(plt.FuncFormatter(lambda v, _: f"{v:g}" if f"{v:g}".lstrip("0.")[:1] in ("2", "5") else ""))
    png, _ = out_paths(out, inputs[0], "spectrum.png")
    verdict = " ".join(
        f"{o['file']}: anisotropy index of the spectrum stage A = "
        f"{pm(o['anisotropy_index'], o['anisotropy_index_se'])} ({o['n_samples']} samples), A/se = {o['z']:.2f} "
        f"-> {o['verdict_text']}. Its lattice bias (the same estimator on an isotropic E with these shell "
        f"means) is {o['stage_index_lattice_bias']:+.3f}; the least-squares fit E = E0 (1 + A cos 4 theta) "
        f"per shell, which has none, gives A = {pm(o['ls_anisotropy_index'], o['ls_anisotropy_index_se'])} "
        f"(1/se^2-weighted over shells); {o['shells_significant_2se']} of {o['shells_total']} shells beyond "
        f"2 se, {o['shells_significant_positive']} of them positive. The se are over correlated samples: "
        f"lower bounds."
        for o in out_specs) + f" Wrote {png}."
    save(fig, png, {"figure": "spectrum", "n_sigma": nsig, "a_min": a_min, "spectra": out_specs}, verdict)
    return verdict, 0


# =============================================================================================
# Fig. 3: MD E(k) beside theory E_1, E_2 - 1, E_3 - 1/2; agreement over angle

def fig3(spec_path, theory_path, out=None, nbins=8, max_shell_panels=4):
    s = h5io.label_spectrum(h5io.Spectrum(spec_path))
    t = h5io.Theory(theory_path)
    km_md = float(min(-s.kx.min(), s.kx.max()))
    km_th = float(min(-t.kx.min(), t.kx.max()))
    km = min(km_md, km_th)
    dk_md = an.grid_step(s.kx)
    # shells of the MD grid where the quadrupole is significant (least-squares shell anisotropy of
    # the map, unbiased on the lattice; docs/plots.md) and the theory covers the whole circle
    msh = an.map_shells(s.kx, s.ky, s.E, s.E_se)
    shells = []
    for k, A, se in zip(msh["k"], msh["anisotropy"], msh["anisotropy_se"]):
        if not (np.isfinite(A) and np.isfinite(se) and se > 0 and abs(A) > 2 * se and k + dk_md / 2 <= km_th):
            continue
        lo, hi = k - dk_md / 2, k + dk_md / 2
        pmd = an.angular_profile(s.kx, s.ky, s.E, lo, hi, nbins, s.E_se)
        pth = an.angular_profile(t.kx, t.ky, t.E[1], lo, hi, nbins)
        cmp_ = an.compare_profiles(pmd, pth)
        shells.append({"k": float(k), "k_range": [lo, hi], "md_anisotropy": float(A), "md_anisotropy_se": float(se),
                       "md": pmd, "theory_E1": pth, **cmp_,
                       "sign_agrees": bool(np.sign(pmd["anisotropy"]) == np.sign(pth["anisotropy"]))})
    n_sh = min(len(shells), max_shell_panels)
    fig = plt.figure(figsize=(15, 7.6 if n_sh else 4.0))
    gs = GridSpec(2 if n_sh else 1, 4, figure=fig, height_ratios=[1.15, 1] if n_sh else [1],
                  hspace=0.45, wspace=0.45)
    # (a) MD log10 E: the bins themselves (pcolormesh) with contour lines over them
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
                 + _deck_label(s.phi, s.rate), fontsize=9)
    tsx = np.abs(t.kx) <= km + 1e-12
    tsy = np.abs(t.ky) <= km + 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        logE1 = np.log10(t.E[1])
    maps = [(1, logE1, r"(b) theory $\log_{10} E_1(\mathbf{k})$", "magma"),
            (2, t.E[2] - 1.0, r"(c) theory $E_2(\mathbf{k}) - 1$", "RdBu_r"),
            (3, t.E[3] - 0.5, r"(d) theory $E_3(\mathbf{k}) - 1/2$", "RdBu_r")]
    th_stats = {}
    map_axes = [ax]
    for col, (l, M, ttl, cmap) in enumerate(maps, start=1):
        ax2 = fig.add_subplot(gs[0, col])
        map_axes.append(ax2)
        Z = M[np.ix_(tsx, tsy)].T
        fin = Z[np.isfinite(Z)]
        if cmap == "RdBu_r":
            # symmetric range from the 98th percentile of |Z|: the k -> 0 peak would flatten the rest
            v = float(np.percentile(np.abs(fin), 98)) if fin.size else 1.0
            v = v if v > 0 else 1.0
            lev = np.linspace(-v, v, 15)
        else:
            lev = np.linspace(np.percentile(fin, 0.5), np.percentile(fin, 99.5), 15)
        cs2 = ax2.contourf(t.kx[tsx], t.ky[tsy], np.clip(Z, lev[0], lev[-1]), levels=lev, cmap=cmap, extend="both")
        fig.colorbar(cs2, ax=ax2, shrink=0.8, pad=0.03, format="%.2g")
        ax2.set_title(ttl + "\n" + _deck_label(t.phi0, t.eps), fontsize=9)
        raw = t.E[l]
        th_stats[f"E{l}"] = {"min": float(np.nanmin(raw)), "max": float(np.nanmax(raw)),
                             "finite_fraction_k_ne_0": float(np.isfinite(raw).sum() / (raw.size - 1))}
    for ax_ in map_axes:
        ax_.set_xlim(-km, km)
        ax_.set_ylim(-km, km)
        ax_.set_aspect("equal")
        ax_.set_xlabel(KXD)
    ax.set_ylabel(KYD)
    # bottom row: angular profiles on the most significant shells
    best = sorted(shells, key=lambda d: -abs(d["md_anisotropy"]) / d["md_anisotropy_se"])[:n_sh]
    best.sort(key=lambda d: d["k"])
    for i, d in enumerate(best):
        ax3 = fig.add_subplot(gs[1, i])
        thd = np.degrees(d["md"]["theta"])
        ax3.errorbar(thd, d["md"]["profile"], yerr=d["md"]["profile_se"], fmt="o", color="C0", ms=4,
                     capsize=2, label=r"MD $E(\theta)/\langle E\rangle$")
        tp = np.array(d["theory_E1"]["profile"], float)
        okp = np.isfinite(tp)
        ax3.plot(thd[okp], tp[okp], "s-", color="C3", ms=3, lw=1,
                 label=r"theory $E_1(\theta)/\langle E_1\rangle$")
        ax3.axhline(1, color="k", lw=0.5)
        ax3.set_xticks([0, 45, 90, 135])
        ax3.set_xlabel(r"$\theta$ [deg]  ($0, 90$: axes; $45, 135$: diagonals)", fontsize=8)
        if i == 0:
            ax3.set_ylabel("normalised spectrum on the shell")
        ax3.set_title(f"({'efgh'[i]}) " + rf"$k d_\mathrm{{m}} = {d['k']:.3f}$" + "\n"
                      + rf"$A_\mathrm{{MD}}/A_{{E_1}} = {d['harmonic_ratio']:.2f}$, $r = {d['correlation']:.2f}$, "
                      + rf"$\chi^2/n = {d['chi2_per_bin']:.1f}$", fontsize=9)
        if i == 0:
            ax3.legend(loc="best", fontsize=7)
    if not n_sh:
        fig.text(0.5, -0.02, "no MD shell with |A| > 2 se inside the theory's k range: no angular comparison",
                 ha="center")
    png, _ = out_paths(out, spec_path, "fig3.png")
    if shells:
        ratios = np.array([d["harmonic_ratio"] for d in shells])
        corr = np.array([d["correlation"] for d in shells])
        agree = sum(d["sign_agrees"] for d in shells)
        summ = {"n_shells": len(shells), "sign_agrees": int(agree),
                "median_harmonic_ratio": float(np.nanmedian(ratios)),
                "median_correlation": float(np.nanmedian(corr)),
                "median_chi2_per_bin": float(np.nanmedian([d["chi2_per_bin"] for d in shells]))}
        verdict = (f"Fig. 3: {len(shells)} MD shell(s) with |A| > 2 se inside k d_m <= {km_th:.3g} "
                   f"(of {len(s.shell_k)}); the sign of the cos 4 theta harmonic of theory E_1 agrees on "
                   f"{agree} of them; A_MD/A_E1 median {summ['median_harmonic_ratio']:.3g}, angular "
                   f"correlation median {summ['median_correlation']:.2f}, chi^2 per angle bin median "
                   f"{summ['median_chi2_per_bin']:.3g} (MD errors only; the samples' se is a lower "
                   f"bound, so chi^2 is an upper bound). MD index A = {pm(s.A, s.A_se)}; theory E_1 index "
                   f"{an.map_shells(t.kx, t.ky, t.E[1])['index']:.3g}. Wrote {png}.")
    else:
        summ = {"n_shells": 0}
        verdict = (f"Fig. 3: no MD shell with |A| > 2 se inside the theory's range k d_m <= {km_th:.3g}: "
                   f"no angular comparison possible (MD index A = {pm(s.A, s.A_se)}). Wrote {png}.")
    th_shells = an.map_shells(t.kx, t.ky, t.E[1])
    save(fig, png, {"figure": "fig3", "spectrum": os.path.abspath(spec_path),
                    "theory": os.path.abspath(theory_path), "k_range": km, "md_k_max": km_md,
                    "theory_k_max": km_th, "md_box_length": s.box_length, "theory_box_length": t.box_length,
                    "angle_bins": nbins, "md_anisotropy_index": s.A, "md_anisotropy_index_se": s.A_se,
                    "theory_E1_shells": {"k": th_shells["k"], "anisotropy": th_shells["anisotropy"]},
                    "theory_E1_anisotropy_index": th_shells["index"], "theory_maps": th_stats,
                    "shells": shells, "summary": summ}, verdict)
    return verdict, 0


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
