"""A drop-in for allantools' deviation functions, computed by Meridian's C++ estimators.

Same names, signatures, defaults and return values as allantools (A. Wallin et al.,
https://github.com/aewallin/allantools, version 2024.06; its documented behaviour, not its code):

    (taus, devs, errors, ns) = adev(data, rate=1.0, data_type="phase", taus=None)

- ``data``: phase (s, or any angle unit) or, with ``data_type="freq"``, fractional frequency (or a
  gyro rate); ``rate``: sample rate (Hz).
- ``taus``: None or [] (= "octave"), "all", "octave", "decade", "log10", or an array of tau (s).
  Averaging factors m = round(tau rate), kept when 0 < m < len(phase) (and m <= len/3 for MTOT,
  TTOT; m <= len(freq)/3 for HTOT; m even for Theo1), sorted and made unique; returned tau = m/rate.
- Entries with fewer than two terms are removed (``ns > 1``); if none remains ``UserWarning`` is
  raised, as allantools does.
- ``errors`` = dev/sqrt(ns) (allantools' simple estimate); TIE rms returns zeros and Theo1
  dev/sqrt(N - m), as allantools does. ``ns`` are floats, as in allantools.
- Frequency data become phase as allantools does: NaN trimmed at both ends, the mean removed,
  cumulative sum times 1/rate, a leading 0 (N + 1 points). The deviations do this inside the
  library (one pass into a per-thread buffer, GIL released): the array is read where it lies,
  phase data too (no copy of a C-contiguous float64 array, no trend removed).
- Theo1 returns tau = m/rate (the factor's tau, as allantools does; the statistic's own
  averaging time is 0.75 m/rate) and, like allantools, all even m from 2 (SP 1065 Eq. 30; SP 1065
  states m >= 10, the range of its bias and EDF fits).
- TOTDEV goes up to m = N-1 on the doubly reflected sequence, as allantools returns it (SP 1065
  tabulates m <= (N-1)/2).
- PDEV sums M = N - 2m windows as allantools does (the library's PVAR sums N - 2m + 1).

Errors of the library (meridian.MeridianError) are ValueError.
"""
from __future__ import annotations

import math
from typing import Optional, Sequence, Tuple, Union

import numpy as np

from . import _meridian

__all__ = [
    "ONE_SIGMA_CI", "adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev", "mtotdev", "ttotdev", "htotdev",
    "theo1", "mtie", "tierms", "pdev", "edf_greenhall", "edf_totdev", "edf_mtotdev", "edf_simple",
    "confidence_interval", "confidence_interval_noiseID", "autocorr_noise_id", "lag1_acf", "detrend",
    "uncertainty_estimate", "frequency2phase", "phase2frequency", "frequency2fractional", "phase2radians",
    "tau_generator", "remove_small_ns", "trim_data", "input_to_phase",
]

#: Confidence level of one standard deviation, erf(1/sqrt 2) = 0.6826894921370859.
ONE_SIGMA_CI = math.erf(1.0 / math.sqrt(2.0))

Taus = Union[None, str, Sequence[float], np.ndarray]
Result = Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]

# --------------------------------------------------------------------------------------------------
# conversions and tau lists


def trim_data(x):
    """Removes leading and trailing NaN."""
    x = np.asarray(x, dtype=np.float64)
    ok = np.flatnonzero(~np.isnan(x))
    if ok.size == 0:
        return x[:0]
    return x[ok[0]:ok[-1] + 1]


def frequency2phase(freqdata, rate):
    """Integrates fractional frequency (or rate) data into phase: NaN trimmed at the ends, the mean
    removed, cumulative sum times 1/rate, with a leading 0 (len(freq) + 1 points). Non-finite
    values inside the record raise ValueError."""
    y = np.ascontiguousarray(freqdata, dtype=np.float64)
    if y.size and (np.isnan(y[0]) or np.isnan(y[-1])):
        y = np.ascontiguousarray(trim_data(y))
    # the library's integration (one pass, GIL released); non-finite values inside are refused
    return _meridian._phase_from_rate(y, 1.0 / float(rate))


def phase2frequency(phase, rate):
    """Fractional frequency rate * diff(phase) (length N - 1)."""
    return float(rate) * np.diff(np.asarray(phase, dtype=np.float64))


def phase2radians(phasedata, v0):
    """Phase in seconds to radians at nominal frequency v0 (Hz)."""
    return 2.0 * np.pi * v0 * np.asarray(phasedata, dtype=np.float64)


def frequency2fractional(frequency, mean_frequency=-1):
    """Frequency (Hz) to fractional frequency (f - mu)/mu, mu = mean_frequency or the mean; a list,
    as allantools returns."""
    f = np.asarray(frequency, dtype=np.float64)
    mu = np.mean(f) if mean_frequency == -1 else mean_frequency
    return list((f - mu) / mu)


def input_to_phase(data, rate, data_type):
    """Phase data as given, or frequency data integrated (frequency2phase)."""
    if data_type == "phase":
        return np.asarray(data, dtype=np.float64)
    if data_type == "freq":
        return frequency2phase(data, rate)
    raise ValueError("unknown data_type: " + str(data_type))


def tau_generator(data, rate, taus=None, v=False, even=False, maximum_m=-1):
    """(data, m, taus) for a tau request: "all" (m = 1 .. len-1), "octave" (1, 2, 4, ...),
    "decade" (1, 2, 4, 10, 20, 40, ...), "log10" (about 10 per decade), or an array of tau (s);
    m = round(tau rate) with 0 < m < len(data), m <= maximum_m, unique and sorted; even m only
    when ``even``. None or [] mean "octave"."""
    m, taus2 = _factors(len(data), rate, taus, v=v, even=even, maximum_m=maximum_m)
    return np.asarray(data), m, taus2


def _factors(n, rate, taus=None, v=False, even=False, maximum_m=-1):
    """(m, taus) of tau_generator for data of length n."""
    if rate == 0:
        raise RuntimeError("Warning! rate==0")
    rate = float(rate)
    if taus is None or (isinstance(taus, list) and len(taus) == 0):
        taus = "octave"
    if isinstance(taus, str):
        if taus == "all":
            t = np.linspace(1.0, n, n) / rate
        elif taus == "octave":
            k = int(np.floor(np.log2(n))) if n > 0 else 0
            t = np.logspace(0, k, k + 1, base=2.0) / rate
        elif taus == "log10":
            k = np.log10(n)
            t = np.logspace(0, k, int(10 * k), base=10.0) / rate
        elif taus == "decade":
            k = int(np.floor(np.log10(n))) if n > 0 else 0
            t = np.array([f * 10.0 ** e for e in range(k + 1) for f in (1.0, 2.0, 4.0)]) / rate
        else:
            raise ValueError(f"taus: expected 'all', 'octave', 'decade', 'log10' or an array of tau, got {taus!r}")
    else:
        t = np.asarray(taus, dtype=np.float64).ravel()
    if maximum_m == -1:
        maximum_m = n
    m = np.round(t * rate)
    m = m[(m < n) & (m > 0) & (m <= maximum_m)]
    m = np.unique(m)
    taus2 = m / rate
    if even:
        keep = (m % 2) == 0
        m, taus2 = m[keep], taus2[keep]
    if v:
        print("tau_generator: ", m)
    return m, taus2


def remove_small_ns(taus, devs, deverrs, ns):
    """Keeps the entries with ns > 1; raises UserWarning if none remains."""
    keep = np.asarray(ns) > 1
    out_err = [deverrs[0][keep], deverrs[1][keep]] if isinstance(deverrs, list) else deverrs[keep]
    if not np.any(keep):
        raise UserWarning("remove_small_ns(): no tau with more than one term remains")
    return taus[keep], devs[keep], out_err, ns[keep]


# --------------------------------------------------------------------------------------------------
# the deviations


def _variances(name: str, phase: np.ndarray, rate: float, m: np.ndarray) -> np.ndarray:
    if m.size == 0:
        return np.zeros(0)
    var, _ = _meridian._phase_variances(name, np.ascontiguousarray(phase, dtype=np.float64), 1.0 / float(rate),
                                        m.astype(np.int64))
    return var


def _series(data, data_type):
    """(array, is_frequency, number of phase points): phase as given, or frequency with NaN trimmed
    at both ends (as frequency2phase); a C-contiguous float64 array is passed on without a copy."""
    if data_type == "phase":
        x = np.ascontiguousarray(data, dtype=np.float64)
        return x, False, x.size
    if data_type == "freq":
        y = np.ascontiguousarray(data, dtype=np.float64)
        if y.size and (np.isnan(y[0]) or np.isnan(y[-1])):
            y = np.ascontiguousarray(trim_data(y))
        return y, True, y.size + 1
    raise ValueError("unknown data_type: " + str(data_type))


def _deviations(name: str, series: np.ndarray, is_freq: bool, rate: float):
    """dev(m) from the library, straight from the caller's phase or frequency array."""
    tau0 = 1.0 / float(rate)
    return lambda mm: np.sqrt(_meridian._series_variances(name, series, is_freq, tau0, mm.astype(np.int64)))


def _finish(taus_used, m, ns, dev_fn) -> Result:
    """Computes dev only where ns > 1 (the others are dropped anyway)."""
    ns = np.asarray(ns, dtype=np.float64)
    ok = ns > 1
    devs = np.zeros_like(taus_used)
    if np.any(ok):
        devs[ok] = dev_fn(m[ok])
    errs = np.zeros_like(taus_used)
    errs[ok] = devs[ok] / np.sqrt(ns[ok])
    return remove_small_ns(taus_used, devs, errs, ns)


def _prepare(data, rate, data_type, taus, **kw):
    """(series, is_freq, phase points, m, taus) for the library's deviations."""
    series, is_freq, n = _series(data, data_type)
    m, taus_used = _factors(n, rate, taus, **kw)
    return series, is_freq, n, m.astype(np.int64), np.asarray(taus_used, dtype=np.float64)


def adev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Allan deviation (non-overlapping), NIST SP 1065 Eq. (7). Returns (taus, adev, adeverr, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    ns = np.maximum((n - 1) // np.maximum(m, 1) - 1, 0)
    return _finish(t, m, ns, _deviations("adev", x, fr, rate))


def oadev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Overlapping Allan deviation, NIST SP 1065 Eq. (11). Returns (taus, oadev, oadeverr, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    return _finish(t, m, n - 2 * m, _deviations("oadev", x, fr, rate))


def mdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Modified Allan deviation, NIST SP 1065 Eq. (14). Returns (taus, mdev, mdeverr, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    return _finish(t, m, n - 3 * m + 1, _deviations("mdev", x, fr, rate))


def tdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Time deviation tau MDEV / sqrt 3, NIST SP 1065 Eq. (15) (in the phase unit, e.g. s).
    Returns (taus, tdev, tdeverr, ns)."""
    t, md, _, ns = mdev(data, rate=rate, data_type=data_type, taus=taus)
    td = t * md / np.sqrt(3.0)
    return t, td, td / np.sqrt(ns), ns


def hdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Hadamard deviation (non-overlapping), NIST SP 1065 Eq. (18). Returns (taus, hdev, hdeverr, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    ns = np.maximum((n - 1) // np.maximum(m, 1) - 2, 0)
    return _finish(t, m, ns, _deviations("hdev", x, fr, rate))


def ohdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Overlapping Hadamard deviation, NIST SP 1065 Eq. (20). Returns (taus, ohdev, ohdeverr, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    return _finish(t, m, n - 3 * m, _deviations("ohdev", x, fr, rate))


def totdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Total deviation (no bias correction), NIST SP 1065 Eq. (25): second differences over the
    phase reflected about both ends; N - 2 terms at every tau, m up to N - 1. Returns (taus,
    totdev, toterr, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    return _finish(t, m, np.full(m.size, n - 2), _deviations("totdev", x, fr, rate))


def mtotdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Modified total deviation, NIST SP 1065 Eq. (27), not bias-corrected (as allantools and
    Stable32 1.60 report it). Returns (taus, mtotdev, mtoterr, ns)."""
    x, fr, n = _series(data, data_type)
    m, t = _factors(n, rate, taus, maximum_m=float(n) / 3.0)
    m = m.astype(np.int64)
    return _finish(np.asarray(t, float), m, n - 3 * m + 1, _deviations("mtotdev", x, fr, rate))


def ttotdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Time total deviation tau MTOTDEV / sqrt 3, NIST SP 1065 Eq. (28) (whose tau^3 is a typo).
    Returns (taus, ttotdev, ttoterr, ns)."""
    t, md, _, ns = mtotdev(data, data_type=data_type, rate=rate, taus=taus)
    td = t * md / np.sqrt(3.0)
    return t, td, td / np.sqrt(ns), ns


def htotdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Hadamard total deviation (Howe et al. 2000), not bias-corrected; OHDEV at m = 1. The tau
    list is built on the frequency data (m <= len(freq)/3). Returns (taus, htotdev, htoterr, ns)."""
    x, fr, n = _series(data, data_type)
    nf = n - 1
    m, t = _factors(nf, rate, taus, maximum_m=float(nf) / 3.0)
    m = m.astype(np.int64)
    ns = np.where(m == 1, n - 3, nf - 3 * m + 1)
    return _finish(np.asarray(t, float), m, ns, _deviations("htotdev", x, fr, rate))


def theo1(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Theo1 deviation, NIST SP 1065 Eq. (30), even m (no bias correction). As allantools, the
    returned tau is m/rate and ns = (N - m) m/2, errors dev/sqrt(N - m). Returns (taus, theo1,
    theo1err, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus, even=True)
    taus_used, devs, _, ns_out = _finish(t, m, (n - m) * m / 2.0, _deviations("theo1", x, fr, rate))
    keep_m = np.round(taus_used * rate).astype(np.int64)
    return taus_used, devs, devs / np.sqrt(n - keep_m), ns_out


def mtie(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Maximum time interval error: the largest peak-to-peak phase over windows of m + 1 points
    (the phase as given: a constant frequency offset counts). Returns (taus, mtie, err, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    return _finish(t, m, n - m, _deviations("mtie", x, fr, rate))


def tierms(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Time interval error rms: sqrt(mean((x[i+m] - x[i])^2)) over N - m differences. As
    allantools, the error column is zero. Returns (taus, tierms, 0, ns)."""
    x, fr, n, m, t = _prepare(data, rate, data_type, taus)
    taus_used, devs, errs, ns = _finish(t, m, n - m, _deviations("tierms", x, fr, rate))
    return taus_used, devs, np.zeros_like(devs), ns


def pdev(data, rate=1.0, data_type="phase", taus=None) -> Result:
    """Parabolic deviation (Vernotte et al. 2016) over M = N - 2m windows (as allantools); OADEV
    at m = 1. Returns (taus, pdev, pdeverr, ns)."""
    phase = input_to_phase(data, rate, data_type)
    m, t = _factors(len(phase), rate, taus)
    m, t = m.astype(np.int64), np.asarray(t, dtype=np.float64)
    n = len(phase)
    ns = np.where(m == 1, n - 2, n - 2 * m)

    def dev(mm):
        out = np.empty(mm.size)
        one = mm == 1
        out[one] = np.sqrt(_variances("pdev", phase, rate, mm[one]))
        out[~one] = np.sqrt(_variances("pdev", phase[:-1], rate, mm[~one]))
        return out

    return _finish(t, m, ns, dev)


# --------------------------------------------------------------------------------------------------
# equivalent degrees of freedom, confidence intervals, noise identification


def edf_greenhall(alpha, d, m, N, overlapping=False, modified=False, verbose=False):
    """Equivalent degrees of freedom of the Allan (d = 2) or Hadamard (d = 3) variance,
    non-overlapping, overlapping or modified (Greenhall & Riley 2003 / Greenhall 2004), for
    power-law noise alpha (2 WPM, 1 FPM, 0 WFM, -1 FFM, -2 RWFM) at factor m on N phase points.

    Computed by Meridian's quadratic-form EDF (the exact sums where allantools uses Greenhall's
    J_max = 100 tables; they agree to about 1 %). Modified Hadamard, d = 1 and alpha = -3, -4
    raise NotImplementedError."""
    alpha = int(alpha)
    if alpha + 2 * d <= 1:
        raise ValueError(f"edf_greenhall: alpha + 2 d must exceed 1 (alpha={alpha}, d={d})")
    if alpha < -2 or alpha > 2:
        raise NotImplementedError("edf_greenhall: alpha must be in -2..2 here (WPM 2 ... RWFM -2)")
    if d == 2:
        est = "mdev" if modified else ("oadev" if overlapping else "adev")
    elif d == 3 and not modified:
        est = "ohdev" if overlapping else "hdev"
    else:
        raise NotImplementedError(f"edf_greenhall: d={d}, modified={modified} is not available")
    edf = _meridian._edf(est, alpha, int(m), int(N))
    if verbose:
        print(f"edf_greenhall {est} alpha={alpha} m={m} N={N}: edf={edf:.6g}")
    return edf


def edf_simple(N, m, alpha):
    """Approximate EDF of the overlapping Allan variance, NIST SP 1065 Table 5 (alpha 2, 1, 0, -1,
    -2); N - 1 for other noise types (with a message, as allantools)."""
    N, m = float(N), float(m)
    if alpha == 2:
        return (N + 1) * (N - 2 * m) / (2 * (N - m))
    if alpha == 1:
        return math.exp(math.sqrt(math.log((N - 1) / (2 * m)) * math.log((2 * m + 1) * (N - 1) / 4)))
    if alpha == 0:
        return (3 * (N - 1) / (2 * m) - 2 * (N - 2) / N) * (4 * m * m / (4 * m * m + 5))
    if alpha == -1:
        return 2 * (N - 2) / (2.3 * N - 4.9) if m == 1 else 5 * N * N / (4 * m * (N + 3 * m))
    if alpha == -2:
        return (N - 2) / (m * (N - 3) ** 2) * ((N - 1) ** 2 - 3 * m * (N - 1) + 4 * m * m)
    print("Noise type not recognized. Defaulting to N - 1 degrees of freedom.")
    return N - 1


def edf_totdev(N, m, alpha):
    """EDF of the total variance, NIST SP 1065 Table 7: b (N/m) - c for WFM (1.50, 0), FFM (1.17,
    0.22), RWFM (0.93, 0.36); edf_simple for other noise types."""
    alpha = int(alpha)
    table = {0: (1.50, 0.0), -1: (1.17, 0.22), -2: (0.93, 0.36)}
    if alpha in table:
        b, c = table[alpha]
        return b * (float(N) / float(m)) - c
    return edf_simple(N, m, alpha)


def edf_mtotdev(N, m, alpha):
    """EDF of the modified total variance, NIST SP 1065 Table 8: b (N/m) - c, (b, c) = WPM (1.90,
    2.1), FPM (1.20, 1.40), WFM (1.10, 1.2), FFM (0.85, 0.50), RWFM (0.75, 0.31)."""
    table = {2: (1.90, 2.1), 1: (1.20, 1.40), 0: (1.10, 1.2), -1: (0.85, 0.50), -2: (0.75, 0.31)}
    if alpha not in table:
        raise ValueError(f"edf_mtotdev: alpha must be one of 2, 1, 0, -1, -2, got {alpha}")
    b, c = table[alpha]
    return b * (float(N) / float(m)) - c


def confidence_interval(dev, edf, ci=ONE_SIGMA_CI):
    """Chi-square interval (dev_min, dev_max) of a deviation with EDF ``edf`` at confidence ``ci``
    (SP 1065 Eq. 45): sqrt(edf dev^2 / chi2(1 - (1-ci)/2)), sqrt(edf dev^2 / chi2((1-ci)/2))."""
    ci_l = min(abs(ci), abs(ci - 1)) / 2.0
    ci_h = 1.0 - ci_l
    chi2_l = _meridian.chi2_quantile(ci_l, float(edf))
    chi2_h = _meridian.chi2_quantile(ci_h, float(edf))
    var = dev * dev
    return math.sqrt(float(edf) * var / chi2_h), math.sqrt(float(edf) * var / chi2_l)


def confidence_interval_noiseID(x, dev, af, dev_type="adev", data_type="phase", ci=ONE_SIGMA_CI):
    """Interval (dev_min, dev_max) for dev = Xdev(x, tau = af/rate): the noise type from the lag-1
    autocorrelation (autocorr_noise_id), its Greenhall EDF, then the chi-square interval.
    dev_type: adev, oadev, mdev, tdev, hdev, ohdev."""
    dmax = 3 if dev_type in ("hdev", "ohdev") else 2
    alpha_int = autocorr_noise_id(x, int(af), data_type=data_type, dmin=0, dmax=dmax)[0]
    kinds = {"adev": (2, False, False), "oadev": (2, True, False), "mdev": (2, True, True), "tdev": (2, True, True),
             "hdev": (3, False, False), "ohdev": (3, True, False)}
    if dev_type not in kinds:
        raise NotImplementedError(f"confidence_interval_noiseID: dev_type {dev_type!r}")
    d, overlapping, modified = kinds[dev_type]
    edf = edf_greenhall(alpha=alpha_int, d=d, m=af, N=len(x), overlapping=overlapping, modified=modified)
    return confidence_interval(dev, edf, ci)


def detrend(x, deg=1):
    """x minus its least-squares polynomial of degree ``deg``."""
    x = np.asarray(x, dtype=np.float64)
    t = np.arange(x.size, dtype=np.float64)
    return x - np.polyval(np.polyfit(t, x, deg), t)


def lag1_acf(x, detrend_deg=1):
    """Lag-1 autocorrelation r1 = sum (x_n - mu)(x_{n+1} - mu) / sum (x_n - mu)^2 (Riley &
    Greenhall 2004, Eq. 2)."""
    x = np.asarray(x, dtype=np.float64)
    z = x - x.mean()
    return float(np.dot(z[:-1], z[1:]) / np.dot(z, z))


def autocorr_noise_id(x, af, data_type="phase", dmin=0, dmax=2):
    """Power-law noise identification by the lag-1 autocorrelation (Riley & Greenhall, EFTF 2004;
    SP 1065 Sec. 5.5): phase decimated by af and its quadratic removed (frequency: averaged over
    af and its line removed), differenced d times until rho = r1/(1 + r1) < 0.25 (d >= dmin, at
    most dmax). Returns (alpha_int, alpha, d, rho); alpha = -2 (rho + d) (+2 for phase)."""
    x = np.asarray(x, dtype=np.float64)
    af = int(af)
    if data_type == "phase":
        if af > 1:
            x = x[::af]
        x = detrend(x, deg=2)
    elif data_type == "freq":
        n = x.size - x.size % af
        x = x[:n].reshape(n // af, af).mean(axis=1)
        x = detrend(x, deg=1)
    else:
        raise ValueError("unknown data_type: " + str(data_type))
    if x.size < 30:
        raise NotImplementedError(f"autocorr_noise_id(): time series of length {x.size}: at least 30 points are needed")
    d = 0
    while True:
        r1 = lag1_acf(x)
        rho = r1 / (1.0 + r1)
        if d >= dmin and (rho < 0.25 or d >= dmax):
            add = 2 if data_type == "phase" else 0
            alpha = -2.0 * (rho + d) + add
            alpha_int = int(-1.0 * np.round(2 * rho) - 2.0 * d) + add
            return alpha_int, alpha, d, rho
        x = np.diff(x)
        d += 1


def uncertainty_estimate(N, m, dev, ci=0.9, noisetype="wp"):
    """Uncertainty of a two-sample deviation ``dev`` at factor m on N phase points (the
    allantools 2014-2016 helper of gradev): EDF from SP 1065 Table 5 (edf_simple) for noisetype
    'wp', 'fp', 'wf', 'ff', 'rf' (else N - 1), the chi-square interval at total confidence ``ci``
    (bounds at (1-ci)/2 and (1+ci)/2), returned as distances from dev: (dev - lo, hi - dev)."""
    alpha = {"wp": 2, "fp": 1, "wf": 0, "ff": -1, "rf": -2}.get(noisetype)
    edf = edf_simple(N, m, alpha) if alpha is not None else float(N) - 1.0
    lo, hi = confidence_interval(dev, edf, ci)
    return dev - lo, hi - dev
