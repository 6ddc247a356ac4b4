#!/usr/bin/env bash
# solve's rate random walk is --rrw-dph-per-sqrt-h, the name of simulate-imu, the noise files and
# allan's fit; the earlier --rrw-dph-sqrt-h is a second name of the same option. On a small
# simulated log both give the same bytes, and the coefficient does reach the solve (the sigma
# differs from the run without it); a bad value is told by the option's name.
#   usage: MERIDIAN=path/to/meridian check_rrw_names.sh CLI_DATA_DIR
set -u
d=$(mktemp -d "${TMPDIR:-/tmp}/meridian-rrw.XXXXXX")
trap 'rm -rf "$d"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$MERIDIAN" simulate "$1/good.toml" --seed 5 --log "$d/run.csv" >/dev/null || fail "simulate"
solve=("$MERIDIAN" solve "$d/run.csv" --latitude-deg -30 --schedule four-position --arw-dpsh 0.005 --json)
"${solve[@]}" --rrw-dph-per-sqrt-h 0.02 >"$d/new.json" || fail "solve --rrw-dph-per-sqrt-h"
"${solve[@]}" --rrw-dph-sqrt-h 0.02 >"$d/old.json" || fail "solve --rrw-dph-sqrt-h"
"${solve[@]}" >"$d/none.json" || fail "solve without RRW"
cmp "$d/new.json" "$d/old.json" || fail "the two names of the option give different JSON"
cmp -s "$d/new.json" "$d/none.json" && fail "the RRW coefficient changed nothing: it did not reach the solve"
for flag in --rrw-dph-per-sqrt-h --rrw-dph-sqrt-h; do
  err=$("${solve[@]}" "$flag" -1 2>&1 >/dev/null)
  rc=$?
  [[ $rc -eq 1 ]] || fail "$flag -1: exit $rc, expected 1"
  grep -q -- "--rrw-dph-per-sqrt-h -1: expected a finite value >= 0" <<<"$err" || fail "$flag -1: $err"
  grep -q "rrw_dph" <<<"$err" && fail "$flag -1: the message names the field, not the flag: $err"
done
"$MERIDIAN" solve --help | grep -q -- "--rrw-dph-per-sqrt-h,--rrw-dph-sqrt-h" || fail "--help lacks the two names"
echo "rrw names: same JSON ($(wc -c <"$d/new.json") bytes), sigma $(grep -o '"sigma_arcsec": [0-9.e+-]*' "$d/new.json") with RRW, $(grep -o '"sigma_arcsec": [0-9.e+-]*' "$d/none.json") without"
