"""Numbers behind the figures: the verdict on the spectrum stage's anisotropy, the theory's
range of validity, and the velocity profile u_x(y).

No anisotropy estimator lives here (docs/plots.md): A, its se and the systematic come from the
C++ spectrum stage (spectrum.h5 `/anisotropy/bands/*`, `/anisotropy/*`) or from
`sheardem anisotropy` for theory maps (stage.py). A > 0 means E larger along the k axes than
along the diagonals (the paper's quadrupole). Every verdict on a spectrum reads its large band
(k d_m < 0.5, where the paper's quadrupole lives), never the grain-weighted j >= 3 index.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import sheardem_stats as st  # noqa: E402  (tools/sheardem_stats.py: the standard errors, one place)


def grid_step(kx):
    kx = np.asarray(kx, dtype=float)
    d = np.diff(kx)
    return float(np.median(d[d > 0]))


def theory_validity(validity, kmax=None):
    """Where theory E_1 may be held to the paper's quadrupole (issue 12): first order must hold
    (max |eps a| < 1 over the grid) and only below the exceptional point k*. Returns
    {"usable": bool, "k_limit": float or None, "reason": str}; usable False says why."""
    if validity is None:
        return {"usable": False, "k_limit": None,
                "reason": "the theory file has no /validity attributes (older sheardem theory): whether first "
                          "order holds is unknown"}
    kex = validity.get("k_exceptional")
    mea = validity.get("max_eps_a")
    if kex is None or not np.isfinite(kex):
        return {"usable": False, "k_limit": None, "reason": "/validity has no finite k_exceptional"}
    if mea is None or not np.isfinite(mea):
        return {"usable": False, "k_limit": None, "reason": "/validity has no finite max_eps_a"}
    if mea >= 1.0:
        return {"usable": False, "k_limit": kex,
                "reason": f"first order is invalid on this grid (max |eps a| = {mea:.3g} >= 1)"}
    lim = min(kex, kmax) if kmax else kex
    return {"usable": True, "k_limit": lim,
            "reason": f"first order valid (max |eps a| = {mea:.3g} < 1); shells with k < k_exceptional = {kex:.4g}"
                      + (f" and k <= {kmax:g}" if kmax and kmax < kex else "")}


def shells_below(k, k_limit, strict=True):
    k = np.asarray(k, float)
    return (k < k_limit) if strict else (k <= k_limit + 1e-12)


def anisotropy_verdict(A, se, nsig=3.0, a_min=0.05, systematic=None, converged=True):
    """Verdict on the stage's index A +- se (and its knot-spacing systematic, added in quadrature:
    sigma = sqrt(se^2 + systematic^2)). 'present' if A > 0 at >= nsig sigma; 'opposite' if A < 0
    at >= nsig (E larger on the diagonals); 'absent' if A is bounded below a_min (|A| + 2 sigma <
    a_min); otherwise 'inconclusive' (errors too large to tell). A fit that did not converge is
    'inconclusive' whatever its numbers."""
    sys_ = float(systematic) if systematic is not None and np.isfinite(systematic) else 0.0
    sig = math.hypot(se, sys_) if (se is not None and np.isfinite(se)) else float("nan")
    z = A / sig if (np.isfinite(sig) and sig > 0) else float("nan")
    sys_txt = f", systematic {sys_:.2g} in quadrature" if sys_ else ""
    if not converged:
        v = "inconclusive"
        text = f"A = {A:.3g}: the stage's fit did not converge (/anisotropy@converged = 0): inconclusive"
    elif not (np.isfinite(A) and np.isfinite(z)):
        v = "inconclusive"
        text = f"A = {A:.3g} with no finite standard error: inconclusive"
    elif z >= nsig:
        v = "present"
        text = f"quadrupole present (A > 0 at {z:.1f} sigma{sys_txt})"
    elif z <= -nsig:
        v = "opposite"
        text = f"opposite anisotropy (A < 0 at {-z:.1f} sigma{sys_txt}: E larger along the diagonals)"
    elif abs(A) + 2 * sig < a_min:
        v = "absent"
        text = f"quadrupole absent (|A| < {a_min:g} at 2 sigma; A/sigma = {z:.1f}{sys_txt})"
    else:
        v = "inconclusive"
        text = (f"inconclusive (A/sigma = {z:.1f} < {nsig:g}, and |A| + 2 sigma = {abs(A) + 2 * sig:.3g} "
                f">= {a_min:g}{sys_txt})")
    return {"A": float(A), "se": float(se), "systematic": sys_, "sigma": float(sig), "z": float(z),
            "n_sigma": nsig, "a_min": a_min, "verdict": v, "text": text}


def band_label(name, band):
    """'large k d_m<0.5', 'meso 0.5<=k d_m<1.5', 'grain k d_m>=1.5', 'box shells 1-2' (plain text)."""
    lo, hi = band.get("k_min"), band.get("k_max")
    if band.get("missing"):
        return f"{name} (not in the file)"
    if name == "box":
        return f"box shells {band.get('shells')}"
    if name == "large" or not (lo is not None and np.isfinite(lo) and lo > 0):
        return f"{name} k d_m<{hi:g}"
    if name == "grain":
        return f"{name} k d_m>={lo:g}"
    return f"{name} {lo:g}<=k d_m<{hi:g}"


def band_verdict(spec, name="large", nsig=3.0, a_min=0.05):
    """anisotropy_verdict on one band of a Spectrum (its A, quoted se, knot systematic; the fit's
    convergence flag), with the band's name, label, k range and shells. A band the file lacks (an
    older file) or one holding no shell is 'inconclusive', and the text says why."""
    b = spec.bands[name]
    v = anisotropy_verdict(b["A"], b["A_se"], nsig, a_min, b["systematic"], spec.aniso["converged"])
    if b["missing"]:
        v["text"] = f"{spec.bands_note}: inconclusive"
    elif b["shells"] == "none":
        v["text"] = (f"the {name} band ({band_label(name, b)}) holds no shell of this box (first shell "
                     f"k d_m = {spec.aniso['k'][0] if len(spec.aniso['k']) else float('nan'):.3g}): inconclusive")
    v.update(band=name, label=band_label(name, b), k_min=b["k_min"], k_max=b["k_max"], shells=b["shells"])
    return v


def band_verdicts(spec, nsig=3.0, a_min=0.05):
    """{band name: band_verdict} for box, large, meso, grain."""
    return {n: band_verdict(spec, n, nsig, a_min) for n in spec.bands}


def spectrum_verdict(spec, nsig=3.0, a_min=0.05):
    """THE verdict on a Spectrum: its large band's (k d_m < e0), never the j >= 3 index."""
    return band_verdict(spec, "large", nsig, a_min)


def velocity_profile(y, cx, rate, L, nbins=16):
    """Binned u_x(y) = c_x + rate y over 0 <= y < L and a weighted straight-line fit.
    Returns bin centres, means, se, the slope (+ se), intercept, R^2 of the bin means, and the
    relative deviation of the slope from the rate."""
    y = np.asarray(y, float)
    ux = np.asarray(cx, float) + rate * y
    edges = np.linspace(0.0, L, nbins + 1)
    idx = np.clip(np.digitize(y, edges) - 1, 0, nbins - 1)
    yc, um, us, cnt = [], [], [], []
    for i in range(nbins):
        s = idx == i
        if s.sum() < 2:
            continue
        yc.append(0.5 * (edges[i] + edges[i + 1]))
        um.append(float(ux[s].mean()))
        us.append(float(st.mean_se(ux[s])))
        cnt.append(int(s.sum()))
    yc, um, us = np.array(yc), np.array(um), np.array(us)
    w = 1.0 / np.maximum(us, 1e-300) ** 2
    X = np.vstack([np.ones_like(yc), yc]).T
    cov = np.linalg.inv(X.T @ (X * w[:, None]))
    beta = cov @ (X.T @ (w * um))
    res = um - X @ beta
    dof = max(len(yc) - 2, 1)
    chi2 = float((w * res ** 2).sum() / dof)
    slope_se = math.sqrt(cov[1, 1] * max(chi2, 1.0))  # inflate when the scatter exceeds the se
    ss_tot = float(((um - um.mean()) ** 2).sum())
    r2 = 1.0 - float((res ** 2).sum()) / ss_tot if ss_tot > 0 else float("nan")
    slope = float(beta[1])
    return {"y": yc.tolist(), "u_x": um.tolist(), "u_x_se": us.tolist(), "count": cnt,
            "slope": slope, "slope_se": slope_se, "intercept": float(beta[0]), "r2": r2,
            "chi2_per_dof": chi2, "rate": float(rate),
            "slope_rel_dev": (slope - rate) / rate if rate else float("nan")}


# ---------------------------------------------------------------------------------------------
# Fig. 3: the agreement number of MD against a theory map (issue 12 item 3, docs/plots.md)

A_FLOOR = 0.03  # |A_theory| below this on a shell: a ratio there is meaningless (no division)


def compare_shells(md_k, md_A, md_se, th_k, th_A, k_max, valid_limit=None, md_shell=None, a_floor=A_FLOOR):
    """MD shells (the stage's A_j +- se) against a theory construction's shells (interpolated
    linearly in k, inside the theory's shell range and k <= k_max). Per shell: A_MD, se, A_th, the
    difference A_MD - A_th (se: the MD se), the ratio A_MD / A_th with se / |A_th| only where
    |A_th| >= a_floor (else None: never divided by ~0), the sign agreement, whether the MD shell is
    resolved at 2 se and whether the theory is valid there (k < valid_limit)."""
    th_k = np.asarray(th_k, float)
    th_A = np.asarray(th_A, float)
    okt = np.isfinite(th_A)
    rows = []
    for i, (k, A, se) in enumerate(zip(md_k, md_A, md_se)):
        if not (np.isfinite(A) and np.isfinite(se) and se > 0) or not okt.any():
            continue
        if k < th_k[okt].min() - 1e-12 or k > min(th_k[okt].max(), k_max) + 1e-12:
            continue
        At = float(np.interp(k, th_k[okt], th_A[okt]))
        big = abs(At) >= a_floor
        rows.append({"shell": int(md_shell[i]) if md_shell is not None else i + 1, "k": float(k),
                     "md_A": float(A), "md_A_se": float(se), "theory_A": At,
                     "difference": float(A) - At, "difference_se": float(se),
                     "ratio": float(A) / At if big else None, "ratio_se": float(se) / abs(At) if big else None,
                     "md_resolved_2se": bool(abs(A) > 2 * se),
                     "sign_agrees": bool(np.sign(A) == np.sign(At)),
                     "theory_valid": bool(valid_limit is not None and k < valid_limit)})
    return rows


def agreement(rows, a_floor=A_FLOOR):
    """One agreement number over the valid shells of compare_shells' rows (shells independent,
    MD errors only). Ratio: the least-squares scale A_MD ~ R A_th over the shells with
    |A_th| >= a_floor, R = sum(A_th A_MD / se^2) / sum(A_th^2 / se^2), se_R = sum(A_th^2 / se^2)^-1/2;
    it is THE number ("measure" = "ratio") when at least half the valid shells have |A_th| >=
    a_floor. Otherwise the theory is ~0 there and a ratio is meaningless: the measure is the
    weighted mean difference D = sum((A_MD - A_th) / se^2) / sum(1 / se^2), se_D = sum(1/se^2)^-1/2
    (always computed) and R is None."""
    use = [r for r in rows if r["theory_valid"]]
    big = [r for r in use if r["ratio"] is not None]
    out = {"n_valid_shells": len(use), "n_ratio_shells": len(big), "a_floor": a_floor,
           "theory_A_max_abs": max((abs(r["theory_A"]) for r in use), default=None),
           "sign_agrees_valid": int(sum(r["sign_agrees"] for r in use)),
           "ratio": None, "ratio_se": None, "difference": None, "difference_se": None, "measure": None}
    if not use:
        out["note"] = "no valid shell"
        return out
    w = np.array([1.0 / r["md_A_se"] ** 2 for r in use])
    d = np.array([r["difference"] for r in use])
    out["difference"] = float((w * d).sum() / w.sum())
    out["difference_se"] = float(1.0 / math.sqrt(w.sum()))
    if big and 2 * len(big) >= len(use):
        wt = np.array([r["theory_A"] ** 2 / r["md_A_se"] ** 2 for r in big])
        out["ratio"] = float(sum(r["theory_A"] * r["md_A"] / r["md_A_se"] ** 2 for r in big) / wt.sum())
        out["ratio_se"] = float(1.0 / math.sqrt(wt.sum()))
        out["measure"] = "ratio"
        out["note"] = f"ratio over {len(big)} of {len(use)} valid shells with |A_theory| >= {a_floor:g}"
    else:
        out["measure"] = "difference"
        out["note"] = (f"theory amplitude ~0 (|A_theory| >= {a_floor:g} on {len(big)} of {len(use)} valid shells, "
                       f"max {out['theory_A_max_abs']:.2g}): a ratio is meaningless, the agreement number is "
                       "the difference A_MD - A_theory")
    return out


def _finite(x):
    return x is not None and np.isfinite(x)


def combine_agreement(nominal, seeds=(), band=(), main_is_mean=True):
    """The agreement number of one construction with its error budget. nominal: agreement() of
    the MD spectrum against the nominal theory (mu_c = the run's mean, omega block on); seeds:
    agreement() of each seed's own spectrum against it; band: agreement() of the MD against each
    band member (mu_c +- 2 SE, omega block off, ...). For the nominal's measure (R or D):
      value, se_shells (from the spectrum's per-shell A_se: block jackknife or, for a seed ensemble,
      the seed scatter), se_seeds (the std over the seed spectra, n >= 2, / sqrt(n) when the main
      spectrum is their ensemble mean, main_is_mean; as it is for one seed's spectrum), se_md = the larger
      of the two (both estimate the MD's statistical error), band [min, max] over the members and
      the nominal, error_total = hypot(se_md, half the band's width). The difference D, its se and
      band are given whatever the measure."""
    m = nominal.get("measure")
    out = {"measure": m, "note": nominal.get("note"), "n_valid_shells": nominal["n_valid_shells"]}
    for key, name in (("ratio", "R"), ("difference", "D")):
        v = nominal.get(key)
        se_sh = nominal.get(key + "_se")
        sv = [s[key] for s in seeds if _finite(s.get(key))]
        se_seeds = (float(st.mean_se(sv) if main_is_mean else np.std(sv, ddof=1)) if len(sv) >= 2 else None)
        se_md = max([x for x in (se_sh, se_seeds) if _finite(x)], default=None)
        bv = [b[key] for b in band if _finite(b.get(key))] + ([v] if _finite(v) else [])
        rng = [float(min(bv)), float(max(bv))] if bv else None
        half = 0.5 * (rng[1] - rng[0]) if rng else 0.0
        out.update({name: v, f"{name}_se_shells": se_sh, f"{name}_se_seeds": se_seeds, f"{name}_se_md": se_md,
                    f"{name}_band": rng, f"{name}_band_members_missing": sum(1 for b in band if not _finite(b.get(key))),
                    f"{name}_error_total": math.hypot(se_md, half) if _finite(se_md) else None})
    out["n_seeds"] = len(seeds)
    out["seed_scatter_of"] = ("the seed mean" if main_is_mean else "one seed") if len(seeds) >= 2 else None
    out["n_band_members"] = len(band)
    return out
