#!/usr/bin/env python3
"""The matplotlib baseline for phasespace's animation benchmark (animate_compare.sh): the
animations of animation-1.toml and animation-100.toml drawn with FuncAnimation and saved with
matplotlib's own writers: PillowWriter (GIF), FFMpegWriter (MP4, H.264 yuv420p) and PNG frames
(savefig per frame through a minimal MovieWriter).

    /usr/bin/python3 tests/benchmarks/matplotlib_animation.py [--orbits 1|100] [--writer gif|mp4|frames|all]

Needs Debian's python3-matplotlib, python3-numpy, python3-pil and ffmpeg. Prints seconds per
frame for each writer (120 frames, 512 x 512 px; --orbits 0: the 1080p60 case of
euler-spirals-animation.toml, 600 frames 1920 x 1080).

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


SPIRAL_FRAMES, SPIRAL_FPS, SPIRAL_DT, SPIRAL_STEPS, SPIRAL_TIME_SCALE = 600, 60, 0.01, 500, 0.5


def spiral_runs():
    """Forward, backward and symplectic Euler at k = 100, m = 1, dt = 0.01 from (1, 0)."""
    runs = []
    for scheme in ["forward", "backward", "symplectic"]:
        q = np.empty(SPIRAL_STEPS + 1)
        v = np.empty_like(q)
        q[0], v[0] = 1.0, 0.0
        h, k = SPIRAL_DT, 100.0
        for n in range(SPIRAL_STEPS):
            if scheme == "forward":
                q[n + 1], v[n + 1] = q[n] + h * v[n], v[n] - h * k * q[n]
            elif scheme == "backward":  # (1 + h^2 k) v' = v - h k q, q' = q + h v'
                v[n + 1] = (v[n] - h * k * q[n]) / (1 + h * h * k)
                q[n + 1] = q[n] + h * v[n + 1]
            else:
                v[n + 1] = v[n] - h * k * q[n]
                q[n + 1] = q[n] + h * v[n + 1]
        runs.append((scheme, q, v))
    return runs


def make_spirals_animation():
    """euler-spirals-animation.toml at 1920 x 1080, 60 fps, 600 frames, sim.duration 5: three
    phase panels (title, axes labels, grid, the dashed exact orbit), each run's orbit growing
    with a marker at its current state, a figure title and subtitle."""
    fig, axes = plt.subplots(1, 3, figsize=(19.2, 10.8), dpi=100)
    fig.suptitle("Three Euler schemes", x=0.02, ha="left", fontsize=26)
    fig.text(0.02, 0.90, "$\\omega\\Delta t$ = 0.1 for 5 s (8.0 periods); dashed: the exact orbit",
             fontsize=16)
    a = np.linspace(0, 2 * np.pi, 721)
    lines, dots = [], []
    colours = ["#D55E00", "#0072B2", "#009E73"]
    runs = spiral_runs()
    for ax, (scheme, _, _), colour in zip(axes, runs, colours):
        ax.set_title(f"{scheme} Euler")
        ax.set_xlim(-3, 3)
        ax.set_ylim(-30, 30)
        ax.set_xlabel("position q [m]")
        ax.set_ylabel("velocity $\\dot{q}$ [m/s]")
        ax.grid(True, color="#e6e6e6")
        ax.plot(np.cos(a), -10 * np.sin(a), "--", color="black", lw=1.5)
        (line,) = ax.plot([], [], color=colour, lw=2.2)
        lines.append(line)
        dots.append(ax.scatter([], [], s=60, color=colour, edgecolors="black", zorder=3))

    def update(k):
        t = min(k / SPIRAL_FPS * SPIRAL_TIME_SCALE, SPIRAL_STEPS * SPIRAL_DT)
        n = round(t / SPIRAL_DT)
        for (_, q, v), line, dot in zip(runs, lines, dots):
            line.set_data(q[: n + 1], v[: n + 1])
            dot.set_offsets(np.column_stack([q[n], v[n]]))
        return ()

    return fig, animation.FuncAnimation(fig, update, frames=SPIRAL_FRAMES, blit=False)


def run(orbits, writer, out):
    fig, anim = make_spirals_animation() if orbits == 0 else make_animation(orbits)
    fps = SPIRAL_FPS if orbits == 0 else FPS
    writers = {
        "gif": (lambda: animation.PillowWriter(fps=fps), "a.gif"),
        "mp4": (lambda: animation.FFMpegWriter(fps=fps, codec="libx264",
                                               extra_args=["-pix_fmt", "yuv420p"]), "a.mp4"),
        "frames": (lambda: PngFrames(fps=fps), "frames"),
    }
    make, name = writers[writer]
    start = time.perf_counter()
    anim.save(os.path.join(out, name), writer=make(), dpi=100)
    secs = time.perf_counter() - start
    plt.close(fig)
    return secs


def main():
    parser = argparse.ArgumentParser()
    # 0: the 1080p60 case, euler-spirals-animation.toml's three panels (600 frames 1920 x 1080)
    parser.add_argument("--orbits", type=int, default=1, choices=[0, 1, 100])
    parser.add_argument("--writer", default="all", choices=["gif", "mp4", "frames", "all"])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as out:
        for writer in ["gif", "mp4", "frames"] if args.writer == "all" else [args.writer]:
            secs = run(args.orbits, writer, out)
            frames, size = (SPIRAL_FRAMES, "1920x1080") if args.orbits == 0 else (
                FRAMES, f"{SIZE}x{SIZE}")
            print(f"matplotlib {matplotlib.__version__} {writer:6s} {args.orbits:3d} orbits: "
                  f"{secs / frames * 1000:.1f} ms/frame ({frames} frames {size}, "
                  f"{secs:.2f} s)")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
