#!/usr/bin/env bash
# Whole-command comparison: the NumPy Monte Carlo a user would write (bench/mc_numpy.py) against
# `meridian montecarlo`, same scenario: four positions at 45 deg, 4 x 150 s at 100 Hz, white
# (0.0001 deg/sqrt(h)) + production Gauss-Markov drift; sample by sample and with exact dwell means.
# Usage: bench/compare_mc.sh [path/to/meridian] [trials] [aggregated_trials]
# Prints wall time of each whole command, the in-process Monte Carlo time, and the ratios
# (aggregated runs: best of REPS=3 interleaved repetitions).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
MERIDIAN=${1:-$here/../build/release/tools/meridian}
TRIALS=${2:-10000}
AGG=${3:-10000000}
PY=/usr/bin/python3   # Debian's python3 with python3-numpy
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/scenario.toml" <<'TOML'
name = "compare_mc: white + production Gauss-Markov, 4 x 150 s at 100 Hz"
[site]
latitude_deg = 45.0
longitude_deg = -71.0
[gyro.noise.white]
arw_dpsh = 0.0001
[gyro.noise.gauss_markov]
preset = "production"
[schedule]
positions = "four-position"
dwell_s = 150.0
sample_rate_hz = 100.0
TOML

# run NAME CMD...: wall time of the whole command, its JSON on stdout saved as $work/NAME.json.
# The clock is bash's $EPOCHREALTIME (no `date` process around the command, which would add a few
# ms to both sides and shrink the ratio of short runs).
run() {
  local name=$1; shift
  local t0 t1
  t0=$EPOCHREALTIME
  "$@" >"$work/$name.json"
  t1=$EPOCHREALTIME
  echo "$t0 $t1" >"$work/$name.wall"
}
field() { $PY -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$work/$1.json" "$2"; }
wall() { awk '{printf "%.3f", $2 - $1}' "$work/$1.wall"; }

echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (shared with other builds)"
run np_samples $PY "$here/mc_numpy.py" --method samples --trials "$TRIALS"
run mer_s1 "$MERIDIAN" montecarlo "$work/scenario.toml" --trials "$TRIALS" --seed 1 --threads 1 --method samples --json
run mer_s2 "$MERIDIAN" montecarlo "$work/scenario.toml" --trials "$TRIALS" --seed 1 --threads 2 --method samples --json
# The aggregated runs are short (< 5 s), so on a shared machine they are interleaved and repeated
# REPS times; the fastest of each is kept (the usual best-of-N for timing under interference).
REPS=${REPS:-3}
best() {  # best NAME: keep the run with the smallest in-process time as NAME
  local name=$1 r
  for r in $(seq 1 "$REPS"); do
    if [[ ! -e "$work/$name.json" ]] || awk -v a="$(field "$name.$r" elapsed_s)" -v b="$(field "$name" elapsed_s)" 'BEGIN{exit !(a < b)}'; then
      cp "$work/$name.$r.json" "$work/$name.json"; cp "$work/$name.$r.wall" "$work/$name.wall"
    fi
  done
}
for r in $(seq 1 "$REPS"); do
  run np_dwell.$r $PY "$here/mc_numpy.py" --method dwell-means --trials "$AGG"
  run mer_d1.$r "$MERIDIAN" montecarlo "$work/scenario.toml" --trials "$AGG" --seed 1 --threads 1 --method dwell-means --json
  run mer_d2.$r "$MERIDIAN" montecarlo "$work/scenario.toml" --trials "$AGG" --seed 1 --threads 2 --method dwell-means --json
done
best np_dwell; best mer_d1; best mer_d2

printf "%-34s %10s %12s %14s %12s\n" "run" "trials" "wall_s" "in-process_s" "variance″²"
for r in np_samples mer_s1 mer_s2 np_dwell mer_d1 mer_d2; do
  printf "%-34s %10s %12s %14.3f %12.4f\n" "$r" "$(field $r trials)" "$(wall $r)" "$(field $r elapsed_s)" "$(field $r error_variance_arcsec2)"
done
echo "exact variance ″²: $(field mer_s1 exact_variance_arcsec2)"
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
echo "samples:     NumPy / meridian(1 thread) = $(ratio "$(wall np_samples)" "$(wall mer_s1)") (wall), $(ratio "$(field np_samples elapsed_s)" "$(field mer_s1 elapsed_s)") (in-process)"
echo "samples:     meridian 1 / 2 threads     = $(ratio "$(field mer_s1 elapsed_s)" "$(field mer_s2 elapsed_s)")"
echo "dwell-means: NumPy / meridian(1 thread) = $(ratio "$(wall np_dwell)" "$(wall mer_d1)") (wall), $(ratio "$(field np_dwell elapsed_s)" "$(field mer_d1 elapsed_s)") (in-process)"
echo "dwell-means: meridian 1 / 2 threads     = $(ratio "$(field mer_d1 elapsed_s)" "$(field mer_d2 elapsed_s)")"
echo "dwell-means: meridian sequences/s (1 thread, in-process) = $(field mer_d1 sequences_per_s)"
