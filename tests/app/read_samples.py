#!/usr/bin/python3
"""Reads a `phasespace simulate` NPY or HDF5 file back with numpy / h5py and checks that every
value equals the CSV of the same run (parsed here with Python's float). Prints one line
"equal ROWS rows" and exits 0, or names the first difference and exits 1.

usage: read_samples.py npy|hdf5 CSV FILE
"""
import csv
import math
import sys

import numpy as np


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


def fail(msg):
    print(msg)
    sys.exit(1)


def main():
    kind, csv_path, path = sys.argv[1:4]
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    if rows[0] != ["scheme", "dt", "spring", "step", "t", "q", "v", "energy"]:
        fail("CSV header " + ",".join(rows[0]))
    rows = rows[1:]
    if kind == "npy":
        a = np.load(path)
        if a.dtype.names != ("scheme", "dt", "spring", "step", "t", "q", "v", "energy"):
            fail("fields %s" % (a.dtype.names,))
        for name in ("dt", "t", "q", "v", "energy"):
            if a.dtype[name] != np.dtype("<f8"):
                fail("%s is %s" % (name, a.dtype[name]))
        if len(a) != len(rows):
            fail("%d records, %d CSV rows" % (len(a), len(rows)))
        for i, r in enumerate(rows):
            rec = a[i]
            if rec["scheme"].decode() != r[0] or int(rec["spring"]) != int(r[2]) or int(
                    rec["step"]) != int(r[3]):
                fail("record %d: %s against %s" % (i, rec, r))
            for j, name in ((1, "dt"), (4, "t"), (5, "q"), (6, "v"), (7, "energy")):
                if not same(float(rec[name]), float(r[j])):
                    fail("record %d %s: %r against %s" % (i, name, float(rec[name]), r[j]))
    else:
        import h5py
        f = h5py.File(path, "r")
        q, v, e, t = f["q"], f["v"], f["energy"], f["t"]
        runs, springs, samples = q.shape
        if runs * springs * samples != len(rows):
            fail("shape %s, %d CSV rows" % (q.shape, len(rows)))
        if q.chunks is None or q.compression != "gzip" or not q.shuffle:
            fail("q is not chunked and compressed: %s %s" % (q.chunks, q.compression))
        if f.attrs["format"] != "phasespace simulate samples 1":
            fail("format %r" % f.attrs["format"])
        if not f.attrs["phasespace_version"]:
            fail("no version")
        schemes, dts = list(f.attrs["scheme"]), list(f.attrs["dt"])
        qa, va, ea, ta = q[...], v[...], e[...], t[...]
        step, spring = f["step"][...], f["spring"][...]
        m, k, c = f["m"][...], f["k"][...], f["c"][...]
        for i, r in enumerate(rows):
            run, rest = divmod(i, springs * samples)
            n, s = divmod(rest, samples)
            if schemes[run] != r[0] or not same(dts[run], float(r[1])):
                fail("row %d: run %d is %s %r" % (i, run, schemes[run], dts[run]))
            if int(spring[n]) != int(r[2]) or int(step[s]) != int(r[3]):
                fail("row %d: spring %d step %d" % (i, spring[n], step[s]))
            for val, j, name in ((ta[run, s], 4, "t"), (qa[run, n, s], 5, "q"),
                                 (va[run, n, s], 6, "v"), (ea[run, n, s], 7, "energy")):
                if not same(float(val), float(r[j])):
                    fail("row %d %s: %r against %s" % (i, name, float(val), r[j]))
            # the energy column is m v^2 / 2 + k q^2 / 2 of the spring's m and k
            if s == 0 and not same(float(ea[run, n, s]),
                                   0.5 * m[n] * va[run, n, s] * va[run, n, s] +
                                   0.5 * k[n] * qa[run, n, s] * qa[run, n, s]):
                fail("row %d: energy is not that of m = %r, k = %r" % (i, m[n], k[n]))
        if not np.all(c >= 0):
            fail("c < 0")
    print("equal %d rows" % len(rows))


main()
