"""Meridian: multiple-position gyrocompassing, from Python.

A thin layer over the C++ library (the extension ``meridian._meridian``): NumPy arrays in and out,
the GIL released during long computations, every library error raised as ``ValueError`` (the
subclass ``meridian.MeridianError``) with the library's message. Units are in every name:
``*_deg``, ``*_arcsec``, ``*_rad_s``, ``*_s``; arrays of samples are SI (rad/s, rad, s).

Entry points
    Scenario.from_file / from_toml / from_dict / default   scenarios (README, "Scenario file")
    simulate(scenario, seed)      exact simulation, the report's estimate, e1..e5, the sample stream
    budget(scenario)              every error term (arcsec), RSS, the dominant term
    montecarlo(scenario, trials, seed)   Monte Carlo of the azimuth error beside the exact sigma
    design(scenario, target_arcsec)      2-, 4-, 8-position and carousel schedules against a target
    simulate_imu(output, latitude_deg=..., ...)   a strapdown IMU record (static or on a moving base)
    solve(t_s, rate_rad_s, ...), solve_strapdown(t_s, gyro, accel, ...), solve_file(path, ...)
    OnlineSolver.strapdown(...) / .single_axis(...)   live: push(t_s, gyro, accel), estimate(), finish()
    allan(data, rate_hz, ...)     SP 1065 deviations, confidence bounds, EDF, noise type, IEEE 952 fit
    reduce(azimuth_deg, ...)      instantaneous -> conventional pole -> geodetic -> grid azimuth
    eop(file, at)                 IERS polar motion and UT1-UTC at a UTC epoch
    meridian.allantools           allantools' API: deviations, EDF, Dataset, Plot, noise, realtime (docs/python.md)

See docs/python.md.
"""
from __future__ import annotations

import os as _os

_here = _os.path.dirname(_os.path.abspath(__file__))
if not _os.environ.get("MERIDIAN_DATA_DIR") and _os.path.isdir(_os.path.join(_here, "data", "eop")):
    # The shipped EOP extracts travel with the package (the library looks beside the executable,
    # which for Python is the interpreter).
    _os.environ["MERIDIAN_DATA_DIR"] = _os.path.join(_here, "data")

from . import _meridian  # noqa: E402
from ._api import (  # noqa: E402
    AllanResult,
    OnlineSolver,
    Scenario,
    allan,
    budget,
    design,
    eop,
    montecarlo,
    reduce,
    simulate,
    simulate_imu,
    solve,
    solve_file,
    solve_strapdown,
)

MeridianError = _meridian.MeridianError
chi2_quantile = _meridian.chi2_quantile

__version__ = "0.1.0"

__all__ = [
    "AllanResult",
    "MeridianError",
    "OnlineSolver",
    "Scenario",
    "allan",
    "budget",
    "chi2_quantile",
    "design",
    "eop",
    "montecarlo",
    "reduce",
    "simulate",
    "simulate_imu",
    "solve",
    "solve_file",
    "solve_strapdown",
]
