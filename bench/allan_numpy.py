#!/usr/bin/python3
"""NumPy reference for overlapping ADEV at octave tau (NIST SP 1065 Eq. 11), the Python side of
bench/compare_allan.sh. Reads raw float64 rate samples; prints JSON with the time and the values.
The implementation is the usual vectorised one (as in allantools): phase by cumsum, then one
slice expression and one dot product per tau."""
import json
import sys
import time

import numpy as np


def oadev_octave(y, tau0):
    x = np.empty(len(y) + 1)
    x[0] = 0.0
    np.cumsum((y - y.mean()) * tau0, out=x[1:])
    n = len(x)
    taus, devs = [], []
    m = 1
    while m <= (n - 1) // 2:
        d = x[2 * m:] - 2.0 * x[m:n - m] + x[:n - 2 * m]
        devs.append(float(np.sqrt(np.dot(d, d) / (2.0 * len(d) * (m * tau0) ** 2))))
        taus.append(m * tau0)
        m *= 2
    return taus, devs


def oadev_octave_allantools_ops(y, tau0):
    """The same OADEV with the NumPy operations allantools.oadev(data_type="freq", taus="octave")
    performs (allantools is not in Debian, so it cannot be installed here): frequency to phase by
    removing the nanmean, a cumsum times tau0 and an insert of the leading zero (a copy); then per
    tau the three slices trimmed to a common length, the expression d2 - 2 d1 + d0 (two temporary
    arrays) and the sum of its elementwise square (a third)."""
    y = y - np.nanmean(y)
    x = np.cumsum(y) * tau0
    x = np.insert(x, 0, 0)
    n = len(x)
    taus, devs = [], []
    m = 1
    while m <= (n - 1) // 2:
        d2, d1, d0 = x[2 * m:], x[m:], x[:]
        k = min(len(d0), len(d1), len(d2))
        v = d2[:k] - 2 * d1[:k] + d0[:k]
        s = np.sum(v * v)
        devs.append(float(np.sqrt(s / (2.0 * k)) / (m * tau0)))
        taus.append(m * tau0)
        m *= 2
    return taus, devs


def main():
    y = np.fromfile(sys.argv[1], dtype="<f8")
    tau0 = float(sys.argv[2])
    t0 = time.perf_counter()
    taus, devs = oadev_octave(y, tau0)
    t1 = time.perf_counter()
    print(json.dumps({"n": len(y), "seconds": t1 - t0, "tau_s": taus, "oadev": devs}))


if __name__ == "__main__":
    main()
