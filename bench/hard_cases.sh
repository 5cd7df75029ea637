#!/usr/bin/env bash
# Stability on hard cases (docs/performance.md): each case a short run of the quick scene at N = 1024
# with one setting pushed to its limit; prints what the code did (exit status, the finish line, the
# energy-budget residual relative to the shear work, or the error message).
#   bench/hard_cases.sh [BUILD_DIR]     (~10 s on 1 core)
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${1:-$here/build/openmp}/bin/sheardem
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
base=(--set system.n_particles=1024 --set 'output.snapshot_strains=[]' --set spectrum.enabled=false --quiet)
run_case() {
  local name=$1; shift
  local log=$out/$name.log
  OMP_NUM_THREADS=1 OMP_PROC_BIND=false "$bin" run "$here/inputs/quick.toml" --out "$out/$name" "${base[@]}" "$@" >"$log" 2>&1
  local rc=$?
  printf '\n## %s  (%s)  exit %d\n' "$name" "$*" "$rc"
  if [ $rc -eq 0 ]; then
    grep -E "^initial state|^run finished|pressure / k_n|granular temperature|coordination|energy budget" "$log" | sed 's/^/  /'
  else
    grep -v "^Kokkos::OpenMP\|^  In general\|^  For " "$log" | tail -3 | sed 's/^/  /'
  fi
}
# dt_max = 1.3163770984868262 for these constants (set by the tangential mode; until 2026-12-22 the
# bound ignored the tangential dashpot and was 1.867, and these cases used dt = 1.7, 1.9 and 1.6)
run_case dt_near_bound   --set run.dt=1.2 --set run.strain=0.5           # 0.91 dt_max
run_case dt_above_bound  --set run.dt=1.4 --set run.strain=0.5           # > dt_max = 1.316: refused
run_case dt_large_fast   --set run.dt=1.1 --set shear.rate=0.025 --set run.strain=2   # 0.84 dt_max
run_case phi_0.70        --set system.phi=0.70 --set run.dt=0.1 --set run.strain=1
run_case phi_0.90        --set system.phi=0.90 --set run.dt=0.1 --set run.strain=0.5
run_case phi_0.95        --set system.phi=0.95 --set run.dt=0.1 --set run.strain=0.2
run_case very_slow       --set shear.rate=2.5e-7 --set run.dt=0.4 --set run.strain=2e-4
run_case very_fast       --set shear.rate=0.25 --set run.dt=0.04 --set run.strain=2
run_case huge_strain     --set shear.rate=0.025 --set run.dt=0.4 --set run.strain=100
