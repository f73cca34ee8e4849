#!/usr/bin/env bash
# Whole-process speed of `phasespace compare` against odiff and pixelmatch on 2048x2048 pairs
# (assets/docs/compare.md, "Speed"): medians of RUNS runs of wall and CPU (user + sys) time,
# decoding included, with the load average before and after.
#
#   tests/benchmarks/compare_peers.sh [PHASESPACE] [PAIRS_DIR]
#
# PHASESPACE: the binary (default build/release/bin/phasespace). PAIRS_DIR (default
# build/compare-peers): expected.png, identical.png (the same pixels, another file) and
# differing.png; missing ones are made there: expected and differing are the orbits figure of
# tests/benchmarks/orbits-1000x1000.toml rendered at 2048x2048 with dt 0.002 and 0.0022
# (phasespace's own PNGs: no row filter, libdeflate level 1), and their *-pngjs.png copies are
# re-encoded by pngjs with its adaptive row filters and zlib level 6, as other tools write PNGs.
# The peers come from npm into PEERS_DIR (default build/compare-peers/npm): odiff-bin (its
# native binary, run directly, with --aa as pixelmatch's anti-aliasing detection) and
# pixelmatch 7 (its CLI under node). RUNS defaults to 5.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
phasespace=$(realpath "${1:-$root/build/release/bin/phasespace}")
pairs=$(realpath -m "${2:-$root/build/compare-peers}")
peers=$(realpath -m "${PEERS_DIR:-$pairs/npm}")
runs=${RUNS:-5}
[ -x "$phasespace" ] || { echo "compare_peers: no phasespace binary at $phasespace" >&2; exit 2; }
command -v node >/dev/null || { echo "compare_peers: node is needed for the peers" >&2; exit 2; }
mkdir -p "$pairs" "$peers"

if [ ! -d "$peers/node_modules/pixelmatch" ] || [ ! -d "$peers/node_modules/odiff-bin" ]; then
  echo "compare_peers: installing odiff-bin and pixelmatch@7 into $peers" >&2
  (cd "$peers" && npm install --no-audit --no-fund odiff-bin pixelmatch@7 pngjs >&2)
fi
odiff=$(cd "$peers" && node -e 'process.stdout.write(require(`@odiff/${process.platform}-${process.arch}`))')
pixelmatch="$peers/node_modules/pixelmatch/bin/pixelmatch"

scene="$root/tests/benchmarks/orbits-1000x1000.toml"
render() {  # render DT OUT
  [ -f "$2" ] || "$phasespace" render "$scene" --width 2048 --height 2048 --set "sim.dt=$1" \
    -o "$2" >/dev/null
}
render 0.002 "$pairs/expected.png"
render 0.0022 "$pairs/differing.png"
[ -f "$pairs/identical.png" ] || cp "$pairs/expected.png" "$pairs/identical.png"
for name in expected identical differing; do
  out="$pairs/$name-pngjs.png"
  [ -f "$out" ] || (cd "$peers" && node --input-type=module -e '
    import fs from "fs"; import {PNG} from "pngjs";
    const [src, dst] = process.argv.slice(1);
    const png = PNG.sync.read(fs.readFileSync(src));
    fs.writeFileSync(dst, PNG.sync.write(png, {filterType: -1, deflateLevel: 6}));
  ' "$pairs/$name.png" "$out")
done

# median of the numbers on stdin
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

# time_it COMMAND...: "wall / CPU" medians over $runs runs (exit codes 0, 1, 22, 66: match/differs)
time_it() {
  local walls=() cpus=() t
  for ((i = 0; i < runs; i++)); do
    /usr/bin/time -o "$pairs/time.txt" -f "%e %U %S" "$@" >/dev/null 2>&1 || true
    t=$(tail -n 1 "$pairs/time.txt")
    walls+=("$(echo "$t" | awk '{ print $1 }')")
    cpus+=("$(echo "$t" | awk '{ printf "%.2f", $2 + $3 }')")
  done
  printf "%.2f s / %.2f s" "$(printf '%s\n' "${walls[@]}" | median)" \
    "$(printf '%s\n' "${cpus[@]}" | median)"
}

diff_out="$pairs/diff-out.png"
row() {  # row LABEL SUFFIX
  local e="$pairs/expected$2.png" i="$pairs/identical$2.png" d="$pairs/differing$2.png"
  echo "| \`phasespace compare\` | $1 | $(time_it "$phasespace" compare "$e" "$i") | $(time_it "$phasespace" compare "$e" "$d") | $(time_it "$phasespace" compare "$e" "$d" --diff "$diff_out") |"
  echo "| \`odiff --aa\` $("$odiff" --version 2>&1 | grep -o '[0-9][0-9.]*' | head -n 1) | $1 | $(time_it "$odiff" --aa "$e" "$i") | $(time_it "$odiff" --aa "$e" "$d") | $(time_it "$odiff" --aa "$e" "$d" "$diff_out") |"
  echo "| \`pixelmatch\` $(node -p "require('$peers/node_modules/pixelmatch/package.json').version") (node $(node --version)) | $1 | $(time_it node "$pixelmatch" "$e" "$i") | $(time_it node "$pixelmatch" "$e" "$d") | $(time_it node "$pixelmatch" "$e" "$d" "$diff_out") |"
}

echo "2048x2048 pairs in $pairs; medians of $runs runs, wall / CPU (user + sys); $(nproc) cores"
echo "differing pair: $("$phasespace" compare "$pairs/expected.png" "$pairs/differing.png" | sed -n 's/^ *differing *//p')"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| command | PNGs | identical: wall / CPU | differing: wall / CPU | differing + diff PNG: wall / CPU |"
echo "|---|---|---|---|---|"
row "phasespace's" ""
row "pngjs re-encoded" "-pngjs"
echo
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
