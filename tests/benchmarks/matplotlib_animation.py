#!/usr/bin/env python3
"""The matplotlib baseline for phasespace's animation benchmark (animate_compare.sh): the
animations of animation-1.toml and animation-100.toml drawn with FuncAnimation and saved with
matplotlib's own writers: PillowWriter (GIF), FFMpegWriter (MP4, H.264 yuv420p) and PNG frames
(savefig per frame through a minimal MovieWriter).

    /usr/bin/python3 tests/benchmarks/matplotlib_animation.py [--orbits 1|100] [--writer gif|mp4|frames|all]

Needs Debian's python3-matplotlib, python3-numpy, python3-pil and ffmpeg. Prints seconds per
frame for each writer (120 frames, 512 x 512 px).

The content matches phasespace's frames: forward Euler (dt = 0.002 s, 2000 steps, k = 100, or
100 springs with k from 50 to 200) from (q, v) = (1, 0); frame k shows the run up to
t = k / 30 s: the orbit so far, a marker at the current state, the running label
"t = 1.25 s", the dashed exact orbit (one spring), axes with labels, grid and a title.
"""
import argparse
import os
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

FRAMES, FPS, SIZE, DT, STEPS = 120, 30, 512, 0.002, 2000


def simulate(orbits):
    k = np.array([100.0]) if orbits == 1 else np.linspace(50.0, 200.0, orbits)
    q = np.empty((STEPS + 1, k.size))
    v = np.empty_like(q)
    q[0], v[0] = 1.0, 0.0
    for n in range(STEPS):  # forward Euler, m = 1
        v[n + 1] = v[n] - DT * k * q[n]
        q[n + 1] = q[n] + DT * v[n]
    return q, v


class PngFrames(animation.AbstractMovieWriter):
    """Numbered PNG frames, one savefig per frame (what FileMovieWriter does before ffmpeg)."""

    def setup(self, fig, outfile, dpi=None):
        super().setup(fig, outfile, dpi=dpi)
        os.makedirs(outfile, exist_ok=True)
        self._n = 0

    def grab_frame(self, **savefig_kwargs):
        self._n += 1
        self.fig.savefig(os.path.join(self.outfile, f"frame_{self._n:05d}.png"), format="png",
                         dpi=self.dpi, **savefig_kwargs)

    def finish(self):
        pass


def make_animation(orbits):
    q, v = simulate(orbits)
    fig = plt.figure(figsize=(SIZE / 100, SIZE / 100), dpi=100)
    ax = fig.add_axes([0.22, 0.17, 0.72, 0.66])
    fig.suptitle("Forward Euler" if orbits == 1 else "100 springs", x=0.02, ha="left",
                 fontsize=22)
    ax.set_xlim(-2, 2)
    ax.set_ylim(-20, 20) if orbits == 1 else ax.set_ylim(-25, 25)
    ax.set_xlabel("position q [m]")
    ax.set_ylabel("velocity $\\dot{q}$ [m/s]")
    ax.grid(True, color="#e6e6e6")
    colour = "#D55E00"
    if orbits == 1:
        a = np.linspace(0, 2 * np.pi, 721)
        ax.plot(np.cos(a), -10 * np.sin(a), "--", color="black", lw=1.5)
        (line,) = ax.plot([], [], color=colour, lw=2.2)
        lines = LineCollection([])
    else:
        line = None
        lines = LineCollection([], colors=colour, linewidths=1.0)
        ax.add_collection(lines)
    dots = ax.scatter([], [], s=60 if orbits == 1 else 12, color=colour, edgecolors="black",
                      zorder=3)
    label = ax.text(0.97, 0.96, "", transform=ax.transAxes, ha="right", va="top")

    def update(k):
        t = k / FPS
        n = round(t / DT)
        if line is not None:
            line.set_data(q[: n + 1, 0], v[: n + 1, 0])
        else:
            lines.set_segments([np.column_stack([q[: n + 1, i], v[: n + 1, i]])
                                for i in range(orbits)])
        dots.set_offsets(np.column_stack([q[n], v[n]]))
        label.set_text(f"t = {t:.2f} s")
        return ()

    return fig, animation.FuncAnimation(fig, update, frames=FRAMES, blit=False)


def run(orbits, writer, out):
    fig, anim = make_animation(orbits)
    writers = {
        "gif": (lambda: animation.PillowWriter(fps=FPS), "a.gif"),
        "mp4": (lambda: animation.FFMpegWriter(fps=FPS, codec="libx264",
                                               extra_args=["-pix_fmt", "yuv420p"]), "a.mp4"),
        "frames": (lambda: PngFrames(fps=FPS), "frames"),
    }
    make, name = writers[writer]
    start = time.perf_counter()
    anim.save(os.path.join(out, name), writer=make(), dpi=100)
    secs = time.perf_counter() - start
    plt.close(fig)
    return secs


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--orbits", type=int, default=1, choices=[1, 100])
    parser.add_argument("--writer", default="all", choices=["gif", "mp4", "frames", "all"])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as out:
        for writer in ["gif", "mp4", "frames"] if args.writer == "all" else [args.writer]:
            secs = run(args.orbits, writer, out)
            print(f"matplotlib {matplotlib.__version__} {writer:6s} {args.orbits:3d} orbits: "
                  f"{secs / FRAMES * 1000:.1f} ms/frame ({FRAMES} frames {SIZE}x{SIZE}, "
                  f"{secs:.2f} s)")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
