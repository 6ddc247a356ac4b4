#!/usr/bin/env bash
# A plot interrupted by SIGINT, SIGTERM or SIGHUP while gnuplot runs leaves nothing behind: not
# its private folder in TMPDIR, not the half-written picture. gnuplot is replaced by a stand-in on
# PATH that waits, so that the signal arrives while the plot is being drawn.
#   usage: MERIDIAN=path/to/meridian plot_signal_cleanup.sh DATA_DIR
set -u
data=$1
root=$(mktemp -d); trap 'rm -rf "$root"' EXIT
mkdir -p "$root/bin"
printf '#!/bin/sh\nsleep 3\n' >"$root/bin/gnuplot"; chmod +x "$root/bin/gnuplot"
fail=0
for sig in INT TERM HUP; do
  w="$root/w$sig"; t="$root/t$sig"; mkdir -p "$w" "$t"
  (cd "$w" && PATH="$root/bin:$PATH" TMPDIR="$t" exec "$MERIDIAN" allan "$data/allan_nbs14_1000.csv" --sample-rate-hz 1 --plot p.svg \
     >/dev/null 2>&1 </dev/null) &
  pid=$!
  for _ in $(seq 50); do compgen -G "$t/meridian-plot-*/plot.gp" >/dev/null && break; sleep 0.1; done
  compgen -G "$t/meridian-plot-*/plot.gp" >/dev/null || { echo "FAIL $sig: the plot never started"; fail=1; }
  kill -"$sig" "$pid"; wait "$pid" 2>/dev/null
  if [[ -n "$(ls -A "$t")" ]]; then echo "FAIL $sig: TMPDIR keeps $(ls -A "$t")"; fail=1; fi
  if [[ -n "$(ls -A "$w")" ]]; then echo "FAIL $sig: work folder keeps $(ls -A "$w")"; fail=1; fi
done
[[ $fail -eq 0 ]] && echo "3 passed, 0 failed"
exit $fail
