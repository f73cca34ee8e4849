#!/usr/bin/env bash
# A golden run of 100 cases of 1024x1024 PNGs in one process against 100 `odiff` processes on
# the same pairs (issue 18's speed target: >= 3x), for identical pairs and for pairs with 5 % of
# the pixels differing. Prints the wall and CPU time of each, with the load average.
#
#   tests/benchmarks/golden_vs_odiff.sh [PHASESPACE] [WORK_DIR]
#
# PHASESPACE: default build/release/bin/phasespace. WORK_DIR: default build/golden-vs-odiff.
# odiff: $ODIFF, else `odiff` on PATH, else the native binary of the odiff-bin npm package in
# build/odiff (`npm install --prefix build/odiff odiff-bin`: odiff-bin 4 ships a prebuilt
# linux-x64 binary as the optional package @odiff/linux-x64) or in build/compare-peers/npm
# (tests/benchmarks/compare_peers.sh); without one the odiff half is skipped (odiff is not a
# Debian package). The images are made with /usr/bin/python3
# (numpy, PIL): a smooth 1024x1024 RGBA picture, and a copy with 5 % of its pixels changed.
# Each case is a command case (a `cp` of the pair's second image), as a tool's screenshot is.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
phasespace=$(realpath "${1:-$root/build/release/bin/phasespace}")
work=$(realpath -m "${2:-$root/build/golden-vs-odiff}")
[ -x "$phasespace" ] || { echo "golden_vs_odiff: no phasespace binary at $phasespace" >&2; exit 2; }
odiff=${ODIFF:-$(command -v odiff || true)}
if [ -z "$odiff" ] && [ ! -d "$root/build/odiff/node_modules/odiff-bin" ] && command -v npm >/dev/null; then
  # odiff-bin 4.5.0 was measured (2026-12-22); its postinstall needs nothing but node
  mkdir -p "$root/build/odiff"
  npm install --prefix "$root/build/odiff" --silent --no-audit --no-fund odiff-bin@4 >/dev/null 2>&1 ||
    echo "golden_vs_odiff: npm install odiff-bin failed" >&2
fi
for npm_dir in "$root/build/odiff" "$root/build/compare-peers/npm"; do
  [ -n "$odiff" ] && break
  odiff=$(find "$npm_dir/node_modules" \( -path '*/@odiff/*/odiff' -o -name 'odiff*.exe' \) \
          -type f -perm -u+x 2>/dev/null | head -1 || true)
done
[ -n "$odiff" ] && echo "odiff: $odiff ($("$odiff" --version 2>&1 | head -1))"
mkdir -p "$work"
cd "$work"
if [ ! -f expected.png ]; then
  /usr/bin/python3 - <<'PY'
import numpy as np
from PIL import Image
n = 1024
y, x = np.mgrid[0:n, 0:n]
img = np.dstack([(x * 255 // n), (y * 255 // n), ((x + y) * 127 // n), np.full((n, n), 255)])
Image.fromarray(img.astype(np.uint8), "RGBA").save("expected.png")
Image.fromarray(img.astype(np.uint8), "RGBA").save("identical.png", compress_level=9)
rng = np.random.default_rng(1)
mask = rng.random((n, n)) < 0.05
d = img.copy()
d[mask, 0] = 255 - d[mask, 0]
Image.fromarray(d.astype(np.uint8), "RGBA").save("differing.png")
PY
fi
for kind in identical differing; do
  mkdir -p "$kind"
  {
    echo "[defaults]"
    echo "max_diff_ratio = 0.1"
    for i in $(seq -w 1 100); do
      cp -f expected.png "$kind/case$i.png"
      printf '[[case]]\nname = "case%s"\ncommand = ["cp", "%s/%s.png", "{out}"]\n' "$i" "$work" "$kind"
    done
  } > "$kind/manifest.toml"
done
# RUNS (default 3) runs of each, side by side; each line gives wall and CPU time, and the ratio
# of odiff's wall time to golden run's. JOBS: golden run's --jobs (default: the hardware threads).
runs=${RUNS:-3}
jobs=${JOBS:-0}
wall() { /usr/bin/time -f "%e %U %S" "$@" 2>&1 >/dev/null | tail -1; }
echo "load before: $(uptime)"
for kind in identical differing; do
  for run in $(seq "$runs"); do
    read -r gw gu gs < <(wall "$phasespace" golden run "$kind/manifest.toml" --jobs "$jobs" \
      --report "$work/report-$kind")
    line="$kind run $run: golden run (100 cases, one process, --jobs $jobs): $gw s wall, $gu+$gs s CPU"
    if [ -n "$odiff" ]; then
      read -r ow ou os < <(wall bash -c "for i in \$(seq 100); do \
        '$odiff' --aa '$work/expected.png' '$work/$kind.png' '$work/odiff-diff.png' >/dev/null || true; done")
      line+="; 100 odiff processes: $ow s wall, $ou+$os s CPU; $(awk -v o="$ow" -v g="$gw" 'BEGIN { printf "%.2fx", o / g }')"
    else
      line+="; odiff not found (set ODIFF, or run compare_peers.sh once): skipped"
    fi
    echo "$line ($(uptime | sed 's/.*load/load/'))"
  done
done
echo "load after: $(uptime)"
