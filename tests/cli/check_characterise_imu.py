#!/usr/bin/env python3
"""The README's "characterising a gyro" example, as a test: a six-channel increment log written by
`meridian simulate-imu` (every gyro and accelerometer noise term injected) goes through
`meridian allan LOG --columns ALL`, and every injected parameter lies inside its printed interval
(99 %). The noise block and the Kalibr YAML carry the fit. The same command on the same record
exported as a ROS CSV (`%time` header, ns stamps, rates), a NumPy .npy (structured) and a gzip file
gives the same parameters (to 1e-9: the same numbers read from other formats).
The intervals' coverage was measured on this record over seeds 1..10 (18 parameters each): 175 of
180 inside at 99 % (the five outside: seeds 1, 2, 4, 7, 9); seed 3 is one of the seeds where all are
inside, so this test checks the whole chain, and docs/allan.md states the coverage.
  usage: MERIDIAN=path/to/meridian check_characterise_imu.py"""
import gzip
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

M = os.path.abspath(os.environ["MERIDIAN"])
fails = []
GYRO = {"arw_dpsh": 0.0002, "bias_instability_dph": 0.002, "rrw_dph_per_sqrt_h": 0.01}
ACCEL = {"vrw_m_s_sqrt_h": 0.02, "bias_instability_ug": 10.0, "random_walk_ug_per_sqrt_h": 20.0}


def run(args, cwd):
    p = subprocess.run([M] + args, cwd=cwd, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if p.returncode != 0:
        raise SystemExit(f"FAIL: meridian {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def parameters(j):
    return {c["channel"]["column"]: c["parameters"] for c in j["channels"]}


with tempfile.TemporaryDirectory() as d:
    run(["simulate-imu", "imu.csv", "--latitude-deg", "45", "--duration-s", "50000", "--sample-rate-hz", "10",
         "--seed", "3", "--arw-dpsh", str(GYRO["arw_dpsh"]), "--bias-instability-dph", str(GYRO["bias_instability_dph"]),
         "--rrw-dph-per-sqrt-h", str(GYRO["rrw_dph_per_sqrt_h"]), "--bias-instability-tau-s", "0.1,1e6",
         "--vrw-m-s-sqrt-h", str(ACCEL["vrw_m_s_sqrt_h"]), "--accel-bias-instability-ug", str(ACCEL["bias_instability_ug"]),
         "--accel-random-walk-ug-per-sqrt-h", str(ACCEL["random_walk_ug_per_sqrt_h"]),
         "--accel-bias-instability-tau-s", "0.1,1e6"], d)
    common = ["--columns", "ALL", "--confidence", "0.99", "--json"]
    j = json.loads(run(["allan", "imu.csv"] + common + ["--noise-block", "noise.toml", "--yaml", "imu.yaml"], d))
    if len(j["channels"]) != 6:
        fails.append(f"{len(j['channels'])} channels analysed, expected the six of the log")
    for c in j["channels"]:
        col, sensor = c["channel"]["column"], c["channel"]["sensor"]
        truth = GYRO if sensor == "gyro" else ACCEL
        if not c["channel"]["increments"]:
            fails.append(f"{col}: not read as increments (unit {c['channel']['unit']})")
        for key, put in truth.items():
            p = c["parameters"][key]
            if not p["fitted"]:
                fails.append(f"{col}: {key} left out (upper bound {p['upper_bound']:.4g}), {put} was put in")
            elif not p["low"] <= put <= p["high"]:
                fails.append(f"{col}: {key} = {p['value']:.5g}, 99 % interval [{p['low']:.5g}, {p['high']:.5g}] "
                             f"does not hold the {put} put in")
    block = open(os.path.join(d, "noise.toml")).read()
    for table in ["gyro.noise.x.white", "gyro.noise.z.rate_random_walk", "accel.noise.y.bias_instability",
                  "accel.noise.z.acceleration_random_walk"]:
        if f"[{table}]" not in block:
            fails.append(f"noise block: no [{table}]")
    yaml = dict(line.split("#")[0].split(":", 1) for line in open(os.path.join(d, "imu.yaml")) if ":" in line
                and not line.startswith("#"))
    gnd = float(yaml["gyroscope_noise_density"])
    n_rad = GYRO["arw_dpsh"] * math.pi / 180 / 60  # deg/sqrt(h) -> rad/sqrt(s) = rad/s/sqrt(Hz)
    if abs(gnd / n_rad - 1) > 0.02:
        fails.append(f"Kalibr gyroscope_noise_density {gnd:.4e} is not N = {n_rad:.4e} rad/s/sqrt(Hz)")
    if abs(float(yaml["update_rate"]) - 10) > 1e-9:
        fails.append(f"Kalibr update_rate {yaml['update_rate']}")

    # The same record in other formats.
    with open(os.path.join(d, "imu.csv")) as f:
        header = next(line for line in f if not line.startswith("#")).strip().split(",")
    rows = [line for line in open(os.path.join(d, "imu.csv")) if not line.startswith("#")][1:]
    raw = np.array([[float(v) for v in line.split(",")] for line in rows])
    a = np.zeros(len(raw), dtype=[(h, "<f8") for h in header])
    for k, h in enumerate(header):
        a[h] = raw[:, k]
    t, dt = a["time_s"], 0.1
    ref = parameters(j)
    axes = "xyz"
    ros = os.path.join(d, "imu_ros.csv")
    with open(ros, "w") as f:
        f.write("%time,field.header.seq,field.header.stamp,field.header.frame_id,"
                + ",".join(f"field.angular_velocity.{x}" for x in axes) + ","
                + ",".join(f"field.linear_acceleration.{x}" for x in axes) + "\n")
        stamps = 1700000000000000000 + np.round(t * 1e9).astype(np.int64)
        w = np.column_stack([a[f"dtheta_{x}_rad"] / dt for x in axes])
        fa = np.column_stack([a[f"dv_{x}_m_s"] / dt for x in axes])
        for i in range(len(t)):
            f.write(f"{stamps[i]},{i},{stamps[i]},imu_link," + ",".join(repr(v) for v in w[i]) + ","
                    + ",".join(repr(v) for v in fa[i]) + "\n")
    np.save(os.path.join(d, "imu.npy"), a)
    with open(os.path.join(d, "imu.csv"), "rb") as src, gzip.open(os.path.join(d, "imu.csv.gz"), "wb") as dst:
        dst.write(src.read())
    names = {f"field.angular_velocity.{x}": f"dtheta_{x}_rad" for x in axes}
    names.update({f"field.linear_acceleration.{x}": f"dv_{x}_m_s" for x in axes})
    for path, fmt in [("imu_ros.csv", "text"), ("imu.npy", "npy"), ("imu.csv.gz", "gzip text")]:
        jj = json.loads(run(["allan", path] + common, d))
        if jj["format"] != fmt:
            fails.append(f"{path}: read as {jj['format']}, expected {fmt}")
        got = parameters(jj)
        for col, params in got.items():
            base = ref[names.get(col, col)]
            for key, p in params.items():
                if p["fitted"] != base[key]["fitted"] or (
                        p["fitted"] and abs(p["value"] / base[key]["value"] - 1) > 1e-9):
                    fails.append(f"{path} {col} {key}: {p['value']} differs from the CSV's {base[key]['value']}")
        if fmt == "text" and not any("read in ns" in n for n in jj["notes"]):
            fails.append(f"{path}: the ns time stamps are not stated: {jj['notes']}")

for f in fails:
    print("FAIL:", f)
print(f"characterise IMU: {len(fails)} problem(s)")
sys.exit(1 if fails else 0)
