"""meridian.OnlineSolver: samples pushed in chunks give, at finish(), the batch result of the array
functions for the same samples; estimate() is the live view (docs/live-api.md)."""
import numpy as np
import pytest

import meridian


def imu_arrays(tmp_path, seconds=300.0, seed=7):
    log = tmp_path / "imu.csv"
    meridian._meridian._simulate_imu_log(str(log), 45.0, 30.0, 1.0, -2.0, seconds, 50.0, 0.01, "RFU", seed)
    truth_lines = sum(1 for line in open(log) if line.startswith("#"))
    d = np.genfromtxt(log, delimiter=",", names=True, skip_header=truth_lines)
    t = d["time_s"]
    dt = np.diff(np.concatenate(([0.0], t)))
    g = np.column_stack([d[f"dtheta_{c}_rad"] for c in "xyz"]) / dt[:, None]
    f = np.column_stack([d[f"dv_{c}_m_s"] for c in "xyz"]) / dt[:, None]
    return t, g, f


def chunks(n, seed):
    rng = np.random.default_rng(seed)
    i = 0
    while i < n:
        k = int(10 ** rng.uniform(0, 3.5))
        yield slice(i, min(n, i + k))
        i += k


def same(a, b):
    for key in ("azimuth_deg", "sigma_arcsec", "sigma_residual_arcsec", "chi2", "dof", "samples_used", "method",
                "warnings", "epoch_s"):
        assert a[key] == b[key], key
    np.testing.assert_array_equal(a["parameters"], b["parameters"])
    np.testing.assert_array_equal(a["covariance"], b["covariance"])


@pytest.mark.parametrize("method", ["static", "kalman", "auto"])
def test_strapdown_final_equals_batch(tmp_path, method):
    t, g, f = imu_arrays(tmp_path)
    batch = meridian.solve_strapdown(t, g, f, latitude_deg=45.0, method=method, imu_grade="tactical")
    s = meridian.OnlineSolver.strapdown(latitude_deg=45.0, method=method, imu_grade="tactical")
    est = [s.estimate()]
    for sl in chunks(len(t), 11):
        s.push(t[sl], g[sl], f[sl])
        est.append(s.estimate())
    final = s.finish()
    same(final, batch)
    assert final["method_reason"] == batch["method_reason"]
    np.testing.assert_array_equal(final["heading_deg"], batch["heading_deg"])
    assert est[0]["state"] == "warming_up" and not est[0]["valid"]
    times = [e["t_s"] for e in est[1:]]
    assert times == sorted(times)
    last = est[-1]
    assert last["valid"] and last["state"] in ("converging", "target_met")
    # the live heading is within a few of its sigma of the simulated 30 deg
    assert abs(last["azimuth_deg"] - 30.0) < 5 * last["sigma_deg"]
    with pytest.raises(ValueError):
        s.push(t[:1] + 1e3, g[:1], f[:1])


def test_single_axis_final_equals_batch():
    scen = meridian.Scenario.default()
    sim = meridian.simulate(scen, seed=3)
    x = sim["samples"]
    batch = meridian.solve(x["t_s"], x["rate_rad_s"], x["position"], scenario=scen)
    s = meridian.OnlineSolver.single_axis(scenario=scen, target_sigma_arcsec=1.01 * batch["sigma_arcsec"])
    est = []
    n = len(x["t_s"])
    for sl in chunks(n, 5):
        s.push(x["t_s"][sl], x["rate_rad_s"][sl], position=x["position"][sl])
        est.append(s.estimate())
    assert est[0]["state"] == "warming_up"
    assert est[0]["current_position"] == 1
    positions = [e["current_position"] for e in est]
    assert sorted(set(positions)) == sorted(set(int(p) for p in x["position"]))
    final = s.finish()
    same(final, batch)


def test_errors():
    s = meridian.OnlineSolver.strapdown(latitude_deg=45.0)
    with pytest.raises(ValueError, match="shape"):
        s.push([0.5, 1.5], np.zeros((2, 2)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="increase"):
        s.push([1.5, 0.5], np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="latitude"):
        meridian.OnlineSolver.strapdown()
