#!/usr/bin/python3
"""meridian.allantools against pure-NumPy implementations of the same algorithms, written the way
allantools computes them (allantools itself is not installable here: no PyPI). Vectorised slices
and cumulative sums where allantools vectorises (ADEV .. TOTDEV, MTIE, TIE rms); per-subsequence
Python loops with NumPy inside where allantools loops (MTOT, HTOT; Theo1 and PDEV are vectorised
over i here, which is faster than allantools' double loop, so those ratios understate the gap).
Where this NumPy differs from allantools 2024.06 (allantools/allantools.py) it is the faster of
the two: np.dot(d, d) for np.sum(d * d); TIE rms as x[m:] - x[:-m] (allantools takes max - min of
np.column_stack((x[:-m], x[m:])) along axis 1); TOTDEV's reflected sequence built once per call and
sliced, as allantools does. The frequency-to-phase step is allantools' frequency2phase as written
(trim_data, the nanmean removed, cumsum times 1/rate, np.insert of the leading 0), inside the timing.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_allan.py [N]    # default 10**6
    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_allan.py --all-tau [N]   # default 10**5

--all-tau: every function with taus="all" (every integer m its estimator allows, as allantools).
Meridian is timed on the whole set; the NumPy side, one Python-level pass per tau and O(N) each,
on a systematic sample of 200 of those taus (every k-th, spread over the whole range), its time
scaled by len(all) / len(sample): the sum over all taus estimated from an evenly spread sample
(the NumPy cost per tau varies smoothly with m). The deviations are compared on the sample.

Prints one line per function: N, taus, Meridian s, NumPy s, ratio, and the largest relative
difference of the deviations (the numbers must agree).
"""
import math
import sys
import time

import numpy as np

import meridian.allantools as at


def best(f, reps):
    t = []
    for _ in range(reps):
        t0 = time.perf_counter()
        r = f()
        t.append(time.perf_counter() - t0)
    return min(t), r


def np_oadev(x, m, r):
    d = x[2 * m:] - 2 * x[m:-m] + x[:-2 * m]
    return math.sqrt(np.dot(d, d) / (2 * d.size)) * r / m


def np_adev(x, m, r):
    return np_oadev(x[::m], 1, r) / m


def np_mdev(x, m, r):
    n = x.size
    d = x[2 * m:] - 2 * x[m:n - m] + x[:n - 2 * m]
    c = np.concatenate(([0.0], np.cumsum(d)))
    s = c[m:] - c[:-m]
    return math.sqrt(np.dot(s, s) / (2 * s.size)) * r / (m * m)


def np_tdev(x, m, r):
    return np_mdev(x, m, r) * (m / r) / math.sqrt(3)


def np_ohdev(x, m, r):
    n = x.size
    d = x[3 * m:] - 3 * x[2 * m:n - m] + 3 * x[m:n - 2 * m] - x[:n - 3 * m]
    return math.sqrt(np.dot(d, d) / (6 * d.size)) * r / m


def np_hdev(x, m, r):
    return np_ohdev(x[::m], 1, r) / m


def np_frequency2phase(freqdata, rate):
    """allantools.frequency2phase (2024.06) as it is written."""
    dt = 1.0 / float(rate)
    first = 0  # trim_data: leading and trailing NaN
    while np.isnan(freqdata[first]):
        first += 1
    last = len(freqdata)
    while np.isnan(freqdata[last - 1]):
        last -= 1
    freqdata = freqdata[first:last]
    freqdata = freqdata - np.nanmean(freqdata)
    phasedata = np.cumsum(freqdata) * dt
    return np.insert(phasedata, 0, 0)


def per_factor(f):
    """A reference computed factor by factor."""
    return lambda x, ms, r: [f(x, m, r) for m in ms]


def np_totdev(x, ms, r):
    # the doubly reflected sequence (3N - 4 points) once per call, as allantools builds it, then
    # the centres i = 2 .. N-1 as slices
    n = x.size
    xs = np.concatenate((2 * x[0] - x[1:n - 1][::-1], x, 2 * x[-1] - x[1:n - 1][::-1]))
    a, b = n - 1, 2 * n - 3
    out = []
    for m in ms:
        d = xs[a - m:b - m] - 2 * xs[a:b] + xs[a + m:b + m]
        out.append(math.sqrt(np.dot(d, d) / (2 * (m / r) ** 2 * (n - 2))))
    return out


def np_mtie(x, m, r):
    w = np.lib.stride_tricks.sliding_window_view(x, m + 1)
    return float(np.max(w.max(axis=1) - w.min(axis=1)))


def np_tierms(x, m, r):
    d = x[m:] - x[:-m]
    return math.sqrt(np.mean(d * d))


def np_pdev(x, m, r):
    if m == 1:
        return np_oadev(x, 1, r)
    M = x.size - 2 * m
    w = (m - 1) / 2 - np.arange(m)
    d = x[:-m] - x[m:]
    s = np.convolve(d, w[::-1], mode="valid")[:M]
    return math.sqrt(72 * np.dot(s, s) / (M * m ** 4 * (m / r) ** 2))


def np_theo1(x, m, r):
    n, h = x.size, m // 2
    i = np.arange(n - m)
    s = 0.0
    for d in range(h):
        v = (x[i] - x[i - d + h]) + (x[i + m] - x[i + d + h])
        s += np.dot(v, v) / (h - d)
    return math.sqrt(s / (0.75 * (n - m) * (m / r) ** 2))


def _tot_sub(xs, m):
    h = (3 * m) // 2
    gap = h if (3 * m) % 2 == 0 else h + 1
    xs = xs - (xs[-h:].mean() - xs[:h].mean()) / gap * np.arange(3 * m)
    xx = np.concatenate((xs[::-1], xs, xs[::-1]))
    c = np.concatenate(([0.0], np.cumsum(xx)))
    mean = (c[m:] - c[:-m]) / m
    z = mean[2 * m:8 * m] - 2 * mean[m:7 * m] + mean[:6 * m]
    return np.mean(z * z)


def np_mtotdev(x, m, r):
    n = x.size
    tot = sum(_tot_sub(x[s:s + 3 * m], m) for s in range(n - 3 * m + 1))
    return math.sqrt(tot / (2 * (m / r) ** 2 * (n - 3 * m + 1)))


def np_ttotdev(x, m, r):
    return np_mtotdev(x, m, r) * (m / r) / math.sqrt(3)


def np_htotdev(x, m, r):
    if m == 1:
        return np_ohdev(x, 1, r)
    y = np.diff(x) * r
    n = y.size
    tot = sum(_tot_sub(y[s:s + 3 * m], m) / 6 for s in range(n - 3 * m + 1))
    return math.sqrt(tot / (n - 3 * m + 1))


def main_all_tau(n):
    rng = np.random.default_rng(1)
    y = rng.standard_normal(n)
    rate = 1.0
    P = per_factor
    cases = [("adev", P(np_adev)), ("oadev", P(np_oadev)), ("mdev", P(np_mdev)), ("tdev", P(np_tdev)),
             ("hdev", P(np_hdev)), ("ohdev", P(np_ohdev)), ("totdev", np_totdev), ("tierms", P(np_tierms))]
    print(f"{'function':9s} {'N':>8s} {'taus':>6s} {'meridian_s':>11s} {'numpy_s(est)':>12s} {'ratio':>7s} "
          f"{'max_rel_diff':>12s}")
    for name, ref in cases:
        fn = getattr(at, name)
        t_m, (t, d, _, _) = best(lambda: fn(y, rate=rate, data_type="freq", taus="all"), 3)
        k = max(1, len(t) // 200)
        pick = np.arange(0, len(t), k)

        def numpy_run():
            x = np_frequency2phase(y, rate)
            return ref(x, [int(round(t[i] * rate)) for i in pick], rate)

        t_s, dn = best(numpy_run, 1)
        t_n = t_s * len(t) / len(pick)
        diff = float(np.max(np.abs(np.array(dn) / d[pick] - 1)))
        print(f"{name:9s} {y.size:8d} {len(t):6d} {t_m:11.3f} {t_n:12.2f} {t_n / t_m:7.1f} {diff:12.1e}", flush=True)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--all-tau":
        main_all_tau(int(float(sys.argv[2])) if len(sys.argv) > 2 else 10 ** 5)
        return
    n_big = int(sys.argv[1]) if len(sys.argv) > 1 else 10 ** 6
    rng = np.random.default_rng(1)
    y_big = rng.standard_normal(n_big)
    y_small = y_big[:20000]
    rate = 1.0
    P = per_factor
    cases = [  # name, data, taus, reference
        ("adev", y_big, "octave", P(np_adev)), ("oadev", y_big, "octave", P(np_oadev)),
        ("mdev", y_big, "octave", P(np_mdev)), ("tdev", y_big, "octave", P(np_tdev)),
        ("hdev", y_big, "octave", P(np_hdev)), ("ohdev", y_big, "octave", P(np_ohdev)),
        ("totdev", y_big, "octave", np_totdev), ("mtie", y_big, [1, 2, 4, 8, 16, 32, 64, 128], P(np_mtie)),
        ("tierms", y_big, "octave", P(np_tierms)),
        ("pdev", y_big, [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024], P(np_pdev)),
        ("theo1", y_big, [10, 20, 40, 80, 160], P(np_theo1)),
        ("mtotdev", y_small, [1, 2, 4, 8, 16], P(np_mtotdev)), ("ttotdev", y_small, [1, 2, 4, 8, 16], P(np_ttotdev)),
        ("htotdev", y_small, [1, 2, 4, 8, 16], P(np_htotdev)),
    ]
    print(f"{'function':9s} {'N':>8s} {'taus':>6s} {'meridian_s':>11s} {'numpy_s':>9s} {'ratio':>7s} {'max_rel_diff':>12s}")
    for name, y, taus, ref in cases:
        fn = getattr(at, name)
        t_m, (t, d, _, _) = best(lambda: fn(y, rate=rate, data_type="freq", taus=taus), 3)

        def numpy_run():
            x = np_frequency2phase(y, rate)  # allantools' own first step, inside the timing
            return ref(x, [int(round(tt * rate)) for tt in t], rate)

        t_n, dn = best(numpy_run, 1 if y.size <= 20000 else 2)
        diff = float(np.max(np.abs(np.array(dn) / d - 1)))
        print(f"{name:9s} {y.size:8d} {len(t):6d} {t_m:11.4f} {t_n:9.4f} {t_n / t_m:7.1f} {diff:12.1e}", flush=True)


if __name__ == "__main__":
    main()
