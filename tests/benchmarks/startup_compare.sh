#!/usr/bin/env bash
# Start-up of a single figure, whole process: `phasespace render five-schemes.toml -o x.png`,
# best of 5, for this build and (optionally) another build (the one before, e.g. main's), and
# with Mesa's shader cache off (MESA_SHADER_CACHE_DISABLE=true) to show what the cache saves.
# The issue's target: <= 200 ms.
#   bash tests/benchmarks/startup_compare.sh [build/release] [other/build/release]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build/release}
other=${2:-}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
scene=$root/assets/scenes/five-schemes.toml

best_ms() {
  local best=1000000000000000
  for _ in 1 2 3 4 5; do
    local t0 t1
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s%N)
    best=$(( (t1 - t0) < best ? (t1 - t0) : best ))
  done
  echo $(( best / 1000000 ))
}

echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
"$build/bin/phasespace" render "$scene" -o "$out/warm.png" >/dev/null 2>&1  # fills the cache
echo "this build:            $(best_ms "$build/bin/phasespace" render "$scene" -o "$out/a.png") ms (best of 5)"
echo "this build, no cache:  $(best_ms env MESA_SHADER_CACHE_DISABLE=true "$build/bin/phasespace" render "$scene" -o "$out/b.png") ms"
if [ -n "$other" ]; then
  echo "other build:           $(best_ms "$other/bin/phasespace" render "$scene" -o "$out/c.png") ms"
  cmp -s "$out/a.png" "$out/c.png" && echo "the PNGs are identical" || echo "the PNGs DIFFER"
fi
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
