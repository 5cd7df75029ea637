"""Readers for sheardem's documented HDF5 files (and nothing else).

Snapshot: docs/output-format.md (format "sheardem-snapshot", version 1).
Spectrum: docs/spectrum.md (format "sheardem-spectrum", version 2: the stage's unbiased anisotropy,
          per shell and per band of k d_m; version 1 files are refused, their anisotropy is the
          biased ratio; version 2 files written before the bands load with the bands NaN and a note).
Theory:   docs/theory.md (format "sheardem-theory", version 1; recognised by its root attribute
          stage = "theory", which the files written before the format attribute carry too).
Sweep:    docs/plots.md (format "sheardem-sweep": parameters, point_dirs, /points/values).
"""
import glob
import math
import os
import re
import tomllib

import h5py
import numpy as np

KNOWN_VERSIONS = {"sheardem-snapshot": 1, "sheardem-spectrum": 2, "sheardem-timeseries": 1,
                  "sheardem-sweep": 2}  # sweep v2 adds /runs/*: read as v1


class InputError(Exception):
    """A file that is not what the command needs (message names the file and the reason)."""


def _attr_str(v):
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.shape == ():
        return _attr_str(v[()])
    return str(v)


def _attr_float(attrs, name, default=None):
    if name not in attrs:
        return default
    v = np.asarray(attrs[name]).reshape(-1)
    return float(v[0])


def check_format(f, path, want):
    fmt = _attr_str(f.attrs.get("format", ""))
    if fmt != want:
        raise InputError(f"{path}: root attribute format is '{fmt}', expected '{want}'")
    ver = int(np.asarray(f.attrs.get("format_version", 1)).reshape(-1)[0])
    if ver > KNOWN_VERSIONS.get(want, 1):
        raise InputError(f"{path}: format_version {ver} of {want} is newer than this reader "
                         f"knows ({KNOWN_VERSIONS.get(want, 1)})")
    return ver


def parse_deck(text):
    """The resolved deck (TOML string) as a dict; {} when absent or unreadable."""
    if not text:
        return {}
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return {}


def deck_value(deck, section, key, default=None):
    sec = deck.get(section, {})
    return sec.get(key, default) if isinstance(sec, dict) else default


# ---------------------------------------------------------------------------------------------
# snapshots

class Snapshot:
    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            check_format(f, path, "sheardem-snapshot")
            try:
                p = f["particles"]
                self.position = p["position"][:, :2]
                self.velocity = p["nonaffine_velocity"][:, :2]
                self.diameter = p["diameter"][:]
                self.species = p["species"][:]
            except KeyError as e:
                raise InputError(f"{path}: missing dataset {e}") from None
            self.strain = _attr_float(f.attrs, "strain", float("nan"))
            self.time = _attr_float(f.attrs, "time", float("nan"))
            self.step = int(np.asarray(f.attrs.get("step", -1)).reshape(-1)[0])
            self.box_length = _attr_float(f.attrs, "box_length")
            self.le_offset = _attr_float(f.attrs, "lees_edwards_offset", 0.0)
            self.n = int(np.asarray(f.attrs.get("n_particles", len(self.diameter))).reshape(-1)[0])
            self.deck = parse_deck(_attr_str(f.attrs.get("deck", "")))
        if self.box_length is None:
            raise InputError(f"{path}: no box_length attribute")
        self.rate = deck_value(self.deck, "shear", "rate")
        self.phi = deck_value(self.deck, "system", "phi")


def snapshot_files(arg):
    """A run directory (its snapshot_*.h5 in strain order) or a snapshot file."""
    if os.path.isdir(arg):
        files = sorted(glob.glob(os.path.join(arg, "snapshot_*.h5")))
        files = [p for p in files if not p.endswith(".tmp")]
        if not files:
            raise InputError(f"{arg}: no snapshot_*.h5 in this directory")
        return files
    if not os.path.exists(arg):
        raise InputError(f"{arg}: no such file or directory")
    return [arg]


def load_snapshots(args, strains=None, last_only=False):
    """Snapshots of the given files/run dirs. strains: keep the snapshot nearest each value per
    run dir. last_only: the last snapshot (highest strain) of each run dir."""
    out = []
    for a in args:
        snaps = [Snapshot(p) for p in snapshot_files(a)]
        snaps.sort(key=lambda s: s.strain)
        if os.path.isdir(a) and strains:
            pick = []
            for g in strains:
                s = min(snaps, key=lambda s: abs(s.strain - g))
                if s not in pick:
                    pick.append(s)
            snaps = pick
        elif os.path.isdir(a) and last_only:
            snaps = snaps[-1:]
        out.extend(snaps)
    return out


# ---------------------------------------------------------------------------------------------
# spectrum

def _scalar(f, name):
    return float(np.asarray(f[name][()]).reshape(-1)[0])


BANDS = ("box", "large", "meso", "grain")  # /anisotropy/bands/<name> (docs/spectrum.md)
HEADLINE_BAND = "large"  # k d_m < e0 (0.5): the paper's quadrupole; every verdict is its
BAND_FIELDS = ("A", "A_se", "A_se_fit", "A_se_jackknife", "systematic")
NO_BANDS = ("no /anisotropy/bands in the file (written before the per-band anisotropy): the band "
            "indices are NaN; re-run sheardem spectrum (or the run) with a current sheardem")
NO_LENGTH = "no /anisotropy/length in the file (written before the anisotropy length): k_half is NaN"
GRAIN_WEIGHTED = "grain-weighted index, shells j >= 3"  # /anisotropy_index: never the headline


def _missing_band():
    """A band the file does not have (an older file): NaN numbers, no shells, missing = True."""
    nan = float("nan")
    d = {k: nan for k in BAND_FIELDS}
    d.update(k_min=nan, k_max=nan, shell_first=None, shell_last=None, shells=None, missing=True)
    return d


def read_band(g, name):
    """One /anisotropy/bands/<name> group of spectrum.h5: A, A_se (quoted: the larger of fit and
    jackknife), A_se_fit, A_se_jackknife, systematic (knot spacing), k_min, k_max (1/d_m), its
    shells (shell_first, shell_last, shells "1-9" or "none": then A is NaN). KeyError if absent."""
    where = f"/anisotropy/bands/{name}"
    if name not in g:
        raise KeyError(where)
    b = g[name]
    for k in BAND_FIELDS:
        if k not in b:
            raise KeyError(f"{where}/{k}")
    for k in ("k_min", "k_max", "shell_first", "shell_last", "shells"):
        if k not in b.attrs:
            raise KeyError(f"{where}@{k}")
    d = {k: _scalar(b, k) for k in BAND_FIELDS}
    d.update(k_min=_attr_float(b.attrs, "k_min"), k_max=_attr_float(b.attrs, "k_max"),
             shell_first=int(_attr_float(b.attrs, "shell_first")), shell_last=int(_attr_float(b.attrs, "shell_last")),
             shells=_attr_str(b.attrs["shells"]), missing=False)
    return d


def read_bands(f):
    """{name: band} for the four bands, and a note (None, or why they are NaN: an older file)."""
    if "anisotropy/bands" not in f:
        return {n: _missing_band() for n in BANDS}, NO_BANDS
    return {n: read_band(f["anisotropy/bands"], n) for n in BANDS}, None


def read_length(f):
    """The anisotropy length /anisotropy/length (k_half, k_half_se, k_half_systematic) and a note."""
    keys = ("k_half", "k_half_se", "k_half_systematic")
    if "anisotropy/length" not in f:
        return {k: float("nan") for k in keys}, NO_LENGTH
    for k in keys:
        if k not in f["anisotropy/length"]:
            raise KeyError(f"/anisotropy/length/{k}")
    return {k: _scalar(f["anisotropy/length"], k) for k in keys}, None


SPECTRUM_V1 = ("written by an older sheardem (spectrum format_version 1: its anisotropy is the "
               "lattice-biased ratio 2<E cos4t>/<E> with errors that ignore time correlation): "
               "re-run sheardem spectrum (or the run) with a current sheardem")


class Spectrum:
    """A spectrum.h5 of format_version 2 (docs/spectrum.md). The anisotropy numbers are the
    spectrum stage's (C++): this reader computes none. Version 1 files are refused (SPECTRUM_V1)."""

    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            if check_format(f, path, "sheardem-spectrum") < 2:
                raise InputError(f"{path}: {SPECTRUM_V1}")
            a = f.attrs
            try:
                self.kx = f["grid/kx"][:]
                self.ky = f["grid/ky"][:]
                self.E = f["map/E"][:]
                self.E_se = f["map/E_se"][:]
                self.shell_k = f["shells/k"][:]
                self.shell_count = f["shells/count"][:]
                self.shell_E = f["shells/E"][:]
                self.shell_E_se = f["shells/E_se"][:]
                # the old per-shell ratio, biased on the lattice: kept only as `legacy`
                self.shell_A_legacy = f["shells/anisotropy_legacy"][:]
                self.shell_A_legacy_se = f["shells/anisotropy_legacy_se"][:]
                # the grain-weighted index over shells j >= 3 (89 % of its weight at k d_m > 1):
                # quoted under that name, never the headline (the large band is)
                self.A_j3 = _scalar(f, "anisotropy_index")
                self.A_j3_se = _scalar(f, "anisotropy_index_se")
                g = f["anisotropy"]
                self.aniso = {k: g[k][:] for k in ("shell", "k", "A", "A_se", "A_se_fit", "A_se_jackknife")}
                for k in ("index_j1", "index_j1_se", "index_j3", "index_j3_se", "index_j3_h07",
                          "index_j3_h14", "systematic", "cross_check_index", "cross_check_index_se",
                          "legacy_index", "legacy_index_se"):
                    self.aniso[k] = _scalar(g, k)
                self.aniso["method"] = _attr_str(g.attrs["method"])
                self.aniso["knot_spacing"] = _attr_float(g.attrs, "knot_spacing")
                self.aniso["n_bins"] = int(_attr_float(g.attrs, "n_bins"))
                self.aniso["converged"] = bool(int(_attr_float(g.attrs, "converged")))
                self.errors = {k: _scalar(f, f"errors/{k}") for k in
                               ("tau_int", "n_effective", "n_blocks", "block_length", "blocks_long_enough")}
                # the bands (the headline: large) and the anisotropy length; NaN + note when absent
                self.bands, self.bands_note = read_bands(f)
                self.length, self.length_note = read_length(f)
            except KeyError as e:
                raise InputError(f"{path}: missing dataset or attribute {e} (docs/spectrum.md, "
                                 "format_version 2 layout)") from None
            self.n_particles = int(np.asarray(a.get("n_particles", -1)).reshape(-1)[0])
            self.box_length = _attr_float(a, "box_length")
            self.n_samples = int(np.asarray(a.get("n_samples", 0)).reshape(-1)[0])
            self.strain_min = _attr_float(a, "strain_min", -1.0)
            self.strain_max = _attr_float(a, "strain_max", -1.0)
            self.source = _attr_str(a.get("source", ""))
            self.method = _attr_str(a.get("method", ""))
            # phi0 and the rate: attributes if a writer adds them (not in docs/spectrum.md today)
            self.phi = _attr_float(a, "phi", _attr_float(a, "phi0"))
            self.rate = _attr_float(a, "rate", _attr_float(a, "shear_rate"))
            self.n_seeds = int(np.asarray(a.get("n_seeds", 0)).reshape(-1)[0]) or None
        self.systematic_j3 = self.aniso["systematic"]
        self.large = self.bands[HEADLINE_BAND]
        self.k_half = self.length["k_half"]
        self.k_half_se = self.length["k_half_se"]
        self.label_source = "attributes" if (self.phi is not None and self.rate is not None) else None

    def anisotropy_summary(self):
        """The stage's numbers every figure JSON and check quotes (one dict), in this order: the
        per-shell A(k) (`shells`, the primary output), the bands (`bands`; `headline` = the large
        band, the one every verdict reads), the anisotropy length, the grain-weighted j >= 3 index
        under that name, then the error bookkeeping. The flat keys anisotropy_index(_se),
        shells_used, systematic, index_j1/j3* are that grain-weighted index and its relatives, kept
        for older readers (`flat_keys` says so)."""
        a, e = self.aniso, self.errors
        L = self.large
        return {"shells": {"j": a["shell"], "k": a["k"], "A": a["A"], "A_se": a["A_se"],
                           "A_se_fit": a["A_se_fit"], "A_se_jackknife": a["A_se_jackknife"]},
                "bands": {n: dict(b) for n, b in self.bands.items()}, "bands_note": self.bands_note,
                "headline": {"band": HEADLINE_BAND, "A": L["A"], "A_se": L["A_se"], "systematic": L["systematic"],
                             "k_min": L["k_min"], "k_max": L["k_max"], "shells": L["shells"]},
                "anisotropy_length": dict(self.length, note=self.length_note),
                "grain_weighted_index_j3": {"label": GRAIN_WEIGHTED + " (not the headline, no verdict)",
                                            "A": self.A_j3, "A_se": self.A_j3_se,
                                            "systematic": self.systematic_j3},
                "flat_keys": "anisotropy_index, anisotropy_index_se, shells_used, systematic, index_j1*, "
                             "index_j3*: the " + GRAIN_WEIGHTED + " and its relatives (older readers); "
                             "the headline and every verdict: bands.large",
                "anisotropy_index": self.A_j3, "anisotropy_index_se": self.A_j3_se,
                "shells_used": "j >= 3", "systematic": self.systematic_j3,
                "index_j1": a["index_j1"], "index_j1_se": a["index_j1_se"],
                "index_j3": a["index_j3"], "index_j3_se": a["index_j3_se"],
                "index_j3_h07": a["index_j3_h07"], "index_j3_h14": a["index_j3_h14"],
                "cross_check_index": a["cross_check_index"], "cross_check_index_se": a["cross_check_index_se"],
                "legacy_index_biased": a["legacy_index"], "legacy_index_biased_se": a["legacy_index_se"],
                "method": a["method"], "knot_spacing": a["knot_spacing"], "converged": a["converged"],
                "tau_int_samples": e["tau_int"], "n_effective": e["n_effective"],
                "n_blocks": e["n_blocks"], "block_length_samples": e["block_length"],
                "blocks_long_enough": bool(e["blocks_long_enough"] >= 0.5),
                "n_samples": self.n_samples, "n_seeds": self.n_seeds,
                "se_over": "seeds" if self.n_seeds else "block jackknife / fit residual (larger)"}

    def error_note(self):
        """One line on how honest the se is: seeds, or tau_int, n_eff and the block length."""
        e = self.errors
        if self.n_seeds:
            return f"se over {self.n_seeds} seeds"
        s = (f"tau_int = {e['tau_int']:.3g} samples, n_eff = {e['n_effective']:.3g} of {self.n_samples}, "
             f"{int(e['n_blocks'])} blocks of {e['block_length']:.3g} samples")
        if e["blocks_long_enough"] < 0.5:
            s += " (WARNING: blocks shorter than 5 tau_int, the jackknife se may be too small)"
        return s


def params_from_resolved_deck(spec):
    """phi0, rate from deck.resolved.toml beside an in-situ spectrum.h5 (docs: README output list)."""
    p = os.path.join(os.path.dirname(os.path.abspath(spec.path)), "deck.resolved.toml")
    if not os.path.exists(p):
        return None, None
    try:
        with open(p, "rb") as fh:
            d = tomllib.load(fh)
    except (OSError, tomllib.TOMLDecodeError):
        return None, None
    return deck_value(d, "system", "phi"), deck_value(d, "shear", "rate")


_NUM = r"([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)"


def params_from_name(path):
    """phi and rate from a file or directory name like phi0.84_rate2.5e-5 (best effort)."""
    s = os.path.abspath(path)
    phi = re.search(r"phi0?[_=-]?" + _NUM, s)
    rate = re.search(r"(?:rate|gdot|gammadot|eps)[_=-]?" + _NUM, s)
    return (float(phi.group(1)) if phi else None), (float(rate.group(1)) if rate else None)


def label_spectrum(spec, sweep_params=None):
    """Fill spec.phi, spec.rate and spec.label_source: attributes, sweep index, resolved deck
    beside the file, file name, in that order."""
    if spec.label_source:
        return spec
    sp = sweep_params or {}
    phi = sp.get("system.phi", sp.get("theory.phi0"))
    rate = sp.get("shear.rate", sp.get("theory.eps"))
    if phi is not None or rate is not None:
        spec.phi = spec.phi if spec.phi is not None else phi
        spec.rate = spec.rate if spec.rate is not None else rate
        spec.label_source = "sweep index"
    if spec.phi is None or spec.rate is None:
        phi, rate = params_from_resolved_deck(spec)
        if phi is not None or rate is not None:
            spec.phi = spec.phi if spec.phi is not None else phi
            spec.rate = spec.rate if spec.rate is not None else rate
            spec.label_source = spec.label_source or "deck.resolved.toml"
    if spec.phi is None or spec.rate is None:
        phi, rate = params_from_name(spec.path)
        spec.phi = spec.phi if spec.phi is not None else phi
        spec.rate = spec.rate if spec.rate is not None else rate
        spec.label_source = spec.label_source or "file name"
    return spec


# ---------------------------------------------------------------------------------------------
# sweep

class Sweep:
    def __init__(self, sweepdir):
        path = os.path.join(sweepdir, "sweep.h5")
        if not os.path.exists(path):
            raise InputError(f"{sweepdir}: no sweep.h5 in this directory")
        self.path = path
        with h5py.File(path, "r") as f:
            check_format(f, path, "sheardem-sweep")
            self.parameters = [s.strip() for s in _attr_str(f.attrs["parameters"]).split(",") if s.strip()]
            self.point_dirs = [s.strip() for s in _attr_str(f.attrs["point_dirs"]).split(",") if s.strip()]
            self.values = np.atleast_2d(f["points/values"][:])
        if self.values.shape != (len(self.point_dirs), len(self.parameters)):
            raise InputError(f"{path}: /points/values has shape {self.values.shape}, expected "
                             f"({len(self.point_dirs)}, {len(self.parameters)}) from point_dirs and parameters")
        self.dir = sweepdir

    def points(self):
        """[(spectrum path, {parameter: value})] for every point with a spectrum.h5."""
        out = []
        for i, d in enumerate(self.point_dirs):
            p = os.path.join(self.dir, d, "spectrum.h5")
            out.append((p, {k: float(self.values[i, j]) for j, k in enumerate(self.parameters)}))
        return out


# ---------------------------------------------------------------------------------------------
# theory

class Theory:
    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            stage = _attr_str(f.attrs.get("stage", ""))
            if stage != "theory":
                raise InputError(f"{path}: root attribute stage is '{stage}', expected 'theory' "
                                 "(docs/theory.md)")
            try:
                self.kx = f["spectra/kx"][:]
                self.ky = f["spectra/ky"][:]
                # docs/theory.md: (ky rows) x (kx columns); transpose to [kx][ky] like spectrum.h5
                self.E = {l: f[f"spectra/E{l}"][:].T for l in (1, 2, 3, 4)}
                self.k = f["relaxation/k"][:]
                self.dk = _attr_float(f["relaxation/k"].attrs, "dk")
                self.lambda_re = f["relaxation/lambda_re"][:]
                self.lambda_im = f["relaxation/lambda_im"][:]
                self.tau = f["relaxation/tau"][:]
                self.small_k_re = f["relaxation/small_k_re"][:] if "relaxation/small_k_re" in f else None
                self.tau_small_k = f["relaxation/tau_small_k"][:] if "relaxation/tau_small_k" in f else None
            except KeyError as e:
                raise InputError(f"{path}: missing dataset {e} (docs/theory.md layout)") from None
            c = f["coefficients"].attrs if "coefficients" in f else {}
            self.coefficients = {k: float(np.asarray(c[k]).reshape(-1)[0]) for k in c}
            cl = f["closure"].attrs if "closure" in f else {}
            self.closure = {k: (_attr_str(cl[k]) if isinstance(cl[k], (str, bytes)) else
                                float(np.asarray(cl[k]).reshape(-1)[0])) for k in cl}
            # "deck" (one name in every file); theory.h5 files written before held "resolved_deck"
            self.deck = parse_deck(_attr_str(f.attrs.get("deck", f.attrs.get("resolved_deck", ""))))
            # issue 12: where first order holds (attributes of /validity; absent in older files)
            v = f["validity"].attrs if "validity" in f else None
            self.validity = None if v is None else {
                k: _attr_float(v, k) for k in ("k_exceptional", "P", "max_eps_a") if k in v}
            # the consistent constructions, when the file has them: /exact/E1 (docs/theory.md: one
            # [ny][nx] map per mode), or an [4][nx][ny] stack /exact/E
            self.exact_E1_map = "/exact/E1" if "exact/E1" in f else None
            self.exact_E = self.exact_E1_map is not None or "exact/E" in f
            self.fluctuation_E = "fluctuation/E" in f
            if self.exact_E:
                self.exact_E1 = f["exact/E1"][:].T if self.exact_E1_map else f["exact/E"][0]
            self.fluctuation_map = f["fluctuation/E"][:].T if self.fluctuation_E else None
            self.E_equipartition = (_attr_float(f["fluctuation"].attrs, "E_equipartition")
                                    if self.fluctuation_E else None)
            # the operator of /exact and /fluctuation: full L (omega block on, also older files) or L0 + eps L1
            ob = None
            for g in ("exact", "fluctuation"):
                if g in f and "omega_block" in f[g].attrs:
                    ob = bool(int(np.asarray(f[g].attrs["omega_block"]).reshape(-1)[0]))
            self.omega_block = True if ob is None else ob
        if self.dk is None and len(self.kx) > 1:
            self.dk = float(self.kx[1] - self.kx[0])
        self.box_length = 2 * math.pi / self.dk if self.dk else None
        self.phi0 = self.coefficients.get("phi0")
        self.kinetic = self.closure.get("kinetic")
        self.mu_c = self.closure.get("mu_c")
        self.mu_c_shift_se = self.closure.get("mu_c_shift_se", 0.0)
        self.eps = self.coefficients.get("eps")
