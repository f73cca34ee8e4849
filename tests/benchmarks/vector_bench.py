#!/usr/bin/python3
"""Vector export of the five-schemes figure: `phasespace render five-schemes.toml -o x.pdf`
(whole process: scene, simulation, layout, cairo PDF) against matplotlib's savefig("x.pdf") of
the same figure (the five schemes' orbits, numpy-stepped, in five panels with the exact orbit
dashed), and the ensemble figure's PDF. Prints the best of N runs of each; not run by ctest.

    tests/benchmarks/vector_bench.py [--phasespace build/release/bin/phasespace] [--runs 5]
"""
import argparse
import pathlib
import subprocess
import tempfile
import time

import numpy as np


def best(fn, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def orbits(dt=0.01, duration=3.0, k=100.0, m=1.0, q0=1.0):
    w2 = k / m
    n = int(round(duration / dt))
    A = np.array([[0.0, 1.0], [-w2, 0.0]])  # d(q, v)/dt
    I = np.eye(2)
    steps = {
        "Forward Euler": I + dt * A,
        "Heun (RK2)": I + dt * A + (dt * A) @ (dt * A) / 2,
        "RK4": sum(np.linalg.matrix_power(dt * A, j) / f for j, f in enumerate([1, 1, 2, 6, 24])),
        "Backward Euler": np.linalg.inv(I - dt * A),
        "Symplectic Euler": np.array([[1 - dt * dt * w2, dt], [-dt * w2, 1.0]]),
    }
    out = {}
    for name, M in steps.items():
        y = np.empty((n + 1, 2))
        y[0] = (q0, 0.0)
        for i in range(n):
            y[i + 1] = M @ y[i]
        out[name] = y
    return out


def main():
    root = pathlib.Path(__file__).resolve().parents[2]
    ap = argparse.ArgumentParser()
    ap.add_argument("--phasespace", default=str(root / "build/release/bin/phasespace"))
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    scenes = root / "assets/scenes"
    with tempfile.TemporaryDirectory() as d:
        out = pathlib.Path(d)
        ours = best(lambda: subprocess.run([a.phasespace, "render", scenes / "five-schemes.toml",
                                            "-o", out / "p.pdf"], check=True,
                                           capture_output=True), a.runs)
        ens = best(lambda: subprocess.run([a.phasespace, "render", scenes / "ensemble.toml", "-o",
                                           out / "e.pdf"], check=True, capture_output=True),
                   max(1, a.runs // 2))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        data = orbits()
        t = np.linspace(0, 2 * np.pi, 400)

        def mpl():
            fig, axes = plt.subplots(1, 5, figsize=(20, 6.67))
            for ax, (name, y) in zip(axes, data.items()):
                ax.plot(np.cos(t), -10 * np.sin(t), "k--", lw=1)
                ax.plot(y[:, 0], y[:, 1], lw=2)
                ax.plot([1], [0], "o", mfc="none")
                ax.set_title(name)
                ax.set_xlabel("position q [m]")
                ax.set_ylabel(r"velocity $\dot q$ [m/s]")
                ax.set_xlim(-1.45, 1.45)
                ax.set_ylim(-14.5, 14.5)
                ax.grid(True)
            fig.suptitle("Five time integrators on one spring")
            fig.savefig(out / "m.pdf")
            plt.close(fig)

        mpl()  # warm: imports, font cache
        theirs = best(mpl, a.runs)
        print(f"phasespace render five-schemes.toml -o x.pdf  {ours * 1000:8.1f} ms "
              f"({(out / 'p.pdf').stat().st_size} bytes, whole process)")
        print(f"matplotlib figure + savefig('x.pdf')          {theirs * 1000:8.1f} ms "
              f"({(out / 'm.pdf').stat().st_size} bytes, warm, in process)")
        print(f"ratio                                         {theirs / ours:8.2f} x")
        print(f"phasespace render ensemble.toml -o x.pdf      {ens * 1000:8.1f} ms "
              f"({(out / 'e.pdf').stat().st_size} bytes)")


if __name__ == "__main__":
    main()
