#!/usr/bin/env python3
"""manifest.json of a pack (scripts/gpu-pack): what was built, from what, and what it weighs.

    manifest.py PACK --backend B --arch A --kokkos PREFIX --build BUILD_DIR --repo REPO

Standard library only (the node's side reads it with plain python3)."""
import argparse
import json
import os
import re
import subprocess
import sys

LIMIT_MIB = 60


def sh(*cmd, cwd=None):
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def cache(build, key):
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            for line in f:
                if line.startswith(key + ":"):
                    return line.split("=", 1)[1].strip()
    except OSError:
        pass
    return ""


def kokkos_version(prefix):
    for lib in ("lib", "lib64"):
        p = os.path.join(prefix, lib, "cmake", "Kokkos", "KokkosConfigVersion.cmake")
        if os.path.exists(p):
            m = re.search(r'set\(PACKAGE_VERSION "([^"]+)"\)', open(p).read())
            if m:
                return m.group(1)
    return "unknown"


def glibc_needed(paths):
    best = (0,)
    for p in paths:
        for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", sh("objdump", "-T", p)):
            best = max(best, tuple(int(x) for x in v.split(".")))
    return ".".join(map(str, best)) if best != (0,) else "unknown"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pack")
    ap.add_argument("--backend", required=True)
    ap.add_argument("--arch", default="")
    ap.add_argument("--kokkos", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--repo", required=True)
    a = ap.parse_args()
    files, total = {}, 0
    for root, _, names in os.walk(a.pack):
        for n in sorted(names):
            p = os.path.join(root, n)
            rel = os.path.relpath(p, a.pack)
            if rel == "manifest.json":
                continue
            files[rel] = os.path.getsize(p)
            total += files[rel]
    elves = [os.path.join(a.pack, r) for r in files if r.startswith(("bin/", "lib/"))]
    nvcc = sh("nvcc", "--version").splitlines()
    sheardem = os.path.join(a.pack, "bin", "sheardem")
    m = {
        "format": "sheardem-gpu-pack",
        "backend": a.backend,
        "arch": a.arch if a.backend == "cuda" else "host (no -march=native)",
        "commit": sh("git", "rev-parse", "HEAD", cwd=a.repo),
        "tree_changed": bool(sh("git", "status", "--porcelain", "--untracked-files=no", cwd=a.repo)),
        "kokkos": {"version": kokkos_version(a.kokkos), "devices": cache(a.build, "Kokkos_DEVICES") or
                   ("CUDA;OPENMP;SERIAL" if a.backend == "cuda" else "OPENMP;SERIAL")},
        "nvcc": nvcc[-1] if (nvcc and a.backend == "cuda") else None,
        "host_compiler": sh("g++", "--version").splitlines()[0] if sh("g++", "--version") else "",
        "cxx_compiler": cache(a.build, "CMAKE_CXX_COMPILER"),
        "build_type": cache(a.build, "CMAKE_BUILD_TYPE"),
        "exact_arithmetic": cache(a.build, "SHEARDEM_EXACT_ARITHMETIC"),
        "cuda_runtime": "static (no libcudart in ldd)" if a.backend == "cuda" and "libcudart" not in
        sh("ldd", sheardem) else ("n/a" if a.backend != "cuda" else "SHARED: not self-contained"),
        "glibc_needed": glibc_needed(elves),
        "needs_from_node": "glibc >= glibc_needed" + (", the NVIDIA driver (libcuda.so.1) for CUDA 13"
                                                      if a.backend == "cuda" else ""),
        "version": sh(sheardem, "--version") if a.backend != "cuda" else "(a CUDA binary: starts only on a GPU node)",
        "files": files,
        "total_bytes": total,
        "limit_bytes": LIMIT_MIB << 20,
    }
    with open(os.path.join(a.pack, "manifest.json"), "w") as f:
        json.dump(m, f, indent=1)
        f.write("\n")
    print(f"manifest: {len(files)} files, {total / 2**20:.1f} MiB (limit {LIMIT_MIB}), glibc >= {m['glibc_needed']}, "
          f"Kokkos {m['kokkos']['version']}", file=sys.stderr)
    return 0 if total <= m["limit_bytes"] else 1


if __name__ == "__main__":
    sys.exit(main())
