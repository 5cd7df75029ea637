"""The spectrum stage's anisotropy estimator for maps that are not spectrum files (theory maps),
through `sheardem anisotropy FILE.h5 --map M --kx KX --ky KY` (one JSON object on stdout; exit 2
on bad input). The plot tool has no estimator of its own: every anisotropy it shows or judges
comes from the C++ stage (docs/plots.md).

The binary: $SHEARDEM_BIN, else build/openmp/bin/sheardem of the repository root.
"""
import json
import os
import subprocess
import tempfile

import h5py
import numpy as np

from .h5io import InputError

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__)))))


def binary():
    b = os.environ.get("SHEARDEM_BIN") or os.path.join(REPO, "build", "openmp", "bin", "sheardem")
    if not os.path.isfile(b) or not os.access(b, os.X_OK):
        raise InputError(f"no sheardem binary at {b} (set SHEARDEM_BIN or build the openmp preset): "
                         "the anisotropy of theory maps comes from `sheardem anisotropy`")
    return b


def _floats(d, key):
    return float(d[key]) if d.get(key) is not None else float("nan")


BAND_NAMES = ("box", "large", "meso", "grain")


def _bands(d):
    """The "bands" object of `sheardem anisotropy` as {name: {"A", "A_se", "systematic", "k_min",
    "k_max", "shells": [first, last]}}; None when the binary prints none (an older sheardem)."""
    b = d.get("bands")
    if b is None:
        return None
    return {n: {"A": _floats(b[n], "A"), "A_se": _floats(b[n], "A_se"), "systematic": _floats(b[n], "systematic"),
                "k_min": _floats(b[n], "k_min"), "k_max": _floats(b[n], "k_max"),
                "shells": [int(x) for x in b[n]["shells"]]} for n in BAND_NAMES}


def anisotropy_of_map(path, map_name, kx="/spectra/kx", ky="/spectra/ky"):
    """Per-shell A_j (+ se), the bands and the indices of one 2D map of an HDF5 file, from the C++
    stage. Returns {"shells": {"j", "k", "A", "A_se"} (numpy arrays), "bands" ({name: ...}, None
    from an older binary), "k_half", "k_half_systematic" (NaN when absent), "index_j1": (A, se),
    "index_j3": (A, se) (the grain-weighted j >= 3 index), "systematic", "cross_check": (A, se),
    "converged", "map"}."""
    cmd = [binary(), "anisotropy", path, "--map", map_name, "--kx", kx, "--ky", ky]
    try:
        # Kokkos prints an OMP_PROC_BIND advice on stdout when it is unset: keep stdout the JSON
        env = dict(os.environ, OMP_PROC_BIND=os.environ.get("OMP_PROC_BIND", "false"))
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise InputError(f"{' '.join(cmd)}: {e}") from None
    if r.returncode != 0:
        msg = (r.stderr or r.stdout).strip().splitlines()
        raise InputError(f"{' '.join(cmd)} exited {r.returncode}: {msg[-1] if msg else '(no message)'}")
    try:
        d = json.loads(r.stdout)
        sh = d["shells"]
        out = {"map": d.get("map", map_name), "file": d.get("file", path),
               "shells": {k: np.array([float(s[k]) if s.get(k) is not None else np.nan for s in sh])
                          for k in ("j", "k", "A", "A_se")},
               "bands": _bands(d), "k_half": _floats(d, "k_half"),
               "k_half_systematic": _floats(d, "k_half_systematic"),
               "index_j1": (_floats(d["index_j1"], "A"), _floats(d["index_j1"], "se")),
               "index_j3": (_floats(d["index_j3"], "A"), _floats(d["index_j3"], "se")),
               "systematic": float(d["systematic"]) if d.get("systematic") is not None else float("nan"),
               "cross_check": (_floats(d.get("cross_check") or {}, "A"), _floats(d.get("cross_check") or {}, "se")),
               "converged": bool(d["converged"])}
    except (ValueError, KeyError, TypeError) as e:
        raise InputError(f"{' '.join(cmd)}: output is not the documented JSON ({e!r}): "
                         f"{r.stdout[:200]!r}") from None
    return out


def anisotropy_of_array(kx, ky, M):
    """The same for a map held in memory (e.g. one slice of /exact/E): written to a temporary
    HDF5 file as /map, /kx, /ky ([kx][ky]; cos 4 theta is symmetric under kx <-> ky, so the
    orientation does not change A)."""
    with tempfile.TemporaryDirectory(prefix="sheardem-plot-") as d:
        p = os.path.join(d, "map.h5")
        with h5py.File(p, "w") as f:
            f["map"] = np.asarray(M, dtype=float)
            f["kx"] = np.asarray(kx, dtype=float)
            f["ky"] = np.asarray(ky, dtype=float)
        out = anisotropy_of_map(p, "/map", "/kx", "/ky")
    out["file"] = "(in memory)"
    return out
