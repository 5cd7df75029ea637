#!/usr/bin/env python3
"""Make a Kokkos 4.6.x source tree build with CUDA 13 (../shared/KOKKOS.md, "If only Kokkos 4.6 is at
hand"): three CUDA runtime calls changed signature in CUDA 13 and Kokkos 4.6's nvcc_wrapper defaults
to an architecture CUDA 13 rejects. Kokkos 4.7.01 and later need none of this; the script says so and
changes nothing there.

    scripts/pack/patch-kokkos-cuda13.py KOKKOS_SOURCE_DIR [--arch sm_90]

It edits the given tree in place (a copy outside the repository: scripts/gpu-pack makes one), is
idempotent, and fails loudly when a line it expects is not there (another Kokkos version)."""
import re
import sys
from pathlib import Path

GUARD = "SHEARDEM_CUDA13_GUARD"


def version(src: Path):
    text = (src / "CMakeLists.txt").read_text()
    parts = [int(re.search(rf"set\(Kokkos_VERSION_{k} (\d+)\)", text).group(1)) for k in ("MAJOR", "MINOR", "PATCH")]
    return tuple(parts)


def replace_once(path: Path, old: str, new: str):
    text = path.read_text()
    if GUARD in text and new in text:
        return False
    if text.count(old) != 1:
        sys.exit(f"patch-kokkos-cuda13: {path}: expected exactly one '{old.strip()[:60]}...', found {text.count(old)}")
    path.write_text(text.replace(old, new))
    return True


def main():
    args = sys.argv[1:]
    if not args or args[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if args else 2
    src = Path(args[0])
    arch = args[args.index("--arch") + 1] if "--arch" in args else "sm_90"
    if not (src / "bin" / "nvcc_wrapper").is_file():
        sys.exit(f"patch-kokkos-cuda13: {src} is not a Kokkos source tree (no bin/nvcc_wrapper)")
    v = version(src)
    if v >= (4, 7, 1):
        print(f"patch-kokkos-cuda13: Kokkos {'.'.join(map(str, v))} builds with CUDA 13 as it is: nothing to do")
        return 0
    if v < (4, 6, 0):
        sys.exit(f"patch-kokkos-cuda13: Kokkos {'.'.join(map(str, v))}: only 4.6.x is known to this patch "
                 "(use >= 4.7.03 or 5.x)")
    inst = src / "core/src/Cuda/Kokkos_Cuda_Instance.hpp"
    changed = replace_once(
        inst,
        "    return cudaGraphAddDependencies(graph, from, to, numDependencies);\n",
        f"#if CUDART_VERSION >= 13000  // {GUARD}: CUDA 13 added the edge-data argument\n"
        "    return cudaGraphAddDependencies(graph, from, to, nullptr, numDependencies);\n"
        "#else\n"
        "    return cudaGraphAddDependencies(graph, from, to, numDependencies);\n"
        "#endif\n")
    changed |= replace_once(
        inst,
        "    return cudaMemPrefetchAsync(devPtr, count, dstDevice, m_stream);\n",
        f"#if CUDART_VERSION >= 13000  // {GUARD}: CUDA 13 takes a cudaMemLocation and flags\n"
        "    cudaMemLocation loc;\n"
        "    loc.type = cudaMemLocationTypeDevice;\n"
        "    loc.id   = dstDevice;\n"
        "    return cudaMemPrefetchAsync(devPtr, count, loc, 0, m_stream);\n"
        "#else\n"
        "    return cudaMemPrefetchAsync(devPtr, count, dstDevice, m_stream);\n"
        "#endif\n")
    wrapper = src / "bin/nvcc_wrapper"
    text = wrapper.read_text()
    new = re.sub(r'^default_arch="sm_\d+"', f'default_arch="{arch}"', text, count=1, flags=re.M)
    if new != text:
        wrapper.write_text(new)
        changed = True
    print(f"patch-kokkos-cuda13: Kokkos {'.'.join(map(str, v))} {'patched' if changed else 'already patched'} "
          f"(CUDA 13 guards; nvcc_wrapper default arch {arch})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
