#!/bin/sh
# Density frames side by side with numpy: phasespace steps 10^7 springs (forward Euler, one
# step) and bins them into 1024 x 1024 (Density/fused, and the path before it, Density/frame);
# numpy's np.histogram2d bins the same states (written by the benchmark) into the same bins
# and window, best of 3, in the same run.
#   tests/benchmarks/density_compare.sh [build/release]
set -eu
build=${1:-build/release}
states=$(mktemp /tmp/density-states.XXXXXX)
trap 'rm -f "$states"' EXIT
uptime
PHASESPACE_BENCH_STATES=$states "$build/bin/phasespace_bench" \
    --benchmark_filter='Density/(frame/10000000|fused/N:10000000/steps:1/)' \
    --benchmark_repetitions=1 2>/dev/null | grep Density
/usr/bin/python3 - "$states" <<'PY'
import sys, time
import numpy as np
raw = np.fromfile(sys.argv[1], dtype='<f8')
n = raw.size // 2
q, v = raw[:n], raw[n:]
best = float('inf')
for _ in range(3):
    t = time.perf_counter()
    h, _, _ = np.histogram2d(q, v, bins=[1024, 1024], range=[[-3, 3], [-30, 30]])
    best = min(best, time.perf_counter() - t)
print(f"numpy {np.__version__} histogram2d of the same {n} states into 1024 x 1024: "
      f"{best * 1e3:.0f} ms (binning only, best of 3), {int(h.sum())} inside")
PY
uptime

# The real commands on tests/benchmarks/density-1e7.toml (10^7 springs in a disk, forward Euler,
# one step per frame, one density panel): `animate` of 1 and of 60 PNG frames, whole process,
# three runs each; a frame's cost is the difference over 59 frames (stepping, binning, the
# figure, its draw, read-back and PNG). Peak RSS from /usr/bin/time. Then numpy steps the same
# disk by the same forward Euler step and bins it with np.histogram2d into the panel's bins
# (their count from `render --density-counts` of the still), per frame, best of 3.
scene=$(dirname "$0")/density-1e7.toml
work=$(mktemp -d /tmp/density-animate.XXXXXX)
trap 'rm -f "$states"; rm -rf "$work"' EXIT
sed '/^\[animation\]/,$d' "$scene" > "$work/still.toml"
"$build/bin/phasespace" render "$work/still.toml" --set initial.n=10 \
    --density-counts "$work/counts.npy" > /dev/null
bins=$(/usr/bin/python3 -c "import numpy as np, math; print(math.isqrt(np.load('$work/counts.npy').size))")
echo "density-1e7.toml: a $bins x $bins density panel"
uptime
for run in 1 2 3; do
    for frames in 1 60; do
        rm -rf "$work/frames"
        /usr/bin/time -f "%e %M" -o "$work/time" "$build/bin/phasespace" animate "$scene" -q \
            --format frames --frames 1:$frames -o "$work/frames" > /dev/null
        read -r s kb < "$work/time"
        eval "t$frames=$s"
        echo "run $run: animate, $frames frames: $s s, peak RSS $((kb / 1024)) MiB"
    done
    /usr/bin/python3 -c "print(f'run $run: animate, one frame: {($t60 - $t1) / 59 * 1e3:.1f} ms ((60 frames - 1 frame) / 59)')"
    /usr/bin/time -f "%e %M" -o "$work/time" "$build/bin/phasespace" render "$work/still.toml" \
        -o "$work/still.png" > /dev/null 2>&1
    read -r s kb < "$work/time"
    echo "run $run: render (60 steps, the last state binned): $s s, peak RSS $((kb / 1024)) MiB"
done
/usr/bin/python3 - "$bins" <<'PY'
import sys, time
import numpy as np
bins = int(sys.argv[1])
n, dt = 10_000_000, 1 / 30
i = np.arange(n, dtype=np.float64)
r = np.sqrt((i + 0.5) / n)
a = np.pi * (3 - np.sqrt(5.0)) * i
q, v = 1 + 0.5 * r * np.cos(a), 0.5 * r * np.sin(a)  # the scene's disk, k = m = 1
best = float('inf')
for _ in range(3):
    t = time.perf_counter()
    q, v = q + dt * v, v - dt * q  # forward Euler, k/m = 1
    h, _, _ = np.histogram2d(q, v, bins=[bins, bins], range=[[-2, 2], [-2, 2]])
    best = min(best, time.perf_counter() - t)
print(f"numpy {np.__version__}: one frame of the same disk (a forward Euler step and "
      f"histogram2d into {bins} x {bins}): {best * 1e3:.0f} ms (best of 3), "
      f"{int(h.sum())} inside")
PY
uptime
