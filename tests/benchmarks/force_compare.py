#!/usr/bin/python3
"""General force laws, side by side (a benchmark, never run by ctest).

1. spring-steps/s of `phasespace simulate` on one thread, for the same scheme: the linear
   kernel, each preset (its ratio to the linear kernel: target >= 50 %), and each preset's
   formula written as an expression (its ratio to that preset: target >= 25 %);
2. numpy (Debian's python3-numpy) stepping a Duffing ensemble of N = 1e6 springs with the same
   RK4 in one vectorised loop, against `phasespace simulate --force duffing -s rk4 -j 1`
   (target >= 20x).

The time of a run is the CPU time (user + system) of `simulate` with STEPS steps minus that with
0 steps (the set-up and the CSV of the first and last samples are the same in both), and numpy's
the CPU time of its loop: CPU time, not wall time, so that the figures hold on a shared, loaded
machine (both run on one thread).

    tests/benchmarks/force_compare.py [build/release/bin/phasespace] [N] [STEPS]
"""

import os
import resource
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
    """CPU seconds `simulate` takes for the steps, best of two, set-up and CSV subtracted."""

    def once(s):
        cmd = [EXE, "simulate", "-j", "1", "--every", str(max(s, 1)), "-n", str(s),
               "--dt", str(DT), "-e", f"line:{n}:-1:0:1:0.5", "-o", "-"] + args
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        return (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)

    return min(once(steps) for _ in range(2)) - min(once(0) for _ in range(2))


def numpy_rk4_duffing(n, steps, k=1.0, c=0.1, beta=1.0, m=1.0):
    q = np.linspace(-1, 1, n)
    v = np.linspace(0, 0.5, n)

    def acc(q, v):
        return (-k * q - c * v - beta * q**3) / m

    t0 = time.process_time()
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
    return time.process_time() - t0, q, v


# (label, --force, extra flags, the preset an expression is measured against)
LAWS = [
    ("linear", "linear", [], None),
    ("duffing", "duffing", ["--param", "beta=1"], None),
    ("pendulum", "pendulum", [], None),
    ("van-der-pol", "van-der-pol", ["--k", "1"], None),
    ("morse", "morse", [], None),
    ("duffing+drive", "duffing", ["--param", "F0=0.3", "--param", "Omega=1.2"], None),
    ("expr duffing", "-k*q - c*v - beta*q^3", ["--param", "beta=1"], "duffing"),
    ("expr pendulum", "-m*g/L*sin(q) - c*v", ["--param", "g=9.81", "--param", "L=1"], "pendulum"),
    ("expr van-der-pol", "mu*(1 - q^2)*v - k*q - c*v", ["--k", "1", "--param", "mu=1"],
     "van-der-pol"),
    ("expr morse", "-2*D*a*exp(-a*q)*(1 - exp(-a*q)) - c*v",
     ["--param", "D=1", "--param", "a=1"], "morse"),
]


def main():
    print(f"# {os.uname().nodename}, load {os.getloadavg()[0]:.2f}, N = {N}, steps = {STEPS}")
    print("# 1. spring-steps/s on one thread; 'vs linear': the linear kernel of the scheme, "
          "'vs preset': the preset the expression writes out")
    n, steps = max(N // 100, 64), STEPS * 100  # many steps: the stepping dominates
    for scheme in ["rk4", "symplectic-euler"]:
        rates = {}
        print(f"{'scheme':18s} {'law':18s} {'M spring-steps/s':>17s} {'vs linear':>10s} "
              f"{'vs preset':>10s}")
        for label, force, extra, preset in LAWS:
            s = simulate_seconds(["-s", scheme, "--force", force, "--c", "0.1"] + extra, n, steps)
            rate = n * steps / s
            rates[label] = rate
            vs_preset = f"{rate / rates[preset]:10.1%}" if preset else f"{'':10s}"
            print(f"{scheme:18s} {label:18s} {rate / 1e6:17.1f} {rate / rates['linear']:10.1%} "
                  f"{vs_preset}")
    print("# 2. RK4 on the Duffing ensemble, N springs, one core")
    t_np, q_np, _ = numpy_rk4_duffing(N, STEPS)
    t_ps = simulate_seconds(["-s", "rk4", "--force", "duffing", "--k", "1", "--c", "0.1",
                             "--param", "beta=1"], N, STEPS)
    print(f"numpy       {t_np:8.3f} s  {N * STEPS / t_np / 1e6:8.1f} M spring-steps/s")
    print(f"phasespace  {t_ps:8.3f} s  {N * STEPS / t_ps / 1e6:8.1f} M spring-steps/s")
    print(f"ratio       {t_np / t_ps:8.1f} x faster (target 20x)")
    print(f"# load at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
