#!/usr/bin/python3
"""NumPy side of bench/compare_allan_text.sh: the fastest NumPy text reader on this log (np.loadtxt,
NumPy's C parser since 1.23; genfromtxt is slower) of the rate column, then two octave OADEVs of
bench/allan_numpy.py: the leanest vectorised one (np.dot, no square temporary) and one with the
operations allantools.oadev performs. Prints JSON: the times and the values."""
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from allan_numpy import oadev_octave, oadev_octave_allantools_ops  # noqa: E402


def main():
    path, tau0 = sys.argv[1], float(sys.argv[2])
    t0 = time.perf_counter()
    with open(path) as f:
        header = f.readline().strip().split(",")
    y = np.loadtxt(path, delimiter=",", skiprows=1, usecols=header.index("rate_dph"))
    t1 = time.perf_counter()
    taus, devs = oadev_octave(y, tau0)  # deg/h, the unit meridian reports for a rate_dph column
    t2 = time.perf_counter()
    taus_a, devs_a = oadev_octave_allantools_ops(y, tau0)
    t3 = time.perf_counter()
    assert taus_a == taus and max(abs(a - b) / b for a, b in zip(devs_a, devs)) < 1e-9
    print(json.dumps({"n": len(y), "load_seconds": t1 - t0, "oadev_seconds": t2 - t1, "seconds": t2 - t0,
                      "allantools_ops_oadev_seconds": t3 - t2, "allantools_ops_seconds": (t1 - t0) + (t3 - t2),
                      "tau_s": taus, "oadev": devs}))


if __name__ == "__main__":
    main()
