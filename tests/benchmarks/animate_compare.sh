#!/usr/bin/env bash
# phasespace animate against matplotlib's FuncAnimation for the same animations: 120 frames at
# 512 x 512 of one forward Euler orbit growing (animation-1.toml) and of 100 (animation-100.toml),
# written as a GIF, an MP4 and PNG frames. Whole process, best of 3 for phasespace (start-up:
# GL context and shaders, and the simulation included; the font atlas is baked at build time);
# matplotlib's time is that of anim.save() alone.
#   bash tests/benchmarks/animate_compare.sh [build/release]
# (ONLY_1080P=1: the 1080p60 rows alone; WRITERS="frames mp4": those writers for them;
# BASELINE=other/build/release: that build's 1080p60 figures too, measured in turn with this
# one's under the same load, against the same matplotlib run)
# Needs python3-matplotlib and ffmpeg (apt-get install python3-matplotlib ffmpeg).
# 2026-12-14, load 0.6-1.5, medians of 3 runs, one orbit: GIF 3.4 ms/frame (18x), MP4 10.8 ms
# (4.1x), PNG frames 4.4 ms (11.3x; /usr/bin/time of the frames run 0.52 s, against 0.65 s for
# the build before the build-time font atlas and the own PNG writer); 100 orbits: 26x, 11.7x,
# 19.3x.
# 2026-12-22, 1080p60 (ONLY_1080P=1, BASELINE= the build before frames drew only what changed),
# 3 runs at load 1.2-7.0: MP4 9.8-13.6 ms/frame (9.0-13.0x; baseline 13.4-16.3 ms, 6.8-9.5x),
# PNG frames 4.3-11.4 ms (19.6-35.5x), GIF 4.2-9.7 ms (30.2-47.2x).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build/release}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
frames=120

best_ms() {
  local best=1000000000000000
  for _ in 1 2 3; do
    rm -rf "$out/anim"
    local t0 t1
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }  # a failed run is no time
    t1=$(date +%s%N)
    best=$(( (t1 - t0) < best ? (t1 - t0) : best ))
  done
  echo $(( best / 1000000 ))
}

echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
# 1080p60: euler-spirals-animation.toml's three panels at 1920 x 1080, 60 fps, 600 frames (10 s
# of video over sim.duration = 5: the orbits grow in every frame); matplotlib draws the same
# (matplotlib_animation.py --orbits 0). The goal: >= 60 frames/s whole process.
spirals=(animate "$root/assets/scenes/euler-spirals-animation.toml" --set figure.width=1920
  --set figure.height=1080 --set animation.fps=60 --set animation.frames=600
  --set sim.duration=5 -q)
for writer in ${WRITERS:-frames mp4 gif}; do
  case $writer in
    gif) args=(-o "$out/anim.gif") ;;
    mp4) args=(-o "$out/anim.mp4") ;;
    frames) args=(-o "$out/anim" --format frames) ;;
  esac
  ms=$(best_ms "$build/bin/phasespace" "${spirals[@]}" "${args[@]}")
  base=0
  [ -n "${BASELINE:-}" ] && base=$(best_ms "$BASELINE/bin/phasespace" "${spirals[@]}" "${args[@]}")
  mpl=$(/usr/bin/python3 "$root/tests/benchmarks/matplotlib_animation.py" --orbits 0 \
    --writer "$writer" | sed -E 's/.*: ([0-9.]+) ms\/frame.*/\1/')
  awk -v w="$writer" -v ms="$ms" -v mpl="$mpl" -v base="$base" 'BEGIN {
    printf "1080p60 spirals %-6s phasespace %6.1f ms/frame (%5.1f frames/s)  matplotlib %6.1f ms/frame  %5.1fx",
           w, ms / 600, 600000 / ms, mpl, mpl / (ms / 600)
    if (base > 0) printf "  (baseline %6.1f ms/frame, %5.1fx)", base / 600, mpl / (base / 600)
    printf "\n" }'
done
if [ -n "${ONLY_1080P:-}" ]; then
  echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
  exit 0
fi
for orbits in 1 100; do
  scene=$root/tests/benchmarks/animation-$orbits.toml
  for writer in gif mp4 frames; do
    case $writer in
      gif) args=(-o "$out/anim.gif") ;;
      mp4) args=(-o "$out/anim.mp4") ;;
      frames) args=(-o "$out/anim" --format frames) ;;
    esac
    ms=$(best_ms "$build/bin/phasespace" animate "$scene" "${args[@]}" -q)
    mpl=$(/usr/bin/python3 "$root/tests/benchmarks/matplotlib_animation.py" --orbits "$orbits" \
      --writer "$writer" | sed -E 's/.*: ([0-9.]+) ms\/frame.*/\1/')
    awk -v o="$orbits" -v w="$writer" -v ms="$ms" -v mpl="$mpl" -v n="$frames" 'BEGIN {
      printf "%3d orbits %-6s phasespace %6.1f ms/frame  matplotlib %6.1f ms/frame  %5.1fx\n",
             o, w, ms / n, mpl, mpl / (ms / n) }'
  done
done
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
