#!/usr/bin/env bash
# phasespace against matplotlib for one figure of 1000 orbits x 1000 points at 1024 x 1024:
# warm (per figure, in one process) and whole process (start-up included).
#   bash tests/benchmarks/figure_compare.sh [build/release]
# Needs python3-matplotlib (apt-get install python3-matplotlib).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build/release}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo "== warm process, per figure"
"$build/bin/phasespace_bench" --benchmark_filter='Figure/' --benchmark_min_time=2 2>/dev/null |
  grep Figure
/usr/bin/python3 "$root/tests/benchmarks/matplotlib_figure.py"

echo "== whole process, best of 5"
best() {
  local best=1000000000000000
  for _ in 1 2 3 4 5; do
    local t0 t1
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s%N)
    best=$(( (t1 - t0) < best ? (t1 - t0) : best ))
  done
  echo "$((best / 1000000)) ms"
}
echo "phasespace render: $(best "$build/bin/phasespace" render \
  "$root/tests/benchmarks/orbits-1000x1000.toml" -o "$out")"
echo "matplotlib:        $(best /usr/bin/python3 "$root/tests/benchmarks/matplotlib_figure.py" --once)"
