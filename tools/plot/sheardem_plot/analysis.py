"""Numbers behind the figures: the verdict on the spectrum stage's anisotropy, the theory's
range of validity, and the velocity profile u_x(y).

No anisotropy estimator lives here (docs/plots.md): A, its se and the systematic come from the
C++ spectrum stage (spectrum.h5 `/anisotropy_index`, `/anisotropy/*`) or from
`sheardem anisotropy` for theory maps (stage.py). A > 0 means E larger along the k axes than
along the diagonals (the paper's quadrupole).
"""
import math

import numpy as np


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


def spectrum_verdict(spec, nsig=3.0, a_min=0.05):
    """anisotropy_verdict on a Spectrum's index (j >= 3), systematic and convergence flag."""
    return anisotropy_verdict(spec.A, spec.A_se, nsig, a_min, spec.systematic, spec.aniso["converged"])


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
        us.append(float(ux[s].std(ddof=1) / math.sqrt(s.sum())))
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
