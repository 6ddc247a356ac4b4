#!/usr/bin/env bash
# Installs the built tree into a temporary prefix and builds, against it, with find_package(meridian):
#  - tests/install/consumer, which must run and exit 0;
#  - examples/cpp (the README's C++ example), whose output must hold physics: the solved azimuth
#    within 3 sigma of the scenario's truth, its sigma no smaller than the white-noise part alone
#    (closed form N/(2 sqrt(T) W_z cos L) for four equal dwells; more noise only adds to a GLS
#    variance), the conventional-pole correction -(x_p sin l + y_p cos l) sec L (first order;
#    Mueller 1969), and the grid azimuth = that minus the transverse Mercator convergence
#    gamma = dl sin P [1 + (dl cos P)^2 (1 + 3 n^2 + 2 n^4)/3] (n^2 = e'^2 cos^2 P, WGS84;
#    Snyder 1987, Eq. 8-16 to that order), to 0.01 arcsec.
# Both are built with the build tree's compiler flags (so the sanitizer preset links them with the
# sanitizer runtime). The installed CLI must run, and its man page and bash and zsh completions
# must be installed.
set -euo pipefail
build_dir=$1; src_dir=$2
root=$(cd "$src_dir/../../.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build_dir/CMakeCache.txt"; }
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
configure() {  # SOURCE BUILD
  cmake -S "$1" -B "$2" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER="$(cache CMAKE_CXX_COMPILER)" -DCMAKE_CXX_FLAGS="$(cache CMAKE_CXX_FLAGS)" \
    -DCMAKE_EXE_LINKER_FLAGS="$(cache CMAKE_EXE_LINKER_FLAGS)" >/dev/null
  cmake --build "$2" >/dev/null
}
configure "$src_dir" "$work/build"
"$work/build/consumer"
test -x "$work/prefix/bin/meridian"
"$work/prefix/bin/meridian" --version
for f in share/man/man1/meridian.1 share/bash-completion/completions/meridian share/zsh/site-functions/_meridian; do
  test -s "$work/prefix/$f" || { echo "install: $f is missing" >&2; exit 1; }
done
grep -q '^\.TH MERIDIAN 1' "$work/prefix/share/man/man1/meridian.1"
head -1 "$work/prefix/share/zsh/site-functions/_meridian" | grep -qx '#compdef meridian'
# No absolute path of the source tree may be compiled into the installed library.
if grep -aqF "$root/data" "$work/prefix/lib"*/libmeridian.* 2>/dev/null; then
  echo "install: the installed library embeds the source tree's data path" >&2; exit 1
fi
echo "install: consumer ok"

configure "$root/examples/cpp" "$work/example"
"$work/example/example" "$root/examples/cpp/four-position-45n.toml" 1 | tee "$work/example.txt"
/usr/bin/python3 - "$work/example.txt" <<'PY'
import math, re, sys
text = open(sys.argv[1], encoding="utf-8").read()
def num(pattern):
    m = re.search(pattern, text, re.M)
    if not m:
        sys.exit(f"install: example output lacks /{pattern}/")
    return [float(g) for g in m.groups()]
# examples/cpp/four-position-45n.toml: the truth and the inputs of the closed forms
P, l, xp, yp = math.radians(45.0), math.radians(10.0), 0.10, 0.30
N_dpsh, T_s, Wz = 0.0002, 600.0, 7.292115e-5
truth, = num(r"^true azimuth +([-+0-9.]+) arcsec")
solved, sigma = num(r"^solved azimuth +([-+0-9.]+) arcsec +1 sigma ([0-9.]+) arcsec")
ctp, ctp_sigma, lat_ctp, lon_ctp = num(r"^conventional pole +([-+0-9.]+) arcsec +1 sigma ([0-9.]+) arcsec +at latitude ([-0-9.]+) deg, longitude ([-0-9.]+) deg")
grid, grid_sigma, gamma = num(r"^grid \(UTM 32N\) +([-+0-9.]+) arcsec +1 sigma ([0-9.]+) arcsec +convergence ([-+0-9.]+) deg")
white = math.radians(N_dpsh) / 60.0 / (2.0 * math.sqrt(T_s) * Wz * math.cos(P)) / math.radians(1 / 3600)
fails = []
if abs(solved - truth) > 3 * sigma:
    fails.append(f"solved {solved} is {abs(solved - truth) / sigma:.1f} sigma from the truth {truth}")
if not white * (1 - 1e-3) <= sigma < 10 * white:
    fails.append(f"sigma {sigma} arcsec is not between the white-noise part {white:.4f} and 10 times it")
pm = -(xp * math.sin(l) + yp * math.cos(l)) / math.cos(P)
if abs((ctp - solved) - pm) > 1e-3:
    fails.append(f"conventional-pole correction {ctp - solved:.4f} arcsec, closed form {pm:.4f}")
e2 = 0.00669437999014
n2 = e2 / (1 - e2) * math.cos(math.radians(lat_ctp)) ** 2
dl = math.radians(lon_ctp - 9.0)  # UTM zone 32: central meridian 9 deg E
phi = math.radians(lat_ctp)
gamma_cf = math.degrees(dl * math.sin(phi) * (1 + (dl * math.cos(phi)) ** 2 * (1 + 3 * n2 + 2 * n2 * n2) / 3))
if abs(gamma - gamma_cf) * 3600 > 0.01:
    fails.append(f"convergence {gamma} deg, closed form {gamma_cf:.9f}")
if abs(grid - (ctp - gamma * 3600)) > 0.01:
    fails.append(f"grid {grid} arcsec is not the conventional-pole azimuth less the convergence")
if abs(grid_sigma - ctp_sigma) > 1e-3:
    fails.append(f"grid sigma {grid_sigma} differs from {ctp_sigma} with no latitude, longitude or deflection sigma given")
for f in fails:
    print("FAIL: example:", f)
print(f"install: example ok (error {solved - truth:+.3f} arcsec, {abs(solved - truth) / sigma:.2f} sigma; white part {white:.3f} arcsec)")
sys.exit(1 if fails else 0)
PY

# examples/cpp/live.cpp: the live solver stops at its target (100 arcsec) before the record ends
# (the static-heading sigma of navigation-grade white noise, ARW / (sqrt(T) Omega cos L), reaches 100
# arcsec at ~400 s of the 600), and its final batch solve is within 5 sigma of the true heading.
"$work/example/live" 100 | tee "$work/live.txt"
/usr/bin/python3 - "$work/live.txt" <<'PY'
import re, sys
text = open(sys.argv[1], encoding="utf-8").read()
if "target_met" not in text:
    sys.exit("install: live example never met its target")
m = re.search(r"^final \(strapdown-kalman, (\d+) samples\).*error ([-+][0-9.]+) arcsec = ([-+][0-9.]+) sigma", text, re.M)
if not m:
    sys.exit("install: live example output lacks its final line")
n, err, z = int(m.group(1)), float(m.group(2)), float(m.group(3))
if not (6000 <= n < 60000) or abs(z) > 5:
    sys.exit(f"install: live example stopped at {n} samples with error {err} arcsec = {z} sigma")
print(f"install: live example ok ({n} samples, error {z:+.2f} sigma)")
PY
