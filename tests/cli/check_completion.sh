#!/usr/bin/env bash
# `meridian completion bash` is a valid bash script that completes every subcommand of
# `meridian --help`, a subcommand's options and the values of an option that takes one of a set.
#   usage: MERIDIAN=path/to/meridian check_completion.sh
set -u
script=$(mktemp); trap 'rm -f "$script"' EXIT
"$MERIDIAN" completion bash >"$script" || { echo "FAIL: meridian completion bash failed"; exit 1; }
bash -n "$script" || { echo "FAIL: the script is not valid bash"; exit 1; }
# shellcheck source=/dev/null
source "$script"
fail=0
complete_words() {  # the words typed so far (the last one being completed) -> COMPREPLY
  COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMPREPLY=()
  _meridian
}
expect() {  # want words...  (every `want` must be among the completions of words)
  local want=$1; shift
  complete_words "$@"
  [[ " ${COMPREPLY[*]} " == *" $want "* ]] || { echo "FAIL: completing '$*' gives '${COMPREPLY[*]}', not '$want'"; fail=1; }
}
subs=$("$MERIDIAN" --help | awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {exit}')
[[ -n "$subs" ]] || { echo "FAIL: no subcommands in meridian --help"; exit 1; }
for s in $subs; do
  expect "$s" meridian ""
  expect "$s" meridian help ""
  expect --help meridian "$s" --
done
expect budget meridian bud
expect --estimator meridian budget x.toml --est
expect gls meridian budget x.toml --estimator ""
expect dwell-means meridian montecarlo x.toml --method d
expect --strapdown meridian solve log.csv --str
expect kalman meridian solve log.csv --strapdown --method ""
expect bash meridian completion ""
expect --version meridian --v
echo "completion: $(echo "$subs" | wc -w) subcommands checked"
exit $fail
