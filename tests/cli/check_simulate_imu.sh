#!/usr/bin/env bash
# simulate-imu's sensor errors per axis, its truth header, its progress line and its atomic,
# streamed output (docs/noise.md "simulate-imu"):
#   - per-axis flags (V or X,Y,Z) and a --noise file ([gyro.noise], [gyro.noise.y], [accel]) land
#     in the "# key = value" header as given; malformed values are refused (usage, exit 2; file, 1);
#   - solve --strapdown reads the record with its header: a noise-free heading comes back exactly;
#   - the progress line appears on a terminal (script(1) gives one) and never on a pipe or file;
#   - a run killed by SIGTERM, or one that cannot write, leaves no file and no temporary.
#   usage: MERIDIAN=path/to/meridian check_simulate_imu.sh
set -u
root=$(mktemp -d "${TMPDIR:-/tmp}/meridian-simimu.XXXXXX")
trap 'rm -rf "$root"' EXIT
cd "$root" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
has() { grep -qxF -- "$2" "$1" || fail "$1 lacks the line '$2'"; }

# Per-axis flags.
"$MERIDIAN" simulate-imu a.csv --latitude-deg 34 --duration-s 2 --arw-dpsh 0.006,0.005,0.004 --bias-dph 0.1 \
  --misalignment-arcsec 1,2,3,4,5,6 --accel-bias-ug 10 20 30 --vrw-m-s-sqrt-h 0.01 --seed 4 2>err.txt ||
  fail "per-axis flags: exit $?: $(cat err.txt)"
has a.csv "# gyro.noise.x.white.arw_dpsh = 0.006"
has a.csv "# gyro.noise.y.white.arw_dpsh = 0.005"
has a.csv "# gyro.noise.z.white.arw_dpsh = 0.004"
has a.csv "# gyro.bias_dph = [0.1, 0.1, 0.1]"
has a.csv "# gyro.misalignment_arcsec = [1, 2, 3, 4, 5, 6]"
has a.csv "# accel.bias_ug = [10, 20, 30]"
has a.csv "# accel.noise.z.white.vrw_m_s_sqrt_h = 0.01"
has a.csv "# site.latitude_deg = 34"
has a.csv "# record.seed = 4"
has a.csv "time_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s"
[[ $(grep -vc '^#' a.csv) -eq 201 ]] || fail "a.csv: expected the column header and 200 rows"
"$MERIDIAN" simulate-imu b.csv --latitude-deg 34 --duration-s 2 --arw-dpsh 0.006,0.005 2>err.txt
[[ $? -eq 2 ]] && grep -q "is not V or X,Y,Z" err.txt || fail "--arw-dpsh with two values: $(cat err.txt)"
[[ -e b.csv ]] && fail "b.csv written by a refused run"

# A noise file: all axes, one axis replaced, accelerometer errors.
cat >noise.toml <<'EOF'
[gyro.noise.white]
arw_dpsh = 0.003
[gyro.noise.y.white]
arw_dpsh = 0.009
[gyro.noise.bias_instability]
bias_instability_dph = 0.01
tau_min_s = 1
tau_max_s = 100
[gyro]
scale_factor_error_ppm = [100, 0, -100]
[accel.noise.white]
vrw_m_s_sqrt_h = 0.02
[accel]
bias_ug = [5, 0, 0]
EOF
"$MERIDIAN" simulate-imu c.csv --latitude-deg 34 --duration-s 2 --noise noise.toml --vrw-m-s-sqrt-h 0.03 2>err.txt ||
  fail "--noise: exit $?: $(cat err.txt)"
has c.csv "# gyro.noise.x.white.arw_dpsh = 0.003"
has c.csv "# gyro.noise.y.white.arw_dpsh = 0.009"
has c.csv "# gyro.noise.z.bias_instability = { bias_instability_dph = 0.01, tau_min_s = 1, tau_max_s = 100, terms_per_decade = 2 }"
has c.csv "# gyro.scale_factor_error_ppm = [100, 0, -100]"
has c.csv "# accel.noise.x.white.vrw_m_s_sqrt_h = 0.03"  # the flag replaces the file's value
has c.csv "# accel.bias_ug = [5, 0, 0]"
printf '[gyro.noise.white]\narw_dpsh = 0.003\n[gyro.noise.q]\n' >bad.toml
"$MERIDIAN" simulate-imu d.csv --latitude-deg 34 --duration-s 2 --noise bad.toml 2>err.txt
[[ $? -eq 1 ]] && grep -q "bad.toml:3: key 'gyro.noise.q': unknown key" err.txt || fail "bad noise file: $(cat err.txt)"
[[ -e d.csv ]] && fail "d.csv written by a refused run"

# The record with its header reads straight into solve: a noise-free heading is exact.
"$MERIDIAN" simulate-imu e.csv --latitude-deg 34 --heading-deg 200 --duration-s 300 --sample-rate-hz 10 --no-noise &&
  "$MERIDIAN" solve e.csv --strapdown --latitude-deg 34 --json >e.json 2>err.txt ||
  fail "solve on a record with a truth header: $(cat err.txt)"
grep -Eq '"azimuth_deg": (199\.99999|200\.00000)' e.json || fail "solve: heading not 200: $(grep azimuth_deg e.json)"

# Progress: a run of a few seconds (seismic motion: many sinusoids per sample).
long=(simulate-imu long.csv --latitude-deg 34 --duration-s 4000 --sample-rate-hz 100 --no-noise --seismic
  --vibration-rate-psd-rad2-s2-hz 1e-9 --seed 2)
"$MERIDIAN" "${long[@]}" 2>err.txt || fail "long run: $(cat err.txt)"
[[ -s err.txt ]] && fail "stderr is not a terminal, yet the run printed: $(head -c 200 err.txt)"
rm -f long.csv long.csv.truth.csv
if command -v script >/dev/null; then
  script -qec "$(printf '%q ' "$MERIDIAN" "${long[@]}")" /dev/null >tty.txt </dev/null ||
    fail "long run on a terminal: $(tail -c 300 tty.txt)"
  grep -Eq 'simulate-imu: [0-9]+ % \([0-9.e]+ of 4e5 samples\), ETA [0-9]+ s' tty.txt ||
    fail "no progress line on a terminal: $(tail -c 300 tty.txt | od -c | head -5)"
  rm -f long.csv long.csv.truth.csv
else
  echo "script(1) not found: the terminal half of the progress check is skipped"
fi

# Killed by SIGTERM while writing: neither the record, the truth file nor a temporary stays.
mkdir kill && (cd kill && exec "$MERIDIAN" "${long[@]}" >/dev/null 2>&1) &
pid=$!
for _ in $(seq 1 200); do compgen -G "kill/long.csv.tmp.*" >/dev/null && break; sleep 0.02; done
# The writer's own pid is in its temporary's name (a subshell may stand between).
tmpfile=$(compgen -G "kill/long.csv.tmp.*" | head -1)
if [[ -n "$tmpfile" ]]; then kill -TERM "${tmpfile##*.tmp.}"; else fail "no temporary appeared"; kill -TERM "$pid"; fi
wait "$pid"
rc=$?
[[ $rc -eq 143 ]] || fail "SIGTERM: exit $rc, expected 143"
for _ in $(seq 1 100); do [[ -z "$(ls -A kill)" ]] && break; sleep 0.02; done
[[ -z "$(ls -A kill)" ]] && rmdir kill || fail "SIGTERM left behind: $(ls -A kill)"
# A folder that does not exist: refused, nothing written.
"$MERIDIAN" simulate-imu no/such/folder/f.csv --latitude-deg 34 --duration-s 2 --no-noise 2>err.txt
[[ $? -eq 1 ]] && grep -q "cannot open for writing" err.txt || fail "missing folder: $(cat err.txt)"

echo "simulate-imu checks: $fails failed"
[[ $fails -eq 0 ]]
