#!/usr/bin/python3
"""The NumPy Monte Carlo a user would otherwise write, for comparison with `meridian montecarlo`.

Scenario (same as bench/compare_mc.sh): the report's four positions at 45 deg, 4 x 150 s at 100 Hz,
white rate noise (ARW) + first-order Gauss-Markov drift (production gyro: N = 0.0735 arcmin^2/h^3,
k = 24 h, stationary start). Output: the azimuth-error variance of the report's estimator, arcsec^2.

  samples     every sample generated: the exact AR(1) step of the GM state and its interval mean
              (two variates) plus one white variate per sample, vectorised over trials, looping
              over time in chunks of time steps.
  dwell-means the four dwell means drawn from their exact joint Gaussian (Cholesky of the 4 x 4
              covariance, docs/theory.md closed form C0, C1, C2, C3 plus arw^2/tau on the diagonal).
Prints one JSON object. Timing covers the Monte Carlo only (not the NumPy import).
"""
import argparse
import json
import math
import time

import numpy as np

ARCSEC = math.pi / 180 / 3600
ARCMIN = math.pi / 180 / 60


def model(arw_dpsh, n_arcmin2_h3, k_h):
    arw = arw_dpsh * math.pi / 180 / 60          # rad/sqrt(s)
    N = n_arcmin2_h3 * ARCMIN**2 / 3600.0**3     # rad^2/s^3
    return arw, N, k_h * 3600.0


def exact_dwell_cov(arw, N, k, tau):
    q = math.exp(-tau / k)
    C = np.empty(4)
    C[0] = N * k * k * (tau - k * (1 - q)) / tau**2
    for m in (1, 2, 3):
        C[m] = N * k**3 * q ** (m - 1) * (1 - q) ** 2 / (2 * tau**2)
    S = np.array([[C[abs(i - j)] for j in range(4)] for i in range(4)])
    return S + np.eye(4) * arw**2 / tau


def samples(trials, arw, N, k, tau, rate, rng, chunk=200):
    dt = 1.0 / rate
    n = int(round(tau * rate))
    a = dt / k
    e1, e2 = -math.expm1(-a), -math.expm1(-2 * a)
    g3 = a + 2 * math.expm1(-a) - 0.5 * math.expm1(-2 * a)
    if a < 0.5:  # series: the closed form cancels for dt << k
        g3 = sum((-1) ** (j + 1) * (2 ** (j - 1) - 2) * a**j / math.factorial(j) for j in range(3, 12))
    phi, cm = 1 - e1, k * e1 / dt
    sa = math.sqrt(0.5 * N * k * e2)
    sb = N * k * k * e1 * e1 / (2 * dt) / sa
    sc = math.sqrt(max(0.0, N * k**3 * g3 / dt**2 - sb * sb))
    sw = arw / math.sqrt(dt)
    x = rng.standard_normal(trials) * math.sqrt(0.5 * N * k)
    means = np.zeros((4, trials))
    for pos in range(4):
        acc = np.zeros(trials)
        done = 0
        while done < n:
            m = min(chunk, n - done)
            z = rng.standard_normal((m, 3, trials))
            for i in range(m):
                acc += cm * x + sb * z[i, 0] + sc * z[i, 1] + sw * z[i, 2]
                x = phi * x + sa * z[i, 0]
            done += m
        means[pos] = acc / n
    return means


def dwell_means(trials, arw, N, k, tau, rng):
    L = np.linalg.cholesky(exact_dwell_cov(arw, N, k, tau))
    return L @ rng.standard_normal((4, trials))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--method", choices=["samples", "dwell-means"], default="samples")
    p.add_argument("--trials", type=int, default=10000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--latitude-deg", type=float, default=45.0)
    p.add_argument("--dwell-s", type=float, default=150.0)
    p.add_argument("--rate-hz", type=float, default=100.0)
    p.add_argument("--arw-dpsh", type=float, default=0.0001)
    p.add_argument("--psd-arcmin2-per-h3", type=float, default=0.0735)
    p.add_argument("--correlation-time-h", type=float, default=24.0)
    a = p.parse_args()
    arw, N, k = model(a.arw_dpsh, a.psd_arcmin2_per_h3, a.correlation_time_h)
    rng = np.random.default_rng(a.seed)
    t0 = time.perf_counter()
    if a.method == "samples":
        m = samples(a.trials, arw, N, k, a.dwell_s, a.rate_hz, rng)
    else:
        m = dwell_means(a.trials, arw, N, k, a.dwell_s, rng)
    sigma = (m[0] - m[1] + m[2] - m[3]) / 4
    err = -sigma / (math.cos(math.radians(a.latitude_deg)) * 7.292115e-5)
    var = float(np.var(err, ddof=1))
    elapsed = time.perf_counter() - t0
    w = np.array([0.25, -0.25, 0.25, -0.25])
    exact = float(w @ exact_dwell_cov(arw, N, k, a.dwell_s) @ w) / (math.cos(math.radians(a.latitude_deg)) * 7.292115e-5) ** 2
    print(json.dumps({"method": a.method, "trials": a.trials, "elapsed_s": elapsed,
                      "sequences_per_s": a.trials / elapsed,
                      "error_variance_arcsec2": var / ARCSEC**2, "exact_variance_arcsec2": exact / ARCSEC**2,
                      "numpy": np.__version__}))


if __name__ == "__main__":
    main()
