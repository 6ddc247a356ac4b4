#!/usr/bin/env bash
# The whole `meridian allan` job on a text log against NumPy's fastest text reader + the octave
# OADEV, in one run; text ingestion alone; memory per sample.
#   bench/compare_allan_text.sh BUILD_DIR [N] [--no-numpy] [--rate-only]     (default N = 1e7)
# Writes N rows "time_s,rate_dph" (bench/make_text_log; with --rate-only one column "rate_dph" of
# ten significant digits, 16.5 bytes a row, read at a fixed 100 Hz), times `meridian allan LOG
# --columns rate_dph --json` (read, uniform-time check, integrate, octave OADEV, noise
# identification, IEEE 952 fit), checks that its OADEV equals NumPy's to 1e-9 and prints both
# times, their ratio, the ingestion rate (bench/ingest_text) and meridian's peak resident memory
# per sample.
set -euo pipefail
build=${1:?usage: compare_allan_text.sh BUILD_DIR [N] [--no-numpy] [--rate-only]}
n=${2:-10000000}
numpy=yes
layout=(--columns rate_dph)
make_flags=()
for a in "${@:3}"; do
  case "$a" in
    --no-numpy) numpy=no ;;
    --rate-only) make_flags=(--rate-only); layout=(--columns rate_dph --sample-rate-hz 100) ;;
    *) echo "compare_allan_text.sh: unknown option $a" >&2; exit 2 ;;
  esac
done
here=$(cd "$(dirname "$0")" && pwd)
data=$(mktemp --suffix=.csv)
trap 'rm -f "$data" "$data.json" "$data.time"' EXIT
"$build/bench/make_text_log" "$(/usr/bin/python3 -c "print(int(float('$n')))")" "$data" "${make_flags[@]}"
bytes=$(stat -c %s "$data")
"$build/bench/ingest_text" "$data" rate_dph > "$data.ingest"
t0=$(date +%s.%N)
/usr/bin/time -f "%M" -o "$data.time" "$build/tools/meridian" allan "$data" "${layout[@]}" --json > "$data.json"
t1=$(date +%s.%N)
py='{}'
[[ "$numpy" == no ]] || py=$(/usr/bin/python3 "$here/allan_text_numpy.py" "$data" 0.01)
/usr/bin/python3 - "$data.json" "$py" "$bytes" "$(cat "$data.time")" "$t0" "$t1" "$(cat "$data.ingest")" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["channels"][0]
p = json.loads(sys.argv[2])
nbytes, rss_kb, t0, t1 = int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
ing = json.loads(sys.argv[7])
secs = t1 - t0
n = c["n_phase_points"] - 1
print(f"N = {n}, {nbytes / 1e6:.0f} MB of text ({nbytes / n:.1f} B/row)")
print(f"ingestion alone (bench/ingest_text, best of 3): {ing['mb_per_s']:.0f} MB/s ({ing['seconds']:.3f} s)")
print(f"whole job, meridian allan: {secs:.3f} s ({nbytes / 1e6 / secs:.0f} MB/s), peak RSS {rss_kb / 1024:.0f} MB "
      f"= {rss_kb * 1024 / n:.1f} B/sample")
if p:
    worst = max(abs(a - b) / b for a, b in zip(c["oadev"], p["oadev"]))
    assert [round(t, 9) for t in c["tau_s"]] == [round(t, 9) for t in p["tau_s"]], "tau sets differ"
    print(f"numpy: loadtxt {p['load_seconds']:.3f} s + oadev {p['oadev_seconds']:.3f} s = {p['seconds']:.3f} s")
    print(f"numpy, allantools' operations: loadtxt {p['load_seconds']:.3f} s + oadev "
          f"{p['allantools_ops_oadev_seconds']:.3f} s = {p['allantools_ops_seconds']:.3f} s")
    print(f"ratio (numpy / meridian, whole job): {p['seconds'] / secs:.1f}x against the lean OADEV, "
          f"{p['allantools_ops_seconds'] / secs:.1f}x against allantools' operations; "
          f"largest relative difference of the deviations: {worst:.2e}")
    sys.exit(0 if worst < 1e-9 else 1)
PY
