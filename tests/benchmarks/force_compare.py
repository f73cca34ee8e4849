#!/usr/bin/python3
"""General force laws, side by side (a benchmark, never run by ctest).

1. spring-steps/s of `phasespace simulate` on one thread: the linear kernel against each preset
   (and the Duffing law as a muParser expression), for the same scheme;
2. numpy (Debian's python3-numpy) stepping a Duffing ensemble of N = 1e6 springs with the same
   RK4 in one vectorised loop, against `phasespace simulate --force duffing -s rk4 -j 1`.

The time of a run is the time of `simulate` with STEPS steps minus the time with 0 steps (the
set-up and the CSV of the first and last samples are the same in both).

    tests/benchmarks/force_compare.py [build/release/bin/phasespace] [N] [STEPS]
"""

import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/release/bin/phasespace")
N = int(float(sys.argv[2])) if len(sys.argv) > 2 else 1_000_000
STEPS = int(sys.argv[3]) if len(sys.argv) > 3 else 50
DT = 1e-3


def simulate_seconds(args, n, steps):
    """Seconds `simulate` takes for the steps, best of two, set-up and CSV subtracted."""

    def once(s):
        cmd = [EXE, "simulate", "-j", "1", "--every", str(max(s, 1)), "-n", str(s),
               "--dt", str(DT), "-e", f"line:{n}:-1:0:1:0.5", "-o", "-"] + args
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0

    return min(once(steps) for _ in range(2)) - min(once(0) for _ in range(2))


def numpy_rk4_duffing(n, steps, k=1.0, c=0.1, beta=1.0, m=1.0):
    q = np.linspace(-1, 1, n)
    v = np.linspace(0, 0.5, n)

    def acc(q, v):
        return (-k * q - c * v - beta * q**3) / m

    t0 = time.perf_counter()
    for _ in range(steps):
        k1v, k1q = acc(q, v), v
        v2, q2 = v + 0.5 * DT * k1v, q + 0.5 * DT * k1q
        k2v, k2q = acc(q2, v2), v2
        v3, q3 = v + 0.5 * DT * k2v, q + 0.5 * DT * k2q
        k3v, k3q = acc(q3, v3), v3
        v4, q4 = v + DT * k3v, q + DT * k3q
        k4v, k4q = acc(q4, v4), v4
        v = v + DT / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        q = q + DT / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
    return time.perf_counter() - t0, q, v


def main():
    print(f"# {os.uname().nodename}, load {os.getloadavg()[0]:.2f}, N = {N}, steps = {STEPS}")
    print("# 1. spring-steps/s on one thread (rk4 and symplectic-euler), relative to the linear kernel")
    laws = [
        ("linear", []),
        ("duffing", ["--param", "beta=1"]),
        ("pendulum", []),
        ("van-der-pol", ["--k", "1"]),
        ("morse", []),
        ("duffing+drive", ["--param", "F0=0.3", "--param", "Omega=1.2"]),
        ("expression -k*q - c*v - beta*q^3", ["--param", "beta=1"]),
    ]
    n, steps = max(N // 100, 64), STEPS * 100  # many steps: the stepping dominates
    for scheme in ["rk4", "symplectic-euler"]:
        base = None
        for name, extra in laws:
            force = name.split(" ", 1)[1] if name.startswith("expression") else name.split("+")[0]
            s = simulate_seconds(["-s", scheme, "--force", force, "--c", "0.1"] + extra, n, steps)
            rate = n * steps / s
            base = base or rate
            print(f"{scheme:18s} {name:36s} {rate / 1e6:9.1f} M spring-steps/s  {rate / base:6.1%}")
    print("# 2. RK4 on the Duffing ensemble, N springs, one core")
    t_np, q_np, _ = numpy_rk4_duffing(N, STEPS)
    t_ps = simulate_seconds(["-s", "rk4", "--force", "duffing", "--k", "1", "--c", "0.1",
                             "--param", "beta=1"], N, STEPS)
    print(f"numpy       {t_np:8.3f} s  {N * STEPS / t_np / 1e6:8.1f} M spring-steps/s")
    print(f"phasespace  {t_ps:8.3f} s  {N * STEPS / t_ps / 1e6:8.1f} M spring-steps/s")
    print(f"ratio       {t_np / t_ps:8.1f} x faster")


if __name__ == "__main__":
    main()
