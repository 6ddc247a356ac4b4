"""The meridian package's high-level API: each entry point against the CLI on the same input
(`meridian ... --json`), plus NumPy in/out, errors as ValueError, and the GIL released."""
import json
import math
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import meridian
from conftest import DATA, ROOT

EXAMPLES = ROOT / "examples"


def run_json(cli, *args):
    return json.loads(subprocess.run([cli, *map(str, args), "--json"], check=True, capture_output=True, text=True).stdout)


# ------------------------------------------------------------------------------------------------
# scenarios


def test_scenario_sources_agree():
    path = EXAMPLES / "rhoades-production-45.toml"
    a = meridian.Scenario.from_file(path)
    b = meridian.Scenario.from_toml(path.read_text(), "x.toml")
    assert a.latitude_deg == b.latitude_deg == pytest.approx(45.0)
    assert a.positions == b.positions and len(a.positions) == 4
    d = meridian.Scenario.default()
    assert d.latitude_deg == pytest.approx(45.0) and d.total_s > 0
    c = meridian.Scenario.from_dict({
        "name": "dict",
        "site": {"latitude_deg": 30.0, "longitude_deg": 10.0},
        "platform": {"azimuth_arcsec": 12.0},
        "schedule": {"positions": "four-position", "dwell_s": 60, "sample_rate_hz": 10},
    })
    assert c.name == "dict" and c.latitude_deg == pytest.approx(30.0) and c.dwell_s == [60.0] * 4
    r = meridian.simulate(c, samples=False)
    assert r["azimuth_true_arcsec"] == pytest.approx(12.0)


def test_scenario_errors_name_source_and_key():
    with pytest.raises(ValueError, match=r"x\.toml.*latitude_dgg|latitude_dgg"):
        meridian.Scenario.from_toml('[site]\nlatitude_dgg = 4\n', "x.toml")
    with pytest.raises(meridian.MeridianError):
        meridian.Scenario.from_file(DATA / "bad_unknown_key.toml")
    with pytest.raises(ValueError, match="cannot"):
        meridian.Scenario.from_file("/nonexistent/file.toml")
    with pytest.raises(ValueError):
        meridian.Scenario.from_dict({"site": {"latitude_deg": float("nan")}})


def test_errors_carry_their_field():
    # MeridianError keeps the parts of meridian::Error: the key, the file and line it came from.
    with pytest.raises(meridian.MeridianError) as e:
        meridian.Scenario.from_toml('[site]\nlatitude_deg = 95\n', "x.toml")
    assert (e.value.field, e.value.file, e.value.line) == ("site.latitude_deg", "x.toml", 2)
    assert e.value.fields == ["site.latitude_deg"]
    # A request field: the Python keyword of the same name; no CLI flag in the text.
    with pytest.raises(meridian.MeridianError) as e:
        meridian.montecarlo(DATA / "noise_mixed.toml", trials=10, seed=1, method="fast")
    assert e.value.field == "method" and "--" not in str(e.value)


# ------------------------------------------------------------------------------------------------
# simulate, budget, montecarlo, design against the CLI


@pytest.mark.parametrize("scenario", ["rhoades-production-45.toml", "fog-north-finder.toml"])
def test_simulate_matches_cli(cli, scenario):
    path = EXAMPLES / scenario
    j = run_json(cli, "simulate", path, "--seed", 1972)
    r = meridian.simulate(path, seed=1972)
    for k in ["azimuth_true_arcsec", "azimuth_estimate_arcsec", "azimuth_estimate_exact_arcsec", "error_arcsec"]:
        assert r[k] == pytest.approx(j[k], rel=1e-12, abs=1e-12), k
    np.testing.assert_allclose(r["position_rates_rad_s"], j["position_rates_rad_s"], rtol=1e-13)
    for k in ["e1_arcsec", "e3_arcsec", "e4_arcsec", "e5_arcsec"]:
        assert r["budget"][k] == pytest.approx(j["budget"][k], rel=1e-12, abs=1e-12)
    s = r["samples"]
    assert isinstance(s["rate_rad_s"], np.ndarray) and s["rate_rad_s"].dtype == np.float64
    assert not s["rate_rad_s"].flags.owndata  # moved from the C++ vector, not copied
    assert s["t_s"].shape == s["position"].shape == s["rate_rad_s"].shape
    # the dwell means of the returned samples are the position rates
    for k in range(4):
        sel = s["position"] == k + 1
        assert s["rate_rad_s"][sel].mean() == pytest.approx(r["position_rates_rad_s"][k], rel=1e-9)


def test_simulate_reproduces_the_readme_worked_example():
    r = meridian.simulate(meridian.Scenario.default(), seed=1972)
    assert r["azimuth_estimate_arcsec"] == pytest.approx(23.880384, abs=5e-7)
    assert r["error_arcsec"] == pytest.approx(-6.119616, abs=5e-7)
    assert r["budget"]["e1_arcsec"] == pytest.approx(-0.897858, abs=5e-7)
    assert r["e2_sigma_arcsec"] == pytest.approx(5.156947, abs=5e-7)


def test_budget_matches_cli(cli):
    path = EXAMPLES / "fog-north-finder.toml"
    j = run_json(cli, "budget", path)
    b = meridian.budget(path)
    assert b["total_rss_arcsec"] == pytest.approx(j["total_rss_arcsec"], rel=1e-12)
    assert b["random_total_sigma_arcsec"] == pytest.approx(j["random_total_sigma_arcsec"], rel=1e-12)
    assert isinstance(b["dominant"], str) and b["terms"]


def test_montecarlo_matches_cli(cli):
    path = EXAMPLES / "rhoades-production-45.toml"
    j = run_json(cli, "montecarlo", path, "--trials", 2000, "--seed", 5, "--method", "dwell-means")
    r = meridian.montecarlo(path, trials=2000, seed=5, method="dwell-means", threads=2)
    for k in ["error_mean_arcsec", "error_sigma_arcsec", "random_total_sigma_arcsec", "noise_free_error_arcsec"]:
        assert r[k] == pytest.approx(j[k], rel=1e-12), k
    lo, hi = r["error_sigma_ci_arcsec"]
    assert lo < r["error_sigma_arcsec"] < hi


def test_design_matches_cli(cli):
    path = EXAMPLES / "rhoades-production-45.toml"
    j = run_json(cli, "design", path, "--target-arcsec", 3)
    r = meridian.design(path, 3.0)
    assert (r["best"] is None) == (j["best"] is None)
    if r["best"]:
        assert r["best"]["total_s"] == pytest.approx(j["best"]["total_s"], rel=1e-12)
        assert r["best"]["sigma_arcsec"] == pytest.approx(j["best"]["sigma_arcsec"], rel=1e-12)
    for fam, c in r["curves"].items():
        assert c["total_s"].shape == c["sigma_arcsec"].shape


def test_request_fields_match_cli(cli):
    # The keywords that reach a request field the CLI also sets: the same request, the same numbers.
    path = EXAMPLES / "rhoades-production-45.toml"
    j = run_json(cli, "budget", path, "--estimator", "gls")
    b = meridian.budget(path, estimator="gls")
    assert b["random_total_sigma_arcsec"] == pytest.approx(j["random_total_sigma_arcsec"], rel=1e-12)
    assert b["total_rss_arcsec"] == pytest.approx(j["total_rss_arcsec"], rel=1e-12)
    j = run_json(cli, "montecarlo", path, "--trials", 500, "--seed", 2, "--method", "dwell-means", "--estimator", "ols")
    r = meridian.montecarlo(path, trials=500, seed=2, method="dwell-means", estimator="ols")
    for k in ["error_mean_arcsec", "error_sigma_arcsec", "random_total_sigma_arcsec", "noise_free_error_arcsec"]:
        assert r[k] == pytest.approx(j[k], rel=1e-12), k
    j = run_json(cli, "design", path, "--target-arcsec", 30, "--total-s", 1800, "--carousel-period-s", 30)
    d = meridian.design(path, 30.0, total_s=1800.0, carousel_period_s=30.0)
    assert d["best"] is not None and j["best"] is not None
    assert d["best"]["family"] == j["best"]["family"]
    assert d["best"]["total_s"] == pytest.approx(j["best"]["total_s"], rel=1e-12)
    assert d["best"]["sigma_arcsec"] == pytest.approx(j["best"]["sigma_arcsec"], rel=1e-12)


def test_montecarlo_confidence_sets_the_interval():
    # The same trials at two levels: the mean's normal-theory half-width scales with the quantile
    # z(1 - alpha/2): z(0.995) / z(0.75) = 2.5758293 / 0.6744898 (standard normal tables).
    path = EXAMPLES / "rhoades-production-45.toml"
    a = meridian.montecarlo(path, trials=300, seed=9, method="dwell-means", confidence=0.99)
    b = meridian.montecarlo(path, trials=300, seed=9, method="dwell-means", confidence=0.5)
    assert a["error_mean_arcsec"] == b["error_mean_arcsec"] and (a["confidence"], b["confidence"]) == (0.99, 0.5)
    half = [(r["error_mean_ci_arcsec"][1] - r["error_mean_ci_arcsec"][0]) / 2 for r in (a, b)]
    assert half[0] / half[1] == pytest.approx(2.5758293 / 0.6744898, rel=1e-6)
    with pytest.raises(meridian.MeridianError) as e:
        meridian.montecarlo(path, trials=10, seed=1, confidence=1.0)
    assert e.value.field == "confidence"


def test_simulate_warns_as_the_cli(cli):
    # A predicted IERS polar motion: the scenario's warning, as `meridian simulate` prints it.
    path = DATA / "scenario_eop_predicted.toml"
    p = subprocess.run([cli, "simulate", str(path)], capture_output=True, text=True, check=True)
    r = meridian.simulate(path, samples=False)
    assert any("predicted (P) polar motion" in w for w in r["warnings"])
    assert all(w in p.stderr for w in r["warnings"])


def test_simulate_imu_writes_the_cli_record(cli, tmp_path, monkeypatch):
    # The same request from keywords and from flags: byte-identical record and truth file.
    args = ["--latitude-deg", "34", "--duration-s", "30", "--sample-rate-hz", "50", "--imu-grade", "tactical",
            "--bias-dph", "0.1,0.2,0.3", "--sway-amplitude-deg", "0.5", "0.4", "0.1", "--sway-period-s", "5", "6", "7",
            "--bump-at-s", "12", "--bump-tilt-deg", "0.2", "0.1", "0", "--seed", "11"]
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    cli = os.path.abspath(cli)
    subprocess.run([cli, "simulate-imu", "r.csv", *args], check=True, capture_output=True, cwd=tmp_path / "cli")
    monkeypatch.chdir(tmp_path / "py")
    meridian.simulate_imu("r.csv", latitude_deg=34, duration_s=30, sample_rate_hz=50, imu_grade="tactical",
                          bias_dph=[0.1, 0.2, 0.3], sway_amplitude_deg=[0.5, 0.4, 0.1], sway_period_s=[5, 6, 7],
                          bump_at_s=12, bump_tilt_deg=[0.2, 0.1, 0], seed=11)
    for name in ["r.csv", "r.csv.truth.csv"]:  # (the record names its truth file as given: the same "r.csv...")
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    # the positional form: a static base with white gyro noise, as --arw-dpsh
    subprocess.run([cli, "simulate-imu", str(tmp_path / "s.csv"), "--latitude-deg", "45", "--heading-deg", "30",
                    "--pitch-deg", "1", "--roll-deg", "-2", "--duration-s", "20", "--sample-rate-hz", "50",
                    "--arw-dpsh", "0.01", "--seed", "7"], check=True, capture_output=True)
    meridian._meridian._simulate_imu_log(str(tmp_path / "p.csv"), 45.0, 30.0, 1.0, -2.0, 20.0, 50.0, 0.01, "RFU", 7)
    assert (tmp_path / "p.csv").read_bytes() == (tmp_path / "s.csv").read_bytes()
    with pytest.raises(meridian.MeridianError) as e:
        meridian.simulate_imu(tmp_path / "x.csv", latitude_deg=34, no_noise=True, sway_amplitude_deg=[1, 1, 1])
    assert e.value.field == "sway_amplitude_deg" and "--" not in str(e.value)
    assert not (tmp_path / "x.csv").exists()
    with pytest.raises(TypeError, match="sway_deg"):
        meridian.simulate_imu(tmp_path / "x.csv", latitude_deg=34, no_noise=True, sway_deg=1)


# ------------------------------------------------------------------------------------------------
# solve: arrays and files, single-axis and strapdown, against the CLI


def test_solve_arrays_and_file_match_cli(cli, tmp_path):
    scen = EXAMPLES / "rhoades-production-45.toml"
    log = tmp_path / "run.csv"
    subprocess.run([cli, "simulate", str(scen), "--seed", "3", "--log", str(log)], check=True, capture_output=True)
    j = run_json(cli, "solve", log, "--scenario", scen)
    f = meridian.solve_file(log, scenario=scen)
    assert f["azimuth_arcsec"] == pytest.approx(j["azimuth_arcsec"], rel=1e-12, abs=1e-9)
    assert f["sigma_arcsec"] == pytest.approx(j["sigma_arcsec"], rel=1e-9)
    # the same samples as arrays (full precision: the log prints t to 1e-6 s, rates to 17 digits)
    sim = meridian.simulate(scen, seed=3)
    s = sim["samples"]
    a = meridian.solve(s["t_s"], s["rate_rad_s"], s["position"], scenario=scen)
    assert a["azimuth_arcsec"] == pytest.approx(j["azimuth_arcsec"], abs=1e-6)
    assert a["method"] == j["method"]
    # the solve recovers the truth within its sigma (a handful of sigma at most)
    err = (a["azimuth_arcsec"] + 648000) % 1296000 - 648000 - sim["azimuth_true_arcsec"]
    assert abs(err) < 5 * a["sigma_arcsec"]
    # latitude + schedule instead of a scenario: ordinary least squares (no noise model), within
    # the model's sigma of the GLS answer
    b = meridian.solve(s["t_s"], s["rate_rad_s"], s["position"], latitude_deg=45.0, schedule="four-position")
    assert b["method"] == "least-squares"
    assert abs(b["azimuth_arcsec"] - a["azimuth_arcsec"]) < 3 * a["sigma_arcsec"]


def test_rate_random_walk_keyword_and_its_earlier_name(cli, tmp_path):
    # rrw_dph_per_sqrt_h, the name allan's fit and simulate_imu use, is solve's keyword too; the
    # earlier rrw_dph_sqrt_h gives the same solve (and warns), as an attribute of the request too.
    scen = EXAMPLES / "rhoades-production-45.toml"
    s = meridian.simulate(scen, seed=3)["samples"]
    site = dict(latitude_deg=45.0, schedule="four-position")
    ls = meridian.solve(s["t_s"], s["rate_rad_s"], s["position"], **site)
    new = meridian.solve(s["t_s"], s["rate_rad_s"], s["position"], rrw_dph_per_sqrt_h=0.01, **site)
    with pytest.warns(DeprecationWarning, match="rrw_dph_per_sqrt_h"):
        old = meridian.solve(s["t_s"], s["rate_rad_s"], s["position"], rrw_dph_sqrt_h=0.01, **site)
    assert ls["method"] == "least-squares"  # without a noise model
    assert new["method"] == "generalised-least-squares"  # the keyword reached the request
    assert old["azimuth_arcsec"] == new["azimuth_arcsec"]
    assert old["sigma_arcsec"] == new["sigma_arcsec"]
    with pytest.raises(TypeError), pytest.warns(DeprecationWarning):
        meridian.solve(s["t_s"], s["rate_rad_s"], s["position"], rrw_dph_per_sqrt_h=0.01, rrw_dph_sqrt_h=0.01, **site)
    q = meridian._meridian.SolveRequest()
    with pytest.warns(DeprecationWarning):
        q.rrw_dph_sqrt_h = 0.25
    assert q.rrw_dph_per_sqrt_h == 0.25
    # a log file: the keyword is the CLI's --rrw-dph-per-sqrt-h (the same request, the same numbers)
    log = tmp_path / "run.csv"
    subprocess.run([cli, "simulate", str(scen), "--seed", "3", "--log", str(log)], check=True, capture_output=True)
    j = run_json(cli, "solve", log, "--latitude-deg", 45, "--schedule", "four-position", "--rrw-dph-per-sqrt-h", 0.01)
    f = meridian.solve_file(log, rrw_dph_per_sqrt_h=0.01, **site)
    with pytest.warns(DeprecationWarning):
        g = meridian.solve_file(log, rrw_dph_sqrt_h=0.01, **site)
    assert f["azimuth_arcsec"] == pytest.approx(j["azimuth_arcsec"], rel=1e-12, abs=1e-9)
    assert f["sigma_arcsec"] == pytest.approx(j["sigma_arcsec"], rel=1e-12)
    assert (g["azimuth_arcsec"], g["sigma_arcsec"]) == (f["azimuth_arcsec"], f["sigma_arcsec"])


def test_solve_strapdown_matches_cli(cli, tmp_path):
    log = tmp_path / "imu.csv"
    meridian._meridian._simulate_imu_log(str(log), 45.0, 30.0, 1.0, -2.0, 600.0, 50.0, 0.01, "RFU", 7)
    j = run_json(cli, "solve", log, "--strapdown", "--latitude-deg", 45)
    r = meridian.solve_file(log, strapdown=True, latitude_deg=45.0)
    assert r["azimuth_deg"] == pytest.approx(j["azimuth_deg"], abs=1e-9)
    assert r["pitch_deg"] == pytest.approx(j["pitch_deg"], abs=1e-9)
    assert abs(r["azimuth_deg"] - 30.0) < 0.5
    # arrays: the increments divided by dt are the mean rates / forces
    # the record opens with "# key = value" truth lines: the column names follow them
    truth_lines = sum(1 for line in open(log) if line.startswith("#"))
    d = np.genfromtxt(log, delimiter=",", names=True, skip_header=truth_lines)
    t = d["time_s"]
    dt = np.diff(np.concatenate(([0.0], t)))
    g = np.column_stack([d[f"dtheta_{c}_rad"] for c in "xyz"]) / dt[:, None]
    f = np.column_stack([d[f"dv_{c}_m_s"] for c in "xyz"]) / dt[:, None]
    a = meridian.solve_strapdown(t, g, f, latitude_deg=45.0, axes="RFU")
    assert a["azimuth_deg"] == pytest.approx(r["azimuth_deg"], abs=1e-9)
    assert a["method"] == r["method"]
    # every method, through the same library request as the file (rates = increments / dt, so equal
    # to rounding), with the reason and the basis of the sigma
    for m in ("static", "inertial", "kalman"):
        jm = run_json(cli, "solve", log, "--strapdown", "--latitude-deg", 45, "--method", m)
        am = meridian.solve_strapdown(t, g, f, latitude_deg=45.0, axes="RFU", method=m)
        assert am["azimuth_deg"] == pytest.approx(jm["azimuth_deg"], abs=1e-7), m
        assert am["sigma_arcsec"] == pytest.approx(jm["sigma_arcsec"], rel=1e-6), m
        assert am["sigma_basis"] == jm["sigma_basis"] or m == "static"
    assert a["method_reason"].startswith(("still base", "base motion"))
    k = meridian.solve_strapdown(t, g, f, latitude_deg=45.0, method="kalman", imu_grade="navigation",
                                 target_sigma_arcsec=1e9)
    assert k["time_to_target_s"] is not None and len(k["heading_forward_sigma_deg"]) == len(k["heading_t_s"])


def test_solve_errors():
    with pytest.raises(ValueError, match="latitude"):
        meridian.solve([0.5, 1.5], [0.0, 0.0], [1, 1])
    with pytest.raises(ValueError, match="increase"):
        meridian.solve([1.0, 1.0, 2.0], [0, 0, 0], [1, 2, 3], latitude_deg=45, schedule="four-position")
    with pytest.raises(ValueError, match="as many"):
        meridian.solve([1.0, 2.0], [0.0], [1, 2], latitude_deg=45, schedule="four-position")
    with pytest.raises(ValueError, match=r"shape"):
        meridian.solve_strapdown([0.5, 1.5], np.zeros((2, 2)), np.zeros((2, 3)), latitude_deg=45)
    with pytest.raises(ValueError):
        meridian.solve_file(DATA / "bad_backwards.csv", latitude_deg=45, schedule="four-position")


# ------------------------------------------------------------------------------------------------
# allan: the analysis object against the CLI's JSON


def test_allan_matches_cli(cli):
    y = np.loadtxt(DATA / "allan_nbs14_1000.csv", skiprows=1)
    est = ["oadev", "mdev", "totdev", "mtotdev", "theo1"]
    j = json.loads(subprocess.run([cli, "allan", str(DATA / "allan_nbs14_1000.csv"), "--sample-rate-hz", "1", "--taus", "octave",
                                   "--estimators", ",".join(est), "--json"], check=True, capture_output=True, text=True).stdout)["channels"][0]
    a = meridian.allan(y, rate_hz=1.0, estimators=est, taus="octave")
    np.testing.assert_allclose(a.tau_s, j["tau_s"])
    assert a.noise_alpha.tolist() == j["noise_alpha"] and a.noise_type == j["noise_type"]
    for e in est:
        cli_dev = np.array([np.nan if v is None else v for v in j[e]])
        np.testing.assert_allclose(a[e], cli_dev, rtol=1e-12, equal_nan=True)
        lo = np.array([np.nan if v is None else v for v in j["confidence_bounds"][e]["lo"]])
        np.testing.assert_allclose(a.lo[e], lo, rtol=1e-12, equal_nan=True)
        edf = np.array([np.nan if v is None else v for v in j["edf"][e]])
        np.testing.assert_allclose(a.edf[e], edf, rtol=1e-12, equal_nan=True)
    assert a.gyro["arw_dpsh"] == pytest.approx(j["gyro"]["arw_dpsh"], rel=1e-9)
    assert a.gyro["bias_instability_dph"] == pytest.approx(j["gyro"]["bias_instability_dph"], rel=1e-9, abs=1e-300)
    assert "[gyro.noise" in a.noise_block_toml
    ok = ~np.isnan(a["oadev"])
    assert np.all(a.lo["oadev"][ok] < a["oadev"][ok]) and np.all(a["oadev"][ok] < a.hi["oadev"][ok])


def _white_plus_random_walk(n=20000, seed=7):
    rng = np.random.default_rng(seed)
    return rng.standard_normal(n) * 1e-5 + np.cumsum(rng.standard_normal(n)) * 1e-8


def test_allan_fit_intervals_follow_confidence():
    # The library's fit with the analysis' confidence: a kept term's interval is
    # sqrt(c -/+ z sigma_c) (docs/allan.md), so high^2 - value^2 scales with the normal quantile
    # z((1 + confidence)/2) while the fitted values do not move.
    from statistics import NormalDist
    y = _white_plus_random_walk()
    fits = {c: meridian.allan(y, rate_hz=10.0, taus="log:10", confidence=c).gyro for c in (0.683, 0.95)}
    z = {c: NormalDist().inv_cdf(0.5 * (1 + c)) for c in fits}
    kept = [p for p in fits[0.683]["parameters"] if p["fitted"] and p["sigma"] > 0]
    assert {p["name"] for p in kept} >= {"angle_random_walk", "bias_instability"}
    for p1 in kept:
        p2 = next(p for p in fits[0.95]["parameters"] if p["name"] == p1["name"])
        assert p2["value"] == p1["value"]
        ratio = (p2["high"] ** 2 - p2["value"] ** 2) / (p1["high"] ** 2 - p1["value"] ** 2)
        assert ratio == pytest.approx(z[0.95] / z[0.683], rel=1e-9), p1["name"]


def test_allan_fit_is_the_clis_at_any_confidence(cli, tmp_path):
    # Same data, same confidence: Python's IEEE 952 parameters and intervals are the CLI's (the
    # CLI prints them in deg/sqrt(h) etc.; the ratios low/value, high/value carry no unit).
    y = _white_plus_random_walk()
    f = tmp_path / "y.csv"
    np.savetxt(f, y, header="rate_rad_s", comments="", fmt="%.17g")
    j = json.loads(subprocess.run([cli, "allan", str(f), "--sample-rate-hz", "10", "--taus", "log:10",
                                   "--confidence", "0.95", "--json"], check=True, capture_output=True,
                                  text=True).stdout)["channels"][0]
    g = meridian.allan(y, rate_hz=10.0, taus="log:10", confidence=0.95).gyro
    assert g["omitted_terms"] == j["omitted_terms"]
    cli = list(j["parameters"].values())  # keyed by the CLI's unit names
    assert len(cli) == len(g["parameters"])
    def unitless(params):  # per parameter: significance, and the interval relative to the value
        return sorted((p["significance_sigma"] if "significance_sigma" in p else p["z"],
                       p["low"] / p["value"] if p["fitted"] else None,
                       p["high"] / p["value"] if p["fitted"] else None) for p in params)
    for a, b in zip(unitless(g["parameters"]), unitless(cli)):
        assert a[0] == pytest.approx(b[0], rel=1e-9)
        assert (a[1] is None) == (b[1] is None)
        if a[1] is not None:
            assert a[1] == pytest.approx(b[1], rel=1e-9) and a[2] == pytest.approx(b[2], rel=1e-9)


def test_allan_angle_input_and_published_value():
    # NBS14 10-point phase as angle data (SP 1065: ADEV 91.22945 at tau 1, 115.8082 at tau 2)
    from conftest import NBS14_PHASE
    a = meridian.allan(NBS14_PHASE, rate_hz=1.0, input="angle", estimators="adev,oadev", taus=[1, 2])
    assert a["adev"][0] == pytest.approx(91.22945, abs=2e-5)
    assert a["adev"][1] == pytest.approx(115.8082, abs=2e-4)
    assert a["oadev"][1] == pytest.approx(85.95287, abs=2e-5)


def test_allan_errors():
    with pytest.raises(ValueError, match="bogus"):
        meridian.allan(np.zeros(100), 1.0, estimators=["bogus"])
    with pytest.raises(ValueError, match="whole multiple"):
        meridian.allan(np.random.default_rng(0).standard_normal(100), 1.0, taus=[1.5])
    # the library names its field (the keyword), not the CLI's flag
    with pytest.raises(ValueError, match=r"^taus 'log:0': 'log:K' needs an integer K"):
        meridian.allan(np.zeros(100), 1.0, taus="log:0")
    with pytest.raises(ValueError, match="not finite"):
        meridian.allan([0.0, np.inf, 1.0, 2.0], 1.0)
    with pytest.raises(ValueError):
        meridian.allan(np.zeros((3, 3)), 1.0)
    with pytest.raises(ValueError):
        meridian.allan([1.0, 2.0], 1.0)


# ------------------------------------------------------------------------------------------------
# reduce and eop against the CLI


def test_eop_matches_cli(cli):
    j = run_json(cli, "eop", "builtin", "--at", "2020-06-01T12:00:00Z")
    e = meridian.eop("builtin", "2020-06-01T12:00:00Z")
    assert e["xp_arcsec"] == pytest.approx(j["xp_arcsec"], abs=1e-12)
    assert e["yp_arcsec"] == pytest.approx(j["yp_arcsec"], abs=1e-12)
    assert e["ut1_utc_s"] == pytest.approx(j["ut1_utc_s"], abs=1e-12)
    assert e["predicted"] is False
    with pytest.raises(ValueError):
        meridian.eop("builtin", "1900-01-01")
    with pytest.raises(ValueError, match="Z"):
        meridian.eop("builtin", "2020-06-01T12:00:00")


def test_reduce_matches_cli(cli):
    args = ["reduce", "--azimuth-deg", 30, "--latitude-deg", 45, "--longitude-deg", -71, "--xp-arcsec", 0.2,
            "--yp-arcsec", 0.35, "--xi-arcsec", 3, "--eta-arcsec", -4, "--utm"]
    j = run_json(cli, *args)
    r = meridian.reduce(30, 45, -71, 0.2, 0.35, xi_arcsec=3, eta_arcsec=-4, grid="utm")
    assert r["azimuth_conventional_deg"] == pytest.approx(j["azimuth_ctp_deg"], abs=1e-12)
    assert r["azimuth_geodetic_deg"] == pytest.approx(j["azimuth_geodetic_deg"], abs=1e-12)
    assert r["azimuth_grid_deg"] == pytest.approx(j["azimuth_grid_deg"], abs=1e-12)
    # polar motion from the EOP table
    e = meridian.eop("builtin", "2020-06-01T00:00:00Z")
    q = meridian.reduce(30, 45, -71, eop_file="builtin", at="2020-06-01T00:00:00Z")
    p = meridian.reduce(30, 45, -71, e["xp_arcsec"], e["yp_arcsec"])
    assert q["azimuth_conventional_deg"] == p["azimuth_conventional_deg"]
    with pytest.raises(ValueError, match="deflection"):
        meridian.reduce(30, 45, -71, grid="utm")


def test_python_takes_the_cli_checks():
    # these returned -3.3e15", NaN, a wrong answer from a flattened buffer, or looped forever
    with pytest.raises(ValueError, match="latitude_deg"):
        meridian.reduce(10, 90, 0, 0.1, 0.2)
    with pytest.raises(ValueError, match="azimuth_deg"):
        meridian.reduce(float("nan"), 45, 0)
    with pytest.raises(ValueError, match="xp_arcsec"):
        meridian.reduce(10, 45, 0, 1e300, 0.2)
    with pytest.raises(ValueError, match="utm_zone"):
        meridian.reduce(10, 45, 80, xi_arcsec=0, eta_arcsec=0, grid="utm", utm_zone=3)
    with pytest.raises(ValueError, match="k0"):
        meridian.reduce(10, 45, 0, xi_arcsec=0, eta_arcsec=0, grid="tm", lon0_deg=0, k0=7)
    t = np.arange(8) + 0.5
    with pytest.raises(ValueError, match=r"rate_rad_s: expected a 1-D array.*\(8, 2\)"):
        meridian.solve(t, np.zeros((8, 2)), np.repeat([1, 2, 3, 4], 2), latitude_deg=45, schedule="four-position")
    with pytest.raises(ValueError, match="window_s"):
        meridian.solve(t, np.zeros(8), np.repeat([1, 2, 3, 4], 2), latitude_deg=45, schedule="four-position",
                       window_s=0)
    with pytest.raises(ValueError, match="min_total_s"):
        meridian.design(EXAMPLES / "rhoades-production-45.toml", 10, min_total_s=0)


# ------------------------------------------------------------------------------------------------
# the GIL is released during long computations


def test_gil_released_during_long_calls():
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    x = np.cumsum(np.random.default_rng(0).standard_normal(2_000_000))
    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.05)
    c0 = count[0]
    t0 = time.perf_counter()
    meridian.allan(x, 1.0, input="rate", estimators=["mdev", "totdev", "oadev"], taus="octave")
    dt = time.perf_counter() - t0
    c1 = count[0]
    stop.set()
    t.join()
    # with the GIL held the spinning thread could not run at all during the call
    assert dt > 0.05
    assert c1 - c0 > 1000


def test_detection_settings_are_checked_by_name():
    # a 0-s window held no sample and a NaN passed every comparison (the solve went on to an
    # internal error); the library's request check names the keyword
    n = 6000
    t = np.arange(1, n + 1) * 0.01
    gyro = np.tile([0.0, 5.2e-5, 5.2e-5], (n, 1))
    accel = np.tile([0.0, 0.0, 9.81], (n, 1))
    for bad in (0.0, float("nan"), -1.0):
        with pytest.raises(ValueError, match="window_s"):
            meridian.solve_strapdown(t, gyro, accel, latitude_deg=45, window_s=bad)
    with pytest.raises(ValueError, match="threshold_sigma"):
        meridian.solve_strapdown(t, gyro, accel, latitude_deg=45, threshold_sigma=float("nan"))
    with pytest.raises(ValueError, match="heading_interval_s"):
        meridian.solve_strapdown(t, gyro, accel, latitude_deg=45, heading_interval_s=0)
