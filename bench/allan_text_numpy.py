#!/usr/bin/python3
"""NumPy side of bench/compare_allan_text.sh: the fastest NumPy text reader on this log (np.loadtxt,
NumPy's C parser since 1.23; genfromtxt is slower) of the rate column, then the octave OADEV of
bench/allan_numpy.py (the vectorised allantools way). Prints JSON: the times and the values."""
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from allan_numpy import oadev_octave  # noqa: E402


def main():
    path, tau0 = sys.argv[1], float(sys.argv[2])
    t0 = time.perf_counter()
    y = np.loadtxt(path, delimiter=",", skiprows=1, usecols=1)
    t1 = time.perf_counter()
    taus, devs = oadev_octave(y, tau0)  # deg/h, the unit meridian reports for a rate_dph column
    t2 = time.perf_counter()
    print(json.dumps({"n": len(y), "load_seconds": t1 - t0, "oadev_seconds": t2 - t1, "seconds": t2 - t0,
                      "tau_s": taus, "oadev": devs}))


if __name__ == "__main__":
    main()
