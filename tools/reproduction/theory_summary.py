#!/usr/bin/env python3
"""The theory of one MD run against its MD, as numbers (issue 24: theta0 against T, E_2 ~ 1, E_3 = E_4 ~ 1/2,
the split of Re lambda_3 = Re lambda_4, where the paper's E_1 is valid, the agreement numbers of fig3).

    /usr/bin/python3 tools/reproduction/theory_summary.py THEORY_H5 FIG3_JSON MD_POINT_JSON --out OUT.json

THEORY_H5: `sheardem theory` of the run (option B, mu_c from the run); FIG3_JSON: `sheardem-plot fig3`'s
JSON of the run against it; MD_POINT_JSON: the reproduction JSON holding the run's point (its T).
"""
import argparse
import json
import math
import os

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("theory")
    ap.add_argument("fig3")
    ap.add_argument("md", help="fig2.json (the point phi0 0.84, 2.5e-5)")
    ap.add_argument("--phi0", type=float, default=0.84)
    ap.add_argument("--rate", type=float, default=2.5e-5)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    out = {"command": "tools/reproduction/theory_summary.py " + " ".join(
        os.path.relpath(p) for p in (a.theory, a.fig3, a.md))}
    with h5py.File(a.theory, "r") as f:
        c = f["coefficients"].attrs
        v = f["validity"].attrs
        out["theta0"] = float(c["theta0"])
        out["mode1_slowest"] = bool(int(c["mode1_slowest"]))
        tau = f["relaxation/tau"][()]
        out["tau_at_dk"] = [float(x) for x in tau[0]]
        out["eps"] = float(c["eps"])
        out["k_exceptional"] = float(v["k_exceptional"])
        out["max_eps_a"] = float(v["max_eps_a"])
        deck = f.attrs["deck"]
        out["mu_c_line"] = [ln for ln in deck.splitlines() if ln.startswith("mu_c")]
        kx, ky = f["spectra/kx"][()], f["spectra/ky"][()]
        K = np.hypot(*np.meshgrid(kx, ky, indexing="ij"))
        m = (K > 0) & (K < 0.5)
        out["paper_E_at_k_below_half"] = {n: {"mean": float(f[f"spectra/{n}"][()][m].mean()),
                                               "min": float(f[f"spectra/{n}"][()][m].min()),
                                               "max": float(f[f"spectra/{n}"][()][m].max())}
                                          for n in ("E1", "E2", "E3", "E4")}
        r = f["relaxation"]
        k, li = r["k"][()], r["lambda_im"][()]
        pair = np.abs(li[:, 2]) > 1e-12 * np.abs(r["lambda_re"][()][:, 2])
        out["lambda34_complex_pair_up_to_k"] = float(k[pair].max()) if pair.any() else float("nan")
        out["lambda34_real_from_k"] = float(k[~pair].min()) if (~pair).any() else float("nan")
        out["relaxation_k_spacing"] = float(k[1] - k[0])
    md = None
    for p in json.load(open(a.md))["points"]:
        if math.isclose(p["phi0"], a.phi0) and math.isclose(p["rate"], a.rate):
            md = p
    if md is not None:
        T = md["observables"]["T"]
        out["md_T"] = T
        out["md_T_over_theta0"] = T["mean"] / out["theta0"]
        out["md_large_band"] = md["bands"]["large"]
    f3 = json.load(open(a.fig3))
    keep = ("construction", "closure", "measure", "note", "n_valid_shells", "R", "R_se_md", "R_band", "R_error_total",
            "D", "D_se_md", "D_band", "D_error_total", "validity")
    out["agreement"] = [{k: c.get(k) for k in keep if k in c} for c in f3.get("agreement", [])]
    out["summary"] = f3.get("summary")
    json.dump(out, open(a.out, "w"), indent=1, default=float)
    print(f"wrote {a.out}: theta0 {out['theta0']:.3g}, MD T {out.get('md_T', {}).get('mean', float('nan')):.3g} "
          f"(ratio {out.get('md_T_over_theta0', float('nan')):.3g}); k* {out['k_exceptional']:.4f}; "
          f"E2 {out['paper_E_at_k_below_half']['E2']['mean']:.4f}, E3 {out['paper_E_at_k_below_half']['E3']['mean']:.4f}")


if __name__ == "__main__":
    main()
