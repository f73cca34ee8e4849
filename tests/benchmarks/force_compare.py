#!/usr/bin/python3
"""General force laws, side by side (a benchmark, never run by ctest).

1. spring-steps/s of `phasespace simulate` on one thread, for the same scheme: the linear
   kernel, each preset (its ratio to the linear kernel: target >= 50 %), and each preset's
   formula written as an expression (its ratio to that preset: target >= 25 %);
2. numpy (Debian's python3-numpy) stepping a Duffing ensemble of N = 1e6 springs with the same
   RK4 in one vectorised loop, against `phasespace simulate --force duffing -s rk4 -j 1`
   (target >= 20x).

In part 1 the time of a run is the CPU time (user + system) of `simulate` with STEPS steps minus
that with 0 steps (the set-up and the CSV of the first and last samples are the same in both):
CPU time, so that the ratios hold on a shared, loaded machine. Part 2 is wall time on one core:
numpy's loop runs in a child process and `simulate -j 1` runs, both pinned to CPU 0 with
`taskset -c 0` where it exists (each best of two, simulate's 0-step run subtracted); the CPU
times are printed beside. The summary at the end lists every ratio of the run.

Why the pendulum and Morse stay near 10 % and 8 % of the linear kernel (2026-12-22, counted in
the compiled hot loops, vector arithmetic and logic per pack of 8 springs and step): symplectic
Euler linear 6, duffing 11, pendulum 50, Morse ~51; RK4 linear 38, pendulum ~208, Morse ~212. A
sin within 2 ulp is a reduction by pi kept as a double-double (15), a degree-17 odd polynomial
(15) and its assembly with the reduction's tail and signs (10); exp a Cody-Waite reduction (5),
a degree-13 polynomial (24) and 2^k (5). The ratios of those counts, 12 % (symplectic Euler) and
18 % (RK4), are the floor at equal throughput; 50 % would leave the sine some 6 operations.

    tests/benchmarks/force_compare.py [build/release/bin/phasespace] [N] [STEPS]
"""

import os
import resource
import shutil
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/release/bin/phasespace")
N = int(float(sys.argv[2])) if len(sys.argv) > 2 else 1_000_000
STEPS = int(sys.argv[3]) if len(sys.argv) > 3 else 50
DT = 1e-3


PIN = ["taskset", "-c", "0"] if shutil.which("taskset") else []


def timed(cmd):
    """(wall seconds, CPU seconds) of the child process `cmd`, its output discarded."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)


def simulate_times(args, n, steps, pin=False, repeat=2):
    """(wall, CPU) seconds `simulate -j 1` takes for the steps, each the best of `repeat`, the
    set-up and CSV (a 0-step run) subtracted; pinned to CPU 0 when `pin`."""

    def best(s):
        cmd = (PIN if pin else []) + [
            EXE, "simulate", "-j", "1", "--every", str(max(s, 1)), "-n", str(s), "--dt", str(DT),
            "-e", f"line:{n}:-1:0:1:0.5", "-o", "-"] + args
        runs = [timed(cmd) for _ in range(repeat)]
        return min(r[0] for r in runs), min(r[1] for r in runs)

    full, empty = best(steps), best(0)
    return full[0] - empty[0], full[1] - empty[1]


def simulate_seconds(args, n, steps):
    """CPU seconds `simulate` takes for the steps, best of three, set-up and CSV subtracted."""
    return simulate_times(args, n, steps, repeat=3)[1]


def numpy_times(n, steps):
    """(wall, CPU) seconds of numpy's loop in a child process pinned to CPU 0, best of two."""
    cmd = PIN + [sys.executable, os.path.abspath(__file__), "--numpy-loop", str(n), str(steps)]
    runs = []
    for _ in range(2):
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split()
        runs.append((float(out[0]), float(out[1])))
    return min(r[0] for r in runs), min(r[1] for r in runs)


def numpy_rk4_duffing(n, steps, k=1.0, c=0.1, beta=1.0, m=1.0):
    q = np.linspace(-1, 1, n)
    v = np.linspace(0, 0.5, n)

    def acc(q, v):
        return (-k * q - c * v - beta * q**3) / m

    t0, w0 = time.process_time(), time.perf_counter()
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
    return time.process_time() - t0, time.perf_counter() - w0, q, v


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
    summary = []
    print(f"# {os.uname().nodename}, load {os.getloadavg()[0]:.2f}, N = {N}, steps = {STEPS}")
    print("# 1. spring-steps/s on one thread; 'vs linear': the linear kernel of the scheme, "
          "'vs preset': the preset the expression writes out")
    # many steps: the stepping dominates (2e8 spring-steps: the linear symplectic Euler kernel
    # still takes some 40 ms of them)
    n, steps = max(N // 100, 64), STEPS * 400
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
            if preset:
                summary.append(f"{scheme:18s} {label:18s} {rate / rates[preset]:7.1%} of "
                               f"{preset} (target 25 %)")
            elif label != "linear":
                summary.append(f"{scheme:18s} {label:18s} {rate / rates['linear']:7.1%} of "
                               f"linear (target 50 %)")
    pinned = "pinned to CPU 0 (taskset -c 0)" if PIN else "not pinned (no taskset)"
    print(f"# 2. RK4 on the Duffing ensemble, N springs, one thread, {pinned}")
    w_np, c_np = numpy_times(N, STEPS)
    w_ps, c_ps = simulate_times(["-s", "rk4", "--force", "duffing", "--k", "1", "--c", "0.1",
                                 "--param", "beta=1"], N, STEPS, pin=True)
    print(f"{'':12s} {'wall s':>8s} {'CPU s':>8s} {'M spring-steps/s (wall)':>24s}")
    print(f"numpy       {w_np:8.3f} {c_np:8.3f} {N * STEPS / w_np / 1e6:24.1f}")
    print(f"phasespace  {w_ps:8.3f} {c_ps:8.3f} {N * STEPS / w_ps / 1e6:24.1f}")
    print(f"ratio       {w_np / w_ps:8.1f} x faster in wall time, {c_np / c_ps:.1f} x in CPU time "
          "(target 20x)")
    summary.append(f"{'rk4':18s} {'duffing vs numpy':18s} {w_np / w_ps:7.1f} x wall, "
                   f"{c_np / c_ps:.1f} x CPU (target 20x)")
    print("# summary: every ratio of this run")
    for line in summary:
        print(line)
    print(f"# load at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--numpy-loop":
        cpu, wall, _, _ = numpy_rk4_duffing(int(sys.argv[2]), int(sys.argv[3]))
        print(wall, cpu)
    else:
        main()
