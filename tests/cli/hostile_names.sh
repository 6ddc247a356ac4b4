#!/usr/bin/env bash
# Output and input paths with shell and gnuplot metacharacters, a newline, a space and non-ASCII:
# every command that writes a file (--plot, --output, --log, --csv, --noise-block, simulate-imu's
# output) and every command whose plot title carries a file name must either write exactly the
# file it was asked for or fail cleanly, and must never run a command (no PWNED file anywhere) nor
# leave a temporary file behind (in the work folder or in TMPDIR).
#   usage: MERIDIAN=path/to/meridian hostile_names.sh DATA_DIR
set -u
data=$1
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
nl=$'\n'
names=("q'uote" 'dq"uote' 'back\slash' 'sub$(touch PWNED)st' 'semi;touch PWNED;colon'
       'tick`touch PWNED`tick' "new${nl}line" 'sp ace' 'ünï-北' "x'; system(\"touch PWNED\"); print '")
fails=0; runs=0
# check NAME EXPECTED_FILE COMMAND...: runs in a fresh folder holding the test inputs.
check() {
  local label=$1 want=$2; shift 2
  local dir="$root/w$runs" tmp="$root/t$runs"
  runs=$((runs + 1))
  mkdir -p "$dir" "$tmp"
  cp "$data/four.csv" "$data/noisy.toml" "$data/good.toml" "$data/allan_nbs14_1000.csv" "$dir/"
  local before; before=$(cd "$dir" && ls -A | LC_ALL=C sort)
  (cd "$dir" && TMPDIR="$tmp" "$MERIDIAN" "$@" >"$root/out" 2>"$root/err" </dev/null)
  local rc=$?
  local bad=""
  if find "$root" -name 'PWNED*' | grep -q .; then bad+=" a command ran (PWNED created);"; find "$root" -name 'PWNED*' -delete; fi
  [[ -e "$HOME/PWNED" || -e /tmp/PWNED ]] && bad+=" PWNED outside the folder;"
  if [[ -n "$(ls -A "$tmp")" ]]; then bad+=" TMPDIR not empty: $(ls -A "$tmp" | tr '\n' ' ');"; fi
  local after; after=$(cd "$dir" && ls -A | LC_ALL=C sort)
  local added; added=$(comm -13 <(printf '%s\n' "$before") <(printf '%s\n' "$after"))
  if [[ $rc -eq 0 ]]; then
    if [[ -n "$want" ]]; then
      [[ -s "$dir/$want" ]] || bad+=" exit 0 but '$want' is missing or empty;"
      local expect_added; expect_added=$(printf '%s\n' "$want" | head -1)
      # Only the requested file (its first path component for a folder) may appear.
      local others; others=$(printf '%s\n' "$added" | grep -vxF -- "${want%%/*}" || true)
      [[ -z "$others" ]] || bad+=" other files created: $others;"
    fi
  elif [[ $rc -eq 1 ]]; then
    grep -q "meridian: error:" "$root/err" || bad+=" exit 1 without an error message;"
    [[ -z "$added" ]] || bad+=" failed but left files: $added;"
  else
    bad+=" exit $rc: $(head -c 300 "$root/err");"
  fi
  if [[ -n "$bad" ]]; then echo "FAIL [$label] $(printf '%q' "$want"):$bad"; fails=$((fails + 1)); fi
}
for n in "${names[@]}"; do
  check "allan --plot" "$n.svg" allan allan_nbs14_1000.csv --sample-rate-hz 10 --unit deg/h --plot "$n.svg"
  check "allan --noise-block" "$n.toml" allan allan_nbs14_1000.csv --sample-rate-hz 10 --unit deg/h --noise-block "$n.toml"
  check "budget --plot" "$n.svg" budget noisy.toml --sweep latitude_deg=0:80:40 --plot "$n.svg"
  check "budget --csv" "$n.csv" budget noisy.toml --sweep latitude_deg=0:80:40 --csv "$n.csv"
  check "design --plot" "$n.png" design noisy.toml --target-arcsec 300 --families two-position,four-position --plot "$n.png"
  check "solve --plot" "$n.svg" solve four.csv --schedule four-position --latitude-deg 45 --plot "$n.svg"
  check "simulate --log" "$n.csv" simulate good.toml --log "$n.csv"
  check "simulate-imu" "$n.csv" simulate-imu "$n.csv" --latitude-deg 45 --duration-s 2 --sample-rate-hz 10 --arw-dpsh 0.01
  check "reproduce --output" "$n/reproduction.md" reproduce --output "$n" --no-plots
  # A log whose own name is hostile: its name goes into the plot titles.
  dir="$root/in$runs"; mkdir -p "$dir"; cp "$data/four.csv" "$dir/$n.csv"; cp "$data/allan_nbs14_1000.csv" "$dir/$n.dat"
  check "solve LOG title" "out.svg" solve "$dir/$n.csv" --schedule four-position --latitude-deg 45 --plot out.svg
  check "allan LOG title" "out.svg" allan "$dir/$n.dat" --sample-rate-hz 10 --unit deg/h --plot out.svg
done
echo "$((runs - fails)) passed, $fails failed"
[[ $fails -eq 0 ]]
