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
