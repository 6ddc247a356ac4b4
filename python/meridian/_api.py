"""The high-level Python API of Meridian (re-exported by ``meridian``)."""
from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np

from . import _meridian

ArrayLike = Union[Sequence[float], np.ndarray]

# --------------------------------------------------------------------------------------------------
# Scenarios


def _toml_value(v: Any, where: str) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"{where}: value {v} is not finite")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(x, where) for x in list(v)) + "]"
    if isinstance(v, np.generic):
        return _toml_value(v.item(), where)
    raise ValueError(f"{where}: cannot write a {type(v).__name__} as TOML")


def _toml_table(d: Mapping[str, Any], prefix: str, out: list) -> None:
    scalars = [(k, v) for k, v in d.items() if not isinstance(v, Mapping) and not _is_table_array(v)]
    tables = [(k, v) for k, v in d.items() if isinstance(v, Mapping)]
    arrays = [(k, v) for k, v in d.items() if _is_table_array(v)]
    if prefix and (scalars or not (tables or arrays)):
        out.append(f"[{prefix}]")
    for k, v in scalars:
        out.append(f"{k} = {_toml_value(v, (prefix + '.' if prefix else '') + k)}")
    for k, v in tables:
        _toml_table(v, f"{prefix}.{k}" if prefix else k, out)
    for k, v in arrays:
        name = f"{prefix}.{k}" if prefix else k
        for item in v:
            out.append(f"[[{name}]]")
            for kk, vv in item.items():
                out.append(f"{kk} = {_toml_value(vv, name + '.' + kk)}")


def _is_table_array(v: Any) -> bool:
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, Mapping) for x in v)


def scenario_toml(d: Mapping[str, Any]) -> str:
    """TOML text of a scenario given as nested dicts (the file's tables as dicts)."""
    out: list = []
    _toml_table(d, "", out)
    return "\n".join(out) + "\n"


class Scenario:
    """A gyrocompass scenario (README, "Scenario file"): site, Earth, platform, gyro, schedule.

    Build one with :meth:`from_file`, :meth:`from_toml`, :meth:`from_dict` or :meth:`default`.
    The same strict checks as the CLI apply: unknown keys, missing required keys, wrong types and
    non-finite values raise ValueError naming the source, line and key.
    """

    __slots__ = ("_sc",)

    def __init__(self, native: "_meridian.Scenario"):
        self._sc = native

    @classmethod
    def from_file(cls, path: Union[str, os.PathLike]) -> "Scenario":
        """Loads a scenario TOML file."""
        return cls(_meridian.Scenario.from_file(os.fspath(path)))

    @classmethod
    def from_toml(cls, text: str, source: str = "<string>") -> "Scenario":
        """Parses scenario TOML text; ``source`` names it in error messages."""
        return cls(_meridian.Scenario.from_toml(text, source))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], source: str = "<dict>") -> "Scenario":
        """A scenario from nested dicts with the file's keys, e.g.
        ``{"site": {"latitude_deg": 45, "longitude_deg": 0}, "schedule": {"positions": "four-position", "dwell_s": 150}}``."""
        return cls.from_toml(scenario_toml(d), source)

    @classmethod
    def default(cls) -> "Scenario":
        """The embedded default scenario: the report's four positions at 45 deg, production-class gyro."""
        return cls(_meridian.Scenario.default())

    @staticmethod
    def default_toml() -> str:
        """TOML text of the embedded default scenario (a starting point)."""
        return _meridian.default_scenario_toml()

    source = property(lambda self: self._sc.source, doc="file name, or '<string>' / '<dict>' / '<embedded default>'")
    name = property(lambda self: self._sc.name, doc="the scenario's label")
    latitude_deg = property(lambda self: self._sc.latitude_deg, doc="astronomic latitude (deg)")
    longitude_deg = property(lambda self: self._sc.longitude_deg, doc="east longitude (deg)")
    gravity_m_s2 = property(lambda self: self._sc.gravity_m_s2, doc="|g| at the site (m/s^2)")
    earth_rate_rad_s = property(lambda self: self._sc.earth_rate_rad_s, doc="Earth rotation rate (rad/s)")
    positions = property(lambda self: self._sc.positions, doc="triad labels 'IRA ORA SRA' per position")
    dwell_s = property(lambda self: self._sc.dwell_s, doc="dwell per position (s)")
    slew_s = property(lambda self: self._sc.slew_s, doc="time between dwells (s)")
    sample_rate_hz = property(lambda self: self._sc.sample_rate_hz, doc="output sample rate (Hz)")
    total_s = property(lambda self: self._sc.total_s, doc="sequence length T (s)")
    has_noise = property(lambda self: self._sc.has_noise, doc="True when [gyro.noise] is given")

    def __repr__(self) -> str:
        return f"<meridian.Scenario {self.name or self.source!r}>"


ScenarioLike = Union[Scenario, str, os.PathLike, Mapping[str, Any]]


def _scenario(s: ScenarioLike) -> "_meridian.Scenario":
    if isinstance(s, Scenario):
        return s._sc
    if isinstance(s, Mapping):
        return Scenario.from_dict(s)._sc
    if isinstance(s, (str, os.PathLike)):
        text = os.fspath(s)
        if "\n" in text or ("=" in text and not os.path.exists(text)):
            return Scenario.from_toml(text)._sc
        return Scenario.from_file(text)._sc
    raise TypeError("scenario: expected a meridian.Scenario, a file path, TOML text or a dict")


# --------------------------------------------------------------------------------------------------
# Gyrocompass jobs


def simulate(scenario: ScenarioLike, seed: int = 1, noise: bool = True, samples: bool = True) -> dict:
    """Exact simulation of a scenario, the report's estimator and the first-order budget.

    Returns a dict: ``position_rates_rad_s`` (array, rad/s), ``azimuth_true_arcsec``,
    ``azimuth_estimate_arcsec`` (the report's -W/(cos L W_z)), ``azimuth_estimate_exact_arcsec``,
    ``error_arcsec``, ``error_exact_arcsec``, ``budget`` (``e1_arcsec`` .. ``e5_arcsec``,
    ``total_first_order_arcsec``, ``second_order_residual_arcsec``), ``e2_sigma_arcsec`` and, with
    ``samples=True``, ``samples``: arrays ``t_s``, ``position`` (1-based), ``rate_rad_s``,
    ``truth_rate_rad_s``, ``input_rate_rad_s``. With a [gyro.noise] model and ``noise=True`` one
    realisation is drawn from ``seed`` (same seed, same samples, as ``meridian simulate --seed``).
    """
    return _meridian._simulate(_scenario(scenario), int(seed), bool(noise), bool(samples))


def budget(scenario: ScenarioLike, estimator: Optional[str] = None) -> dict:
    """Error budget (arcsec), as ``meridian budget``: ``first_order`` (e1..e5), ``noise_terms`` (exact
    1 sigma per [gyro.noise] component, the report's N T/16 beside it), ``terms``, ``total_rss_arcsec``
    and ``dominant``. ``estimator``: "report" (the four positions only), "ols" or "gls"; None: the
    schedule's default (the report's for its four positions, else OLS)."""
    return _meridian._budget(_scenario(scenario), estimator or "")


def montecarlo(scenario: ScenarioLike, trials: int, seed: int, threads: int = 1, method: str = "samples",
               confidence: float = 0.95, estimator: Optional[str] = None) -> dict:
    """Monte Carlo of the azimuth error (``method`` "samples" or "dwell-means"), as ``meridian
    montecarlo``: mean and sigma with confidence intervals (arcsec) beside the exact sigma.
    Bit-identical for any ``threads``. ``estimator`` as for :func:`budget`."""
    return _meridian._montecarlo(_scenario(scenario), int(trials), int(seed), int(threads), method, float(confidence),
                                 estimator or "")


def design(scenario: ScenarioLike, target_arcsec: float, estimator: str = "ols",
           families: Optional[Sequence[str]] = None, min_total_s: float = 40.0, max_total_s: float = 4 * 3600.0,
           total_s: Optional[float] = None, carousel_period_s: float = 60.0) -> dict:
    """Schedule design, as ``meridian design``: sigma (arcsec) against total time for the 2-, 4-,
    8-position and carousel families (``curves``: arrays ``total_s``, ``sigma_arcsec``,
    ``crb_sigma_arcsec``), the shortest schedule meeting ``target_arcsec`` (``best``) or the
    ``reason`` none does. ``total_s`` fixes the length (every family at it, the lowest sigma wins);
    ``carousel_period_s`` is the carousel's nominal revolution time."""
    return _meridian._design(_scenario(scenario), float(target_arcsec), estimator, list(families or []),
                             float(min_total_s), float(max_total_s), None if total_s is None else float(total_s),
                             float(carousel_period_s))


# The per-axis and list fields of the IMU request: one value (all three written axes) or a sequence.
_IMU_LIST_FIELDS = frozenset((
    "arw_dpsh", "bias_instability_dph", "bias_instability_tau_s", "rrw_dph_per_sqrt_h", "gm_sigma_dph", "gm_tau_s",
    "angle_quantum_arcsec", "bias_dph", "scale_factor_error_ppm", "misalignment_arcsec", "vrw_m_s_sqrt_h",
    "accel_bias_instability_ug", "accel_bias_instability_tau_s", "accel_random_walk_ug_per_sqrt_h",
    "velocity_quantum_m_s", "accel_bias_ug", "accel_scale_factor_error_ppm", "accel_misalignment_arcsec",
    "sway_amplitude_deg", "sway_period_s", "vibration_band_hz", "bump_at_s", "bump_tilt_deg", "lever_arm_m"))


def simulate_imu(output: Union[str, os.PathLike], *, latitude_deg: float, longitude_deg: float = 0.0,
                 height_m: float = 0.0, heading_deg: float = 0.0, pitch_deg: float = 0.0, roll_deg: float = 0.0,
                 axes: str = "RFU", duration_s: float = 1800.0, sample_rate_hz: float = 100.0, seed: int = 1,
                 imu_grade: Optional[str] = None, noise_file: Optional[Union[str, os.PathLike]] = None,
                 no_noise: bool = False, truth: Optional[Union[str, os.PathLike]] = None, **fields: Any) -> None:
    """Writes a strapdown IMU record (``time_s``, ``dtheta_[xyz]_rad``, ``dv_[xyz]_m_s``) for
    :func:`solve_file` with ``strapdown=True``, as ``meridian simulate-imu`` (docs/alignment.md).

    The sensor errors: ``imu_grade`` ("navigation", "tactical", "industrial", "consumer"),
    ``noise_file`` (TOML) and any field of the library's request given as a keyword of the same name
    (``arw_dpsh``, ``vrw_m_s_sqrt_h``, ``bias_instability_dph``, ``gm_sigma_dph`` with ``gm_tau_s``,
    ``bias_dph``, ``accel_bias_ug``, ...; per-axis fields take one value for all axes or x, y, z);
    ``no_noise=True`` states a record without random noise. Base motion (which also writes the true
    attitude to ``truth``, default OUTPUT.truth.csv): ``sway_amplitude_deg`` with ``sway_period_s``
    (roll, pitch, yaw), ``vibration_rate_psd_rad2_s2_hz``, ``vibration_accel_psd_g2_hz``,
    ``vibration_band_hz``, ``bump_at_s`` with ``bump_tilt_deg`` and ``bump_relax_s``,
    ``lever_arm_m``, ``seismic``, ``seismic_db_above_nlnm``. The same seed gives the same file as
    the CLI with the same settings."""
    q = _meridian.SimulateImuRequest()
    q.output = os.fspath(output)
    q.latitude_deg = float(latitude_deg)
    q.longitude_deg = float(longitude_deg)
    q.height_m = float(height_m)
    q.heading_deg = float(heading_deg)
    q.pitch_deg = float(pitch_deg)
    q.roll_deg = float(roll_deg)
    q.axes = axes
    q.duration_s = float(duration_s)
    q.sample_rate_hz = float(sample_rate_hz)
    q.seed = int(seed)
    q.imu_grade = imu_grade or ""
    q.noise_file = "" if noise_file is None else os.fspath(noise_file)
    q.no_noise = bool(no_noise)
    q.truth = "" if truth is None else os.fspath(truth)
    for name, value in fields.items():
        if name.startswith("_") or not hasattr(q, name) or name == "progress":
            raise TypeError(f"simulate_imu() got an unexpected keyword argument '{name}'")
        if name in _IMU_LIST_FIELDS:
            value = [float(x) for x in np.atleast_1d(np.asarray(value, dtype=np.float64))]
        setattr(q, name, value)
    _meridian._simulate_imu(q)


def _opt_scenario(s: Optional[ScenarioLike]):
    return None if s is None else _scenario(s)


def solve(t_s: ArrayLike, rate_rad_s: ArrayLike, position: Optional[ArrayLike] = None, *,
          table_angle_deg: Optional[ArrayLike] = None, scenario: Optional[ScenarioLike] = None,
          latitude_deg: Optional[float] = None, height_m: float = 0.0, schedule: Optional[str] = None,
          triads: Optional[Sequence[str]] = None, table_mount: Optional[str] = None, carousel: bool = False,
          fit_drift: bool = False, fit_g_sensitivity: bool = False, detect_disturbance: bool = True,
          window_s: float = 10.0, threshold_sigma: float = 5.0, exclude_disturbed: bool = False,
          rrw_dph_per_sqrt_h: float = 0.0, rrw_dph_sqrt_h: Optional[float] = None) -> dict:
    """Azimuth (deg, arcsec) with its 1 sigma from a single-axis gyro record given as arrays.

    ``t_s``: mid-interval sample times (s), strictly increasing; ``rate_rad_s``: gyro output
    (rad/s); ``position``: 1-based position index per sample (indexed schedules), or
    ``table_angle_deg`` per sample (indexing table / ``carousel=True``). The site, schedule and
    [gyro.noise] come from ``scenario`` (as ``meridian solve --scenario``) or from ``latitude_deg``
    plus ``schedule`` ("four-position", "two-position", "eight-position") or ``triads``.
    ``rrw_dph_per_sqrt_h``: a rate random walk noise model (deg/h/sqrt(h), as :func:`allan` fits
    it; ``meridian solve --rrw-dph-per-sqrt-h``) instead of a scenario's [gyro.noise];
    ``rrw_dph_sqrt_h`` is its earlier, deprecated name.
    """
    q = _request(scenario, latitude_deg, height_m, schedule=schedule, triads=triads, carousel=carousel,
                 fit_drift=fit_drift, fit_g_sensitivity=fit_g_sensitivity, detect_disturbance=detect_disturbance,
                 window_s=window_s, threshold_sigma=threshold_sigma, exclude_disturbed=exclude_disturbed)
    _rate_random_walk(q, rrw_dph_per_sqrt_h, rrw_dph_sqrt_h)
    if table_mount is not None:
        q.settings.table_mount = table_mount
    return _meridian._solve_single_axis_arrays(_f64(t_s), _f64(rate_rad_s), None if position is None else _f64(position),
                                               None if table_angle_deg is None else _f64(table_angle_deg), q)


def solve_strapdown(t_s: ArrayLike, gyro_rad_s: ArrayLike, accel_m_s2: ArrayLike, *,
                    scenario: Optional[ScenarioLike] = None, latitude_deg: Optional[float] = None, height_m: float = 0.0,
                    axes: str = "RFU", method: str = "auto", arw_dpsh: float = 0.0, vrw_m_s_sqrt_h: float = 0.0,
                    imu_grade: Optional[str] = None, gyro_bias_sigma_dph: float = 0.0, accel_bias_sigma_ug: float = 0.0,
                    compensate_tilt_rate: bool = False, heading_interval_s: float = 1.0,
                    target_sigma_arcsec: Optional[float] = None, detect_disturbance: bool = True,
                    window_s: float = 10.0, threshold_sigma: float = 5.0, exclude_disturbed: bool = False) -> dict:
    """Strapdown gyrocompassing: azimuth of the forward axis (deg), pitch, roll, 1 sigma.

    ``gyro_rad_s`` and ``accel_m_s2``: arrays of shape (N, 3), mean rate (rad/s) and specific force
    (m/s^2) per sample in the declared body ``axes`` ("RFU", "FRD", "NED", ...). The arrays go
    through the same library request as a file (``meridian solve --strapdown``): ``method`` is
    "auto" (the default: static on a still base, kalman where the record shows base motion),
    "static", "inertial" or "kalman"; without a noise model (``arw_dpsh``, ``vrw_m_s_sqrt_h`` or
    ``imu_grade``) the sigma comes from the data (``sigma_basis`` says how, ``method_reason`` why
    the method). The result has the heading history (``heading_t_s``, ``heading_deg``,
    ``heading_forward_sigma_deg``, ``time_to_target_s``; docs/alignment.md)."""
    q = _request(scenario, latitude_deg, height_m, compensate_tilt_rate=compensate_tilt_rate,
                 detect_disturbance=detect_disturbance, window_s=window_s, threshold_sigma=threshold_sigma,
                 exclude_disturbed=exclude_disturbed, method=method, method_given=True, imu_grade=imu_grade or "",
                 heading_interval_s=heading_interval_s, target_sigma_arcsec=target_sigma_arcsec)
    _strapdown_settings(q, axes, arw_dpsh, vrw_m_s_sqrt_h, gyro_bias_sigma_dph, accel_bias_sigma_ug)
    return _meridian._solve_strapdown_arrays(_f64(t_s), _f64(gyro_rad_s), _f64(accel_m_s2), q)


class OnlineSolver:
    """The live solver (docs/live-api.md): push samples in any chunking, ``estimate()`` at any moment,
    ``finish()`` for the batch result of every sample pushed (the dict :func:`solve` or
    :func:`solve_strapdown` returns for the same arrays and settings).

    Build one with :meth:`strapdown` or :meth:`single_axis` (the keywords of :func:`solve_strapdown`
    and :func:`solve`). ``push(t_s, gyro, accel=None, position=None, table_angle_deg=None)`` takes
    NumPy arrays as the array functions do: mid-interval times (s), rates (rad/s; strapdown shape
    (n, 3) in the declared ``axes``, with ``accel`` (n, 3) m/s^2; single-axis shape (n,), with
    ``position`` or, for a table (``table_mount`` or ``carousel``), ``table_angle_deg``).
    ``estimate()`` is a dict: ``t_s``, ``valid``, ``azimuth_deg``, ``sigma_deg``, ``sigma_arcsec``,
    ``samples``, ``state`` ("warming_up", "converging", "disturbed", "target_met"), ``method``,
    ``current_position`` and ``next_position`` (indexed schedules)."""

    def __init__(self, solver: "_meridian._OnlineSolver"):
        self._s = solver

    @classmethod
    def strapdown(cls, *, latitude_deg: Optional[float] = None, scenario: Optional[ScenarioLike] = None,
                  height_m: float = 0.0, axes: str = "RFU", method: str = "auto", imu_grade: Optional[str] = None,
                  arw_dpsh: float = 0.0, vrw_m_s_sqrt_h: float = 0.0, gyro_bias_sigma_dph: float = 0.0,
                  accel_bias_sigma_ug: float = 0.0, compensate_tilt_rate: bool = False,
                  detect_disturbance: bool = True, window_s: float = 10.0, threshold_sigma: float = 5.0,
                  exclude_disturbed: bool = False, heading_interval_s: float = 1.0,
                  target_sigma_arcsec: Optional[float] = None) -> "OnlineSolver":
        """A strapdown IMU (method "auto", "static", "inertial" or "kalman"); ``target_sigma_arcsec``
        makes the state "target_met" once the live sigma is below it."""
        q = _request(scenario, latitude_deg, height_m, compensate_tilt_rate=compensate_tilt_rate,
                     detect_disturbance=detect_disturbance, window_s=window_s, threshold_sigma=threshold_sigma,
                     exclude_disturbed=exclude_disturbed, method=method, method_given=True, imu_grade=imu_grade or "",
                     heading_interval_s=heading_interval_s, target_sigma_arcsec=target_sigma_arcsec)
        _strapdown_settings(q, axes, arw_dpsh, vrw_m_s_sqrt_h, gyro_bias_sigma_dph, accel_bias_sigma_ug)
        return cls(_meridian._OnlineSolver(q, True))

    @classmethod
    def single_axis(cls, *, latitude_deg: Optional[float] = None, scenario: Optional[ScenarioLike] = None,
                    height_m: float = 0.0, schedule: Optional[str] = None, triads: Optional[Sequence[str]] = None,
                    table_mount: Optional[str] = None, carousel: bool = False, fit_drift: bool = False,
                    fit_g_sensitivity: bool = False, detect_disturbance: bool = True, window_s: float = 10.0,
                    threshold_sigma: float = 5.0, exclude_disturbed: bool = False,
                    target_sigma_arcsec: Optional[float] = None) -> "OnlineSolver":
        """A single-axis gyro: an indexed schedule (``schedule``, ``triads`` or a scenario's) by position
        index, or a table (``table_mount``, e.g. "+N +E +D"; ``carousel=True`` for continuous rotation)."""
        q = _request(scenario, latitude_deg, height_m, schedule=schedule, triads=triads, carousel=carousel,
                     fit_drift=fit_drift, fit_g_sensitivity=fit_g_sensitivity, detect_disturbance=detect_disturbance,
                     window_s=window_s, threshold_sigma=threshold_sigma, exclude_disturbed=exclude_disturbed,
                     target_sigma_arcsec=target_sigma_arcsec)
        if table_mount is not None or carousel:  # table mode: the gyro axes from the table angle
            q.settings.table_angle_column = "table_angle_deg"
            q.settings.table_angle_unit = "deg"
            if table_mount is not None:
                q.settings.table_mount = table_mount
        return cls(_meridian._OnlineSolver(q, False))

    def push(self, t_s: ArrayLike, gyro: ArrayLike, accel: Optional[ArrayLike] = None,
             position: Optional[ArrayLike] = None, table_angle_deg: Optional[ArrayLike] = None) -> None:
        """Samples in time order (any chunking; see the class)."""
        f64 = lambda a: None if a is None else np.ascontiguousarray(a, dtype=np.float64)  # noqa: E731
        self._s.push(f64(np.atleast_1d(t_s)), f64(gyro), f64(accel), f64(position), f64(table_angle_deg))

    def estimate(self) -> dict:
        """The live estimate of what was pushed so far (cheap: no pass over the record)."""
        return self._s.estimate()

    def finish(self) -> dict:
        """The batch solution of every sample pushed; the solver takes no more samples."""
        return self._s.finish()


def solve_file(path: Union[str, os.PathLike], *, scenario: Optional[ScenarioLike] = None,
               latitude_deg: Optional[float] = None, height_m: float = 0.0, schedule: Optional[str] = None,
               triads: Optional[Sequence[str]] = None, strapdown: bool = False, time_column: Optional[str] = None,
               sample_rate_hz: Optional[float] = None, gyro_columns: Optional[Sequence[str]] = None,
               gyro_unit: Optional[str] = None, accel_columns: Optional[Sequence[str]] = None,
               accel_unit: Optional[str] = None, position_column: str = "position",
               table_angle_column: Optional[str] = None, table_angle_unit: str = "deg", table_mount: str = "+N +E +D",
               carousel: bool = False, axes: str = "RFU", fit_drift: bool = False, fit_g_sensitivity: bool = False,
               compensate_tilt_rate: bool = False, vrw_m_s_sqrt_h: float = 0.0, gyro_bias_sigma_dph: float = 0.0,
               accel_bias_sigma_ug: float = 0.0, detect_disturbance: bool = True, window_s: float = 10.0,
               threshold_sigma: float = 5.0, exclude_disturbed: bool = False, max_gap_factor: float = 1.5,
               rrw_dph_per_sqrt_h: float = 0.0, rrw_dph_sqrt_h: Optional[float] = None) -> dict:
    """Azimuth from a recorded log file (CSV or whitespace; docs/solve.md "Log formats"), streamed
    by the library's reader with every check of ``meridian solve`` (errors name file and line).

    Defaults follow the CLI: time column ``time_s`` or ``t_s`` if present, gyro column
    ``rate_rad_s`` (single-axis) or ``dtheta_{x,y,z}_rad`` / ``dv_{x,y,z}_m_s`` (strapdown), units
    from the column-name suffix unless ``gyro_unit`` / ``accel_unit`` are given;
    ``rrw_dph_per_sqrt_h`` (``rrw_dph_sqrt_h`` deprecated) as for :func:`solve`."""
    q = _request(scenario, latitude_deg, height_m, schedule=schedule, triads=triads, carousel=carousel,
                 fit_drift=fit_drift, fit_g_sensitivity=fit_g_sensitivity, compensate_tilt_rate=compensate_tilt_rate,
                 detect_disturbance=detect_disturbance, window_s=window_s, threshold_sigma=threshold_sigma,
                 exclude_disturbed=exclude_disturbed)
    q.log = os.fspath(path)
    st = q.settings
    if strapdown:
        st.strapdown = True
    st.time_column = time_column
    st.sample_rate_hz = sample_rate_hz
    if gyro_columns is not None:
        st.gyro_columns = list(gyro_columns)
    st.gyro_unit = gyro_unit
    if accel_columns is not None:
        st.accel_columns = list(accel_columns)
    st.accel_unit = accel_unit
    # Settings at their defaults stay unset, so that a scenario's [log] values apply.
    if position_column != "position":
        st.position_column = position_column
    st.table_angle_column = table_angle_column
    if table_angle_unit != "deg":
        st.table_angle_unit = table_angle_unit
    if table_mount != "+N +E +D":
        st.table_mount = table_mount
    if max_gap_factor != 1.5:
        st.max_gap_factor = float(max_gap_factor)
    _strapdown_settings(q, axes, 0.0, vrw_m_s_sqrt_h, gyro_bias_sigma_dph, accel_bias_sigma_ug)
    _rate_random_walk(q, rrw_dph_per_sqrt_h, rrw_dph_sqrt_h)
    return _meridian._solve_request(q)


def _f64(a: ArrayLike) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def _request(scenario: Optional[ScenarioLike], latitude_deg: Optional[float], height_m: float, *,
             triads: Optional[Sequence[str]] = None, schedule: Optional[str] = None, **fields: Any) -> Any:
    """The library's SolveRequest (solve_request.hpp) from keyword arguments of the same names."""
    q = _meridian.SolveRequest()
    q.scenario = _opt_scenario(scenario)
    q.latitude_deg = None if latitude_deg is None else float(latitude_deg)
    q.height_m = float(height_m)
    q.schedule = schedule or ""
    if triads is not None:
        q.triads = list(triads)
    for name, value in fields.items():
        setattr(q, name, value)
    return q


def _rate_random_walk(q: Any, rrw_dph_per_sqrt_h: float, rrw_dph_sqrt_h: Optional[float]) -> None:
    """The request's rate random walk (deg/h/sqrt(h)), left unset at 0 so that a scenario's
    [gyro.noise] applies; ``rrw_dph_sqrt_h``, the keyword's earlier name, still works and warns."""
    if rrw_dph_sqrt_h is not None:
        warnings.warn("the keyword rrw_dph_sqrt_h is now rrw_dph_per_sqrt_h", DeprecationWarning, stacklevel=3)
        if rrw_dph_per_sqrt_h != 0:
            raise TypeError("give rrw_dph_per_sqrt_h or its earlier name rrw_dph_sqrt_h, not both")
        rrw_dph_per_sqrt_h = rrw_dph_sqrt_h
    if rrw_dph_per_sqrt_h != 0:
        q.rrw_dph_per_sqrt_h = float(rrw_dph_per_sqrt_h)
        q.gyro_noise_source = "arguments"


def _strapdown_settings(q: Any, axes: str, arw_dpsh: float, vrw_m_s_sqrt_h: float, gyro_bias_sigma_dph: float,
                        accel_bias_sigma_ug: float) -> None:
    """The strapdown noise settings, unset at their defaults (0) so that a scenario's [log] values apply."""
    st = q.settings
    if axes != "RFU":
        st.axes = axes
    if arw_dpsh != 0:
        q.arw_dpsh = float(arw_dpsh)  # the request makes it a white noise model
        q.gyro_noise_source = "arguments"
    if vrw_m_s_sqrt_h != 0:
        st.vrw_m_s_sqrt_h = float(vrw_m_s_sqrt_h)
    if gyro_bias_sigma_dph != 0:
        st.gyro_bias_sigma_dph = float(gyro_bias_sigma_dph)
    if accel_bias_sigma_ug != 0:
        st.accel_bias_sigma_ug = float(accel_bias_sigma_ug)


# --------------------------------------------------------------------------------------------------
# Allan analysis


@dataclass
class AllanResult:
    """One Allan analysis (``meridian allan``): per estimator, deviations with chi-square
    confidence bounds and EDF at each averaging time, the noise type found there and the IEEE Std
    952 parameters fitted to OADEV.

    Arrays are aligned with ``tau_s``; NaN where an estimator has no term. Deviations are in the
    data's rate unit (rad/s for SI rate input); TDEV, TTOT, MTIE and TIE rms in its angle unit.
    """

    tau0_s: float
    n_phase: int
    confidence: float
    m: np.ndarray
    tau_s: np.ndarray
    deviation: dict
    lo: dict
    hi: dict
    edf: dict
    n_terms: dict
    estimator_tau_s: dict
    noise_alpha: np.ndarray
    noise_type: list
    noise_id_method: list
    gyro: Optional[dict] = None
    noise_block_toml: Optional[str] = None
    estimators: list = field(default_factory=list)

    def __getitem__(self, estimator: str) -> np.ndarray:
        """The deviations of one estimator (``result["oadev"]``)."""
        return self.deviation[estimator]


def allan(data: ArrayLike, rate_hz: float, input: str = "rate", estimators: Union[str, Sequence[str]] = ("oadev",),
          taus: Union[str, Sequence[float]] = "octave", confidence: float = 0.683, gm_terms: int = 0) -> AllanResult:
    """NIST SP 1065 stability analysis of a gyro record (docs/allan.md), as ``meridian allan``.

    ``data``: rate samples (rad/s; ``input="rate"``) or integrated angle samples (rad;
    ``input="angle"``) at ``rate_hz``. ``estimators``: any of adev, oadev, mdev, tdev, hdev, ohdev,
    totdev, mtotdev, ttotdev, htotdev, theo1, mtie, tierms, pdev (a list or a comma string).
    ``taus``: "octave", "decade", "all", "log:K" or a list of tau (s, whole multiples of 1/rate_hz).
    ``confidence``: level of the chi-square intervals (0.683: one sigma). ``gm_terms``: Gauss-Markov
    terms in the IEEE 952 fit (0-2). The fit is in ``gyro`` (``arw_dpsh``,
    ``bias_instability_dph``, ``rrw_dph_per_sqrt_h``, ``quantization_q_arcsec``, ...) and as a
    ``[gyro.noise]`` block in ``noise_block_toml``.
    """
    if isinstance(estimators, str):
        estimators = [e.strip() for e in estimators.split(",")]
    if not isinstance(taus, str):
        taus = ",".join(repr(float(t)) for t in taus)
    x = np.ascontiguousarray(data, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"data must be one-dimensional, got shape {x.shape}")
    r = _meridian._analyse(x, float(rate_hz), input, list(estimators), taus, float(confidence), int(gm_terms))
    curves = r["curves"]
    return AllanResult(
        tau0_s=r["tau0_s"], n_phase=r["n_phase"], confidence=r["confidence"], m=r["m"], tau_s=r["tau_s"],
        deviation={k: c["deviation"] for k, c in curves.items()}, lo={k: c["lo"] for k, c in curves.items()},
        hi={k: c["hi"] for k, c in curves.items()}, edf={k: c["edf"] for k, c in curves.items()},
        n_terms={k: c["n_terms"] for k, c in curves.items()}, estimator_tau_s={k: c["tau_s"] for k, c in curves.items()},
        noise_alpha=r["noise_alpha"], noise_type=list(r["noise_type"]), noise_id_method=list(r["noise_id_method"]),
        gyro=r["gyro"], noise_block_toml=r["noise_block_toml"], estimators=list(curves.keys()))


# --------------------------------------------------------------------------------------------------
# Geodesy


def reduce(azimuth_deg: float, latitude_deg: float, longitude_deg: float, xp_arcsec: float = 0.0,
           yp_arcsec: float = 0.0, *, xi_arcsec: Optional[float] = None, eta_arcsec: Optional[float] = None,
           zenith_deg: float = 90.0, grid: Optional[str] = None, utm_zone: Optional[int] = None,
           lon0_deg: Optional[float] = None, k0: float = 0.9996, eop_file: Optional[str] = None,
           at: Optional[str] = None) -> dict:
    """The reduction chain of a gyro azimuth (docs/geodesy.md): instantaneous astronomic ->
    conventional pole (polar motion ``xp_arcsec``, ``yp_arcsec``, or from ``eop_file`` at UTC ``at``)
    -> geodetic (Laplace; deflection ``xi_arcsec``, ``eta_arcsec``) -> grid (``grid="utm"`` or
    ``"tm"`` with ``lon0_deg``, ``k0``). Returns the azimuths (deg) and corrections (arcsec)."""
    if (eop_file is None) != (at is None):
        raise ValueError("give both eop_file and at (or neither)")
    if eop_file is not None:
        if xp_arcsec or yp_arcsec:
            raise ValueError("give either xp_arcsec/yp_arcsec or eop_file/at, not both")
        e = eop(eop_file, at)
        xp_arcsec, yp_arcsec = e["xp_arcsec"], e["yp_arcsec"]
    return _meridian._reduce(float(azimuth_deg), float(latitude_deg), float(longitude_deg), float(xp_arcsec),
                             float(yp_arcsec), xi_arcsec, eta_arcsec, float(zenith_deg), grid, utm_zone, lon0_deg, float(k0))


def eop(file: Union[str, os.PathLike], at: str, bulletin: str = "A") -> dict:
    """IERS polar motion (arcsec) and UT1-UTC (s) interpolated to a UTC epoch (ISO 8601 with "Z",
    or a date). ``file``: an IERS 14 C04, 20 C04 or finals2000A file, or "builtin" (the shipped
    finals2000A extract, 2018-2027). ``predicted`` says whether a predicted row was used."""
    return _meridian._eop(os.fspath(file), at, bulletin)
