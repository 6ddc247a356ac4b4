#!/usr/bin/env python3
"""The default strapdown command on a swaying, vibrating, bumped base, as a user runs it: records
from `meridian simulate-imu` (navigation grade, sway 1 deg at 5-7 s through a lever arm, angular and
linear vibration over 2-20 Hz at 100 Hz, a bump, seismic motion), solved by `meridian solve LOG
--strapdown --latitude-deg L` with no method and no noise model. Each must be within 3 sigma of the
truth file's heading at the solution's epoch_s, with a sigma at most 2x the one `--method kalman`
states given the true white noise (ARW, VRW). Three seeds: a 3-sigma miss has probability 0.3 %
each for an honest sigma.
  usage: MERIDIAN=path/to/meridian check_default_strapdown.py"""
import csv
import json
import os
import subprocess
import sys
import tempfile

M = os.path.abspath(os.environ["MERIDIAN"])
fails = []


def run(args, cwd):
    p = subprocess.run([M] + args, cwd=cwd, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p.stdout


def truth_heading(path, t):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head = rows[0]
    k = head.index("heading_deg") if "heading_deg" in head else 5
    best = min(rows[1:], key=lambda r: abs(float(r[0]) - t))
    return float(best[k])


with tempfile.TemporaryDirectory() as d:
    for seed in (7, 8, 9):
        run(["simulate-imu", "imu.csv", "--latitude-deg", "34", "--heading-deg", "200", "--duration-s", "300",
             "--arw-dpsh", "0.002", "--vrw-m-s-sqrt-h", "0.01", "--sway-amplitude-deg", "1", "1", "1",
             "--sway-period-s", "5", "6", "7", "--vibration-rate-psd-rad2-s2-hz", "1e-7",
             "--vibration-accel-psd-g2-hz", "1e-7", "--vibration-band-hz", "2", "20", "--bump-at-s", "100",
             "--bump-tilt-deg", "0.5", "0.3", "0", "--lever-arm-m", "0.2", "0.1", "0.5", "--seismic",
             "--seed", str(seed)], d)
        a = json.loads(run(["solve", "imu.csv", "--strapdown", "--latitude-deg", "34", "--json"], d))
        k = json.loads(run(["solve", "imu.csv", "--strapdown", "--latitude-deg", "34", "--method", "kalman",
                            "--arw-dpsh", "0.002", "--vrw-m-s-sqrt-h", "0.01", "--json"], d))
        truth = truth_heading(os.path.join(d, "imu.csv.truth.csv"), a["epoch_s"])
        err = ((a["azimuth_deg"] - truth + 180.0) % 360.0 - 180.0) * 3600.0
        z = err / a["sigma_arcsec"]
        ratio = a["sigma_arcsec"] / k["sigma_arcsec"]
        print(f"seed {seed}: {a['method']}, error {err:+.1f} arcsec, sigma {a['sigma_arcsec']:.1f} arcsec "
              f"({z:+.2f} sigma), kalman with the true noise {k['sigma_arcsec']:.1f} arcsec (ratio {ratio:.2f})")
        if abs(z) > 3.0:
            fails.append(f"seed {seed}: error {z:+.2f} sigma")
        if ratio > 2.0:
            fails.append(f"seed {seed}: sigma {ratio:.2f} x the filter's with the true noise model")
        if "periodogram floor" not in a.get("sigma_basis", ""):
            fails.append(f"seed {seed}: sigma_basis does not say how the noise was measured: {a.get('sigma_basis')}")

if fails:
    sys.exit("\n".join(fails))
print("ok")
