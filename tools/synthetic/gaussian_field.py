#!/usr/bin/python3
"""Synthetic particle data with a known velocity spectrum: the null and planted tests of the
anisotropy of E(k) (issue 11), as a LAMMPS `dump custom` text file that `sheardem spectrum` reads
(docs/spectrum.md "Inputs"; columns id x y vx vy).

    tools/synthetic/gaussian_field.py --spectrum k-2 --n 2048 --frames 20 --seed 7 --out iso.dump
    sheardem spectrum iso.dump --rate 0 --grid 32 --out iso.h5

Each frame is an independent draw: N positions uniform in the L x L box, and at them a Gaussian
random velocity field

    u_c(r) = sum_{n in H, 0 < |n| <= n_max} sigma(n) (a_cn cos k.r + b_cn sin k.r),  k = 2 pi n / L,

c = x, y independent, a, b standard normal, H the half plane (n_x > 0, or n_x = 0 < n_y), so that
<|u_c(k)|^2> ~ sigma(n)^2 = E0(|k|) (1 + A0 cos 4 theta), theta = atan2(n_y, n_x). The cut-off is
the circle |n| <= n_max (isotropic; a square |n_x|, |n_y| <= n_max would itself be anisotropic
beyond |n| = n_max). sigma is scaled so that <|u|^2> = u_rms^2. E0: flat 1, lorentzian
1 / (1 + (k / k0)^2), k-1: 1 / k, k-2: 1 / k^2 (k in 1/d_m). Random positions add a flat,
isotropic floor ~ u_rms^2 / n0 to the measured spectrum: harmless for the null test, it dilutes a
planted A0 where E0 is below it.

The box is square with L from N and phi (disks of mean diameter d_m = 1: L^2 = N pi / (4 phi)) or
--L; LE offset 0 (box line `ITEM: BOX BOUNDS xy xz yz pp pp pp` with xy = 0, or `--box
orthogonal`). Velocities have no mean flow: run `sheardem spectrum ... --rate 0`.
"""
import argparse
import math
import sys

import numpy as np

SPECTRA = ("flat", "lorentzian", "k-1", "k-2")


def modes(n_max):
    """Lattice vectors n of the half plane H with 0 < |n| <= n_max, as an [M, 2] int array."""
    r = np.arange(-n_max, n_max + 1)
    nx, ny = np.meshgrid(r, r, indexing="ij")
    nx, ny = nx.ravel(), ny.ravel()
    half = (nx > 0) | ((nx == 0) & (ny > 0))
    inside = nx ** 2 + ny ** 2 <= n_max ** 2
    m = half & inside
    return np.column_stack([nx[m], ny[m]])


def mode_variance(n, L, spectrum, a0=0.0, k0=0.5):
    """sigma(n)^2 up to a constant: E0(|k|) (1 + a0 cos 4 theta)."""
    if spectrum not in SPECTRA:
        raise ValueError(f"spectrum {spectrum!r}: one of {', '.join(SPECTRA)}")
    if not abs(a0) < 1:
        raise ValueError(f"A0 = {a0}: need |A0| < 1 (a variance cannot be negative)")
    n = np.asarray(n, float)
    k = 2 * math.pi * np.hypot(n[:, 0], n[:, 1]) / L
    th = np.arctan2(n[:, 1], n[:, 0])
    E0 = {"flat": np.ones_like(k), "lorentzian": 1.0 / (1.0 + (k / k0) ** 2),
          "k-1": 1.0 / k, "k-2": 1.0 / k ** 2}[spectrum]
    return E0 * (1.0 + a0 * np.cos(4 * th))


def box_length(n_particles, phi):
    return math.sqrt(n_particles * math.pi / (4.0 * phi))


def frames(n_particles=2048, n_frames=20, L=None, phi=0.84, spectrum="k-2", a0=0.0, k0=0.5, n_max=32,
           u_rms=1e-2, seed=1, chunk=512):
    """Yield (positions [N, 2], velocities [N, 2]) for each frame (independent draws)."""
    L = L or box_length(n_particles, phi)
    rng = np.random.default_rng(seed)
    n = modes(n_max)
    var = mode_variance(n, L, spectrum, a0, k0)
    sigma = np.sqrt(var * (u_rms ** 2 / 2.0) / var.sum())  # per component <u_c^2> = u_rms^2 / 2
    k = 2 * math.pi * n / L
    for _ in range(n_frames):
        pos = rng.uniform(0.0, L, (n_particles, 2))
        ab = rng.standard_normal((4, len(n))) * sigma  # a_x, b_x, a_y, b_y
        vel = np.empty((n_particles, 2))
        for i in range(0, n_particles, chunk):
            ph = pos[i:i + chunk] @ k.T
            c, s = np.cos(ph), np.sin(ph)
            vel[i:i + chunk, 0] = c @ ab[0] + s @ ab[1]
            vel[i:i + chunk, 1] = c @ ab[2] + s @ ab[3]
        yield pos, vel


def write_dump(fh, frame_iter, L, box="tilted", step0=0, dstep=1000):
    for f, (pos, vel) in enumerate(frame_iter):
        n = len(pos)
        fh.write(f"ITEM: TIMESTEP\n{step0 + f * dstep}\nITEM: NUMBER OF ATOMS\n{n}\n")
        if box == "tilted":
            fh.write(f"ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 {L!r} 0\n0 {L!r} 0\n-0.5 0.5 0\n")
        else:
            fh.write(f"ITEM: BOX BOUNDS pp pp pp\n0 {L!r}\n0 {L!r}\n-0.5 0.5\n")
        fh.write("ITEM: ATOMS id x y vx vy\n")
        rows = np.column_stack([np.arange(1, n + 1), pos, vel])
        np.savetxt(fh, rows, fmt=["%d", "%.12g", "%.12g", "%.12g", "%.12g"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spectrum", choices=SPECTRA, default="k-2", help="isotropic E0(|k|) (default k-2)")
    ap.add_argument("--a0", type=float, default=0.0, help="planted cos 4 theta amplitude A0 (default 0)")
    ap.add_argument("--k0", type=float, default=0.5, help="Lorentzian width (1/d_m, default 0.5)")
    ap.add_argument("--n", type=int, default=2048, help="particles per frame (default 2048)")
    ap.add_argument("--frames", type=int, default=20, help="independent frames (default 20)")
    ap.add_argument("--phi", type=float, default=0.84, help="sets L^2 = N pi / (4 phi) (default 0.84)")
    ap.add_argument("--L", type=float, help="box length (overrides --phi)")
    ap.add_argument("--n-max", type=int, default=32, help="modes with |n| <= n_max (default 32)")
    ap.add_argument("--u-rms", type=float, default=1e-2, help="rms |u| (default 0.01)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--box", choices=("tilted", "orthogonal"), default="tilted",
                    help="box line with xy = 0 (default) or orthogonal")
    ap.add_argument("--out", required=True, help="dump file ('-': stdout)")
    a = ap.parse_args(argv)
    if a.n < 1 or a.frames < 1 or a.n_max < 1:
        ap.error("--n, --frames and --n-max must be >= 1")
    L = a.L or box_length(a.n, a.phi)
    try:
        it = frames(a.n, a.frames, L, a.phi, a.spectrum, a.a0, a.k0, a.n_max, a.u_rms, a.seed)
        if a.out == "-":
            write_dump(sys.stdout, it, L, a.box)
        else:
            with open(a.out, "w") as fh:
                write_dump(fh, it, L, a.box)
    except ValueError as e:
        ap.error(str(e))
    print(f"gaussian_field: {a.frames} frames of N = {a.n}, L = {L:.4g}, E0 = {a.spectrum}, A0 = {a.a0:g}, "
          f"{len(modes(a.n_max))} modes |n| <= {a.n_max}, seed {a.seed} -> {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
