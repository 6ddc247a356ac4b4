#!/usr/bin/env bash
# simulate --log interrupted by SIGINT, SIGTERM or SIGHUP: the temporary log is removed, the signal
# is re-raised (status 128 + signal) and no target file appears.
#   usage: MERIDIAN=path/to/meridian signal_cleanup.sh CLI_DATA_DIR
set -u
root=$(mktemp -d "${TMPDIR:-/tmp}/meridian-signal.XXXXXX")
trap 'rm -rf "$root"' EXIT
# About 1e6 samples: several seconds of writing, long enough to be interrupted.
sed -e 's/sample_rate_hz = 50/sample_rate_hz = 5000/' -e 's/dwell_s = 60/dwell_s = 50/' "$1/good.toml" >"$root/long.toml"
fails=0
for sig in INT TERM HUP; do
  dir=$root/$sig; mkdir -p "$dir"
  (cd "$dir" && exec "$MERIDIAN" simulate "$root/long.toml" --log log.csv >/dev/null 2>&1) &
  pid=$!
  # Wait until the temporary exists (the log is streamed: it appears at the start), then interrupt.
  for _ in $(seq 1 200); do compgen -G "$dir/log.csv.tmp.*" >/dev/null && break; sleep 0.05; done
  compgen -G "$dir/log.csv.tmp.*" >/dev/null || { echo "FAIL [$sig]: no temporary appeared"; fails=$((fails + 1)); kill "$pid"; wait "$pid"; continue; }
  kill -s "$sig" "$pid"
  wait "$pid"; rc=$?
  left=$(ls -A "$dir")
  if [[ -n "$left" ]]; then echo "FAIL [$sig]: left behind: $left"; fails=$((fails + 1)); fi
  want=$((128 + $(kill -l "$sig")))
  [[ $rc -eq $want ]] || { echo "FAIL [$sig]: exit $rc, expected $want (signal re-raised)"; fails=$((fails + 1)); }
done
echo "signal cleanup: $fails failed"
[[ $fails -eq 0 ]]
