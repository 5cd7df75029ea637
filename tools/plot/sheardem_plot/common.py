"""Output helpers shared by the figures: paths, JSON without NaN, number formatting."""
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({"font.size": 10, "axes.titlesize": 10, "axes.labelsize": 10,
                     "legend.fontsize": 8, "figure.dpi": 100, "savefig.dpi": 150,
                     "mathtext.fontset": "cm"})

KXD = r"$k_x d_\mathrm{m}$"
KYD = r"$k_y d_\mathrm{m}$"
KD = r"$k d_\mathrm{m}$"


def out_paths(out, first_input, default_name):
    """PNG and JSON paths: --out FILE.png, else default_name in the first input's directory."""
    if out:
        png = out if out.lower().endswith(".png") else out + ".png"
    else:
        base = first_input if os.path.isdir(first_input) else os.path.dirname(os.path.abspath(first_input))
        png = os.path.join(base, default_name)
    d = os.path.dirname(os.path.abspath(png))
    os.makedirs(d, exist_ok=True)
    return png, png[:-4] + ".json"


def clean(o):
    """JSON-safe copy: NaN/inf -> None, numpy -> python."""
    if isinstance(o, dict):
        return {str(k): clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [clean(v) for v in o]
    if isinstance(o, np.ndarray):
        return clean(o.tolist())
    if isinstance(o, (np.floating, float)):
        f = float(o)
        return f if math.isfinite(f) else None
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, np.bool_):
        return bool(o)
    return o


def save(fig, png, data, verdict):
    data = dict(data)
    data["verdict"] = verdict
    data["png"] = os.path.abspath(png)
    fig.savefig(png, bbox_inches="tight")
    plt.close(fig)
    js = png[:-4] + ".json"
    with open(js, "w") as fh:
        json.dump(clean(data), fh, indent=1)
    return js


def sci_tex(x, digits=2):
    """2.5e-05 -> '2.5\\times10^{-5}' (for mathtext)."""
    if x is None or not np.isfinite(x):
        return "?"
    if x == 0:
        return "0"
    e = int(math.floor(math.log10(abs(x))))
    m = x / 10 ** e
    ms = f"{m:.{digits}g}"
    if ms in ("10",):
        ms, e = "1", e + 1
    if -2 <= e <= 2:
        return f"{x:.{max(digits, 1) + max(0, -e)}g}"
    return (ms + r"\times" if ms != "1" else "") + f"10^{{{e}}}"


def pm(a, s, digits=2):
    """'0.123 +- 0.045' with the value rounded to the error's first significant digits."""
    if a is None or not np.isfinite(a):
        return "nan"
    if s is None or not np.isfinite(s) or s <= 0:
        return f"{a:.3g}"
    d = max(0, -int(math.floor(math.log10(s))) + digits - 1)
    return f"{a:.{d}f} ± {s:.{d}f}"


def fmt_param(name, v):
    if v is None:
        return f"{name} = ?"
    return f"{name} = {v:g}"


def band_text(v):
    """'large k d_m<0.5: A = 0.43 ± 0.04, present' for a band verdict (analysis.band_verdict)."""
    return f"{v['label']}: A = {pm(v['A'], v['se'])}, {v['verdict']}"
