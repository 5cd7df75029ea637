"""Numbers behind the figures: anisotropy of E(k) maps, angular profiles on shells, the
velocity profile u_x(y), and the verdicts printed from them.

Conventions (docs/spectrum.md): theta = atan2(k_y, k_x); shell j of a map on the lattice
k = dk (a, b) holds the bins with j - 1/2 <= |(a, b)| < j + 1/2; the anisotropy of a set of bins
is A = 2 <E cos 4 theta> / <E>, so E(theta) ~ <E> (1 + A cos 4 theta) and A > 0 means E larger
along the axes than along the diagonals (the paper's quadrupole). |A| <= 2.
"""
import math

import numpy as np


def lattice_indices(kx, ky, dk):
    """Integer lattice coordinates (a, b) of every bin of a [kx][ky] map, and |(a, b)|."""
    a = np.rint(np.asarray(kx) / dk).astype(int)
    b = np.rint(np.asarray(ky) / dk).astype(int)
    A, B = np.meshgrid(a, b, indexing="ij")
    return A, B, np.hypot(A, B)


def grid_step(kx):
    kx = np.asarray(kx, dtype=float)
    d = np.diff(kx)
    return float(np.median(d[d > 0]))


def full_shells(kx, ky, dk):
    """Largest j whose shell lies entirely inside the map's grid."""
    a = np.rint(np.asarray(kx) / dk).astype(int)
    b = np.rint(np.asarray(ky) / dk).astype(int)
    return int(min(-a.min(), a.max(), -b.min(), b.max()))


def ratio_anisotropy(E, cos4, E_se=None):
    """The spectrum stage's estimator, A = 2 sum(E cos4) / sum(E), and its standard error from
    per-bin errors. On a lattice shell <cos 4 theta> != 0 (shell 1 is four points on the axes), so
    this is biased: an isotropic E gives A = 2 <cos 4 theta>_shell (2 on shell 1)."""
    E = np.asarray(E, dtype=float)
    s = E.sum()
    if not np.isfinite(s) or s == 0:
        return float("nan"), float("nan")
    A = 2.0 * float((E * cos4).sum()) / s
    if E_se is None:
        return A, float("nan")
    d = (2.0 * cos4 - A) / s
    # every bin has its mirror -k with the same E (E(-k) = E(k) bin by bin) and the same
    # cos 4 theta: the errors of a pair add coherently, so the variance is doubled
    var = 2.0 * float(((d * np.asarray(E_se, dtype=float)) ** 2).sum())
    return A, math.sqrt(var)


def set_anisotropy(E, cos4, E_se=None):
    """A of E(theta) = E0 (1 + A cos 4 theta) by least squares over a set of bins: A = beta / alpha
    of the fit E = alpha + beta cos 4 theta. Unbiased on a lattice (an isotropic E gives 0 whatever
    the bins' angles); equal to the stage's 2 <E cos 4 theta> / <E> on a full circle. NaN when the
    bins' cos 4 theta are (nearly) all equal. Standard error from per-bin errors (mirror pairs
    coherent, variance doubled)."""
    E = np.asarray(E, dtype=float)
    c = np.asarray(cos4, dtype=float)
    n = E.size
    if n < 2:
        return float("nan"), float("nan")
    cm = c.mean()
    dc = c - cm
    S = float((dc ** 2).sum())
    if S < 1e-6 * n:
        return float("nan"), float("nan")
    Em = E.mean()
    beta = float((dc * (E - Em)).sum()) / S
    alpha = Em - beta * cm
    if not np.isfinite(alpha) or alpha == 0:
        return float("nan"), float("nan")
    A = beta / alpha
    if E_se is None:
        return A, float("nan")
    dbeta = dc / S
    dalpha = 1.0 / n - cm * dc / S
    d = (dbeta * alpha - beta * dalpha) / alpha ** 2
    var = 2.0 * float(((d * np.asarray(E_se, dtype=float)) ** 2).sum())
    return A, math.sqrt(var)


def map_shells(kx, ky, E, E_se=None, dk=None, jmax=None):
    """Shells j = 1 .. jmax of a map E[kx][ky] (NaN bins, e.g. theory E_l at k = 0, left out):
    k, count, mean E, the least-squares anisotropy (+ se; set_anisotropy), the stage's ratio
    estimator on the same bins, and its lattice bias (the ratio estimator of an isotropic map with
    the same shell means). Overall: `index` = weighted mean of the shell values (weights 1/se^2,
    or count * <E> without errors), `ratio_index` = the stage's ratio of the sums over all bins,
    `ratio_index_bias` = its value for the isotropic map."""
    dk = dk or grid_step(kx)
    A_, B_, R = lattice_indices(kx, ky, dk)
    theta = np.arctan2(B_, A_)
    cos4 = np.cos(4 * theta)
    jmax = jmax or full_shells(kx, ky, dk)
    E = np.asarray(E, dtype=float)
    se = None if E_se is None else np.asarray(E_se, dtype=float)
    good = np.isfinite(E)
    keys = ("j", "k", "count", "E", "anisotropy", "anisotropy_se", "ratio", "ratio_se", "ratio_bias")
    out = {k: [] for k in keys}
    allmask = np.zeros_like(good)
    Eiso = np.full_like(E, np.nan)
    for j in range(1, jmax + 1):
        m = (R >= j - 0.5) & (R < j + 0.5) & good
        if not m.any():
            continue
        allmask |= m
        Eiso[m] = E[m].mean()
        A, Ase = set_anisotropy(E[m], cos4[m], None if se is None else se[m])
        Ar, Arse = ratio_anisotropy(E[m], cos4[m], None if se is None else se[m])
        out["j"].append(j)
        out["k"].append(j * dk)
        out["count"].append(int(m.sum()))
        out["E"].append(float(E[m].mean()))
        out["anisotropy"].append(A)
        out["anisotropy_se"].append(Ase)
        out["ratio"].append(Ar)
        out["ratio_se"].append(Arse)
        out["ratio_bias"].append(2.0 * float(cos4[m].mean()))
    a = np.array(out["anisotropy"], float)
    s_ = np.array(out["anisotropy_se"], float)
    if se is not None and np.any(np.isfinite(s_) & (s_ > 0)):
        w = np.where(np.isfinite(a) & np.isfinite(s_) & (s_ > 0), 1.0 / np.where(s_ > 0, s_, 1) ** 2, 0.0)
        out["index"] = float((w * np.nan_to_num(a)).sum() / w.sum())
        out["index_se"] = float(1.0 / math.sqrt(w.sum()))
    else:
        w = np.where(np.isfinite(a), np.array(out["count"]) * np.array(out["E"]), 0.0)
        out["index"] = float((w * np.nan_to_num(a)).sum() / w.sum()) if w.sum() else float("nan")
        out["index_se"] = float("nan")
    out["ratio_index"], out["ratio_index_se"] = ratio_anisotropy(
        E[allmask], cos4[allmask], None if se is None else se[allmask])
    out["ratio_index_bias"] = ratio_anisotropy(Eiso[allmask], cos4[allmask])[0]
    out["dk"] = dk
    return out


def angular_profile(kx, ky, E, k_lo, k_hi, nbins=8, E_se=None):
    """E(theta) / <E> on the bins with k_lo <= |k| < k_hi, in nbins angle bins over [0, pi)
    (E(-k) = E(k)), centred on theta = 0, pi/nbins, ... so the axes and diagonals are bin centres
    when nbins is a multiple of 4. Returns centres (rad), profile, its se (NaN without E_se),
    counts, and the anisotropy A (+ se) of the same bins."""
    KX, KY = np.meshgrid(np.asarray(kx, float), np.asarray(ky, float), indexing="ij")
    K = np.hypot(KX, KY)
    E = np.asarray(E, dtype=float)
    m = (K >= k_lo) & (K < k_hi) & np.isfinite(E)
    th = np.arctan2(KY[m], KX[m])
    e = E[m]
    se = None if E_se is None else np.asarray(E_se, float)[m]
    A, Ase = set_anisotropy(e, np.cos(4 * th), se)
    mean = e.mean() if e.size else float("nan")
    w = math.pi / nbins
    idx = np.floor(np.mod(th + w / 2, math.pi) / w).astype(int) % nbins
    prof = np.full(nbins, np.nan)
    prof_se = np.full(nbins, np.nan)
    counts = np.zeros(nbins, dtype=int)
    for i in range(nbins):
        s = idx == i
        counts[i] = int(s.sum())
        if counts[i]:
            prof[i] = e[s].mean() / mean
            if se is not None:
                # mirror pairs are both in the bin (theta and theta + pi fold together): coherent
                prof_se[i] = math.sqrt(2.0 * float((se[s] ** 2).sum())) / counts[i] / mean
    return {"theta": (np.arange(nbins) * w).tolist(), "profile": prof.tolist(),
            "profile_se": prof_se.tolist(), "count": counts.tolist(), "n_bins_k": int(m.sum()),
            "anisotropy": A, "anisotropy_se": Ase}


def compare_profiles(md, th):
    """Agreement of two angular profiles (dicts of angular_profile) on their common angle bins:
    harmonic ratio A_md / A_theory, Pearson correlation, chi^2 per bin with the MD errors."""
    p1 = np.asarray(md["profile"], float)
    p2 = np.asarray(th["profile"], float)
    s1 = np.asarray(md["profile_se"], float)
    ok = np.isfinite(p1) & np.isfinite(p2)
    n = int(ok.sum())
    r = float("nan")
    if n >= 3 and np.std(p1[ok]) > 0 and np.std(p2[ok]) > 0:
        r = float(np.corrcoef(p1[ok], p2[ok])[0, 1])
    chi2 = float("nan")
    okc = ok & np.isfinite(s1) & (s1 > 0)
    if okc.sum() >= 1:
        chi2 = float((((p1[okc] - p2[okc]) / s1[okc]) ** 2).mean())
    ratio = md["anisotropy"] / th["anisotropy"] if th["anisotropy"] else float("nan")
    return {"n_angle_bins": n, "harmonic_ratio": float(ratio), "correlation": r,
            "chi2_per_bin": chi2}


def anisotropy_verdict(A, se, nsig=3.0, a_min=0.05):
    """'present' if A > 0 at >= nsig standard errors; 'opposite' if A < 0 at >= nsig (E larger
    on the diagonals); 'absent' if A is bounded below a_min (A + 2 se < a_min and A - 2 se >
    -a_min); otherwise 'inconclusive' (the errors too large to tell)."""
    z = A / se if (se and np.isfinite(se) and se > 0) else float("nan")
    if not (np.isfinite(A) and np.isfinite(z)):
        v = "inconclusive"
        text = f"A = {A:.3g} with no finite standard error: inconclusive"
    elif z >= nsig:
        v = "present"
        text = f"quadrupole present (A > 0 at {z:.1f} sigma)"
    elif z <= -nsig:
        v = "opposite"
        text = f"opposite anisotropy (A < 0 at {-z:.1f} sigma: E larger along the diagonals)"
    elif abs(A) + 2 * se < a_min:
        v = "absent"
        text = f"quadrupole absent (|A| < {a_min:g} at 2 sigma; A/se = {z:.1f})"
    else:
        v = "inconclusive"
        text = f"inconclusive (A/se = {z:.1f} < {nsig:g}, and |A| + 2 se = {abs(A) + 2 * se:.3g} >= {a_min:g})"
    return {"A": float(A), "se": float(se), "z": float(z), "n_sigma": nsig, "a_min": a_min,
            "verdict": v, "text": text}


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
