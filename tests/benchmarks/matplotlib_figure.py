#!/usr/bin/env python3
"""The matplotlib baseline for phasespace's figure benchmark: 1000 orbits x 1000 points drawn
antialiased as one LineCollection on a 1024 x 1024 Agg canvas and saved as PNG.

    /usr/bin/python3 tests/benchmarks/matplotlib_figure.py          # warm process, per figure
    /usr/bin/python3 tests/benchmarks/matplotlib_figure.py --once   # one figure (whole process)

Needs Debian's python3-matplotlib and python3-numpy (apt-get install python3-matplotlib).
The orbits are the same family phasespace_bench draws (Figure/1000x1000): forward-Euler-like
spirals of 1000 springs, k from 50 to 200.
"""
import io
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

ORBITS, POINTS, SIZE = 1000, 1000, 1024


def orbits():
    t = np.linspace(0.0, 2.0, POINTS)
    k = np.linspace(50.0, 200.0, ORBITS)[:, None]
    w = np.sqrt(k)
    growth = np.exp(0.25 * t)[None, :]
    q = growth * np.cos(w * t)
    v = -growth * w * np.sin(w * t)
    return np.stack([q, v], axis=-1)


def figure(segments):
    fig = plt.figure(figsize=(SIZE / 100, SIZE / 100), dpi=100)
    ax = fig.add_axes([0.08, 0.08, 0.9, 0.9])
    lc = LineCollection(segments, linewidths=1.44, antialiased=True, colors="#D55E00")
    ax.add_collection(lc)
    ax.set_xlim(-2, 2)
    ax.set_ylim(-25, 25)
    ax.set_xlabel("position q [m]")
    ax.set_ylabel("velocity [m/s]")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return buf.getbuffer().nbytes


def main():
    segments = orbits()
    if "--once" in sys.argv:
        figure(segments)
        return
    figure(segments)  # warm up
    times = []
    for _ in range(5):
        start = time.perf_counter()
        figure(segments)
        times.append(time.perf_counter() - start)
    print(f"matplotlib {matplotlib.__version__}: {min(times):.3f} s min, "
          f"{sorted(times)[len(times) // 2]:.3f} s median per figure "
          f"({ORBITS} orbits x {POINTS} points, {SIZE}x{SIZE}, Agg, PNG)")


if __name__ == "__main__":
    main()
