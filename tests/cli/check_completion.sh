#!/usr/bin/env bash
# The bash and zsh completion scripts and the man page are generated from the one CLI definition
# and cannot drift from it:
#  - `meridian completion bash` is valid bash and completes every subcommand of `meridian --help`, a
#    subcommand's options and the values of an option that takes one of a set;
#  - `meridian completion zsh` is a `#compdef meridian` script that `zsh -n` accepts and that a real
#    zsh completes the same way (skipped, saying so, without zsh);
#  - `meridian man` is a roff page that `groff -man -ww -z` and `man --warnings -l` read without a
#    warning (each skipped without its program), with a section per subcommand;
#  - for every subcommand, every option `meridian CMD --help` lists is in the bash script's options
#    for CMD, in the zsh function of CMD and in the man page's section of CMD.
#   usage: MERIDIAN=path/to/meridian check_completion.sh
set -u
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }

"$MERIDIAN" completion bash >"$work/bash" || { echo "FAIL: meridian completion bash failed"; exit 1; }
"$MERIDIAN" completion zsh >"$work/_meridian" || { echo "FAIL: meridian completion zsh failed"; exit 1; }
"$MERIDIAN" man >"$work/meridian.1" || { echo "FAIL: meridian man failed"; exit 1; }
subs=$("$MERIDIAN" --help | awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {exit}')
[[ -n "$subs" ]] || { echo "FAIL: no subcommands in meridian --help"; exit 1; }

# --- bash ---
bash -n "$work/bash" || { echo "FAIL: the bash script is not valid bash"; exit 1; }
# shellcheck source=/dev/null
source "$work/bash"
complete_words() {  # the words typed so far (the last one being completed) -> COMPREPLY
  COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMPREPLY=()
  _meridian
}
expect() {  # want words...  (every `want` must be among the completions of words)
  local want=$1; shift
  complete_words "$@"
  [[ " ${COMPREPLY[*]} " == *" $want "* ]] || bad "bash: completing '$*' gives '${COMPREPLY[*]}', not '$want'"
}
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
expect zsh meridian completion ""
expect --version meridian --v

# --- every option of `meridian CMD --help` in all three ---
help_options() {  # CMD -> its option names, one a line, from the left column of --help
  "$MERIDIAN" "$1" --help | awk '/^Options:/ {on = 1; next} on && /^  -/ {print $1}' | tr ',' '\n' | grep '^-'
}
section() {  # CMD FILE -> the man page's section of CMD (from its .SS line to the next .SS or .SH)
  awk -v head=".SS \\\\fBmeridian ${1//-/\\\\-}\\\\fR" '$0 == head {on = 1; next} on && /^\.S[SH] / {exit} on' "$2"
}
n_opts=0
for s in $subs; do
  bash_opts=" $(awk -v s="    $s)" '$0 == s {on = 1; next} on && /opts="/ {sub(/.*opts="/, ""); sub(/".*/, ""); print; exit}' "$work/bash") "
  fn="_meridian_${s//-/_}"
  zsh_fn=$(awk -v f="$fn() {" '$0 == f {on = 1; next} on && /^}/ {exit} on' "$work/_meridian")
  man_sec=$(section "$s" "$work/meridian.1")
  [[ -n "$zsh_fn" ]] || bad "zsh: no function $fn"
  [[ -n "$man_sec" ]] || bad "man: no section for $s"
  for o in $(help_options "$s"); do
    n_opts=$((n_opts + 1))
    [[ "$bash_opts" == *" $o "* ]] || bad "bash: $s has no $o"
    [[ "$zsh_fn" == *")$o["* || "$zsh_fn" == *")$o=["* || "$zsh_fn" == *")*$o=["* ]] || bad "zsh: $fn has no $o"
    [[ "$man_sec" == *"\\fB${o//-/\\-}\\fR"* ]] || bad "man: the section of $s has no $o"
  done
done
echo "options: $n_opts options of $(echo "$subs" | wc -w) subcommands in the bash and zsh scripts and the man page"

# --- zsh ---
head -1 "$work/_meridian" | grep -qx '#compdef meridian' || bad "zsh: the script does not start with #compdef meridian"
if command -v zsh >/dev/null; then
  zsh -n "$work/_meridian" || bad "zsh: the script is not valid zsh (zsh -n)"
  # want<TAB>typed pairs, all completed in one zsh session (compinit once)
  zcases=()
  for s in $subs help; do zcases+=("$s"$'\t'"meridian "); done
  zcases+=(solve$'\t'"meridian sol" --method$'\t'"meridian solve log.csv --meth"
           kalman$'\t'"meridian solve log.csv --method " gls$'\t'"meridian budget x.toml --estimator "
           simulate-imu$'\t'"meridian help simulate-" zsh$'\t'"meridian completion "
           --version$'\t'"meridian --v" --time-column$'\t'"meridian allan x.csv --ti")
  typed=()
  for c in "${zcases[@]}"; do typed+=("${c#*$'\t'}"); done
  zsh -f "$here/zsh_complete.zsh" "$work" "$(dirname "$MERIDIAN")" "$work/cands" "${typed[@]}" ||
    bad "zsh: the completions did not all finish"
  # Split the candidates by line: block k holds what zsh offered for typed[k].
  awk -v dir="$work" 'BEGIN {k = 0} /^END$/ {k++; next} {sub(/^CAND:/, ""); print > (dir "/cand." k)}' "$work/cands"
  k=0
  for c in "${zcases[@]}"; do
    want=${c%%$'\t'*}; line=${c#*$'\t'}
    grep -qxF -- "$want" "$work/cand.$k" 2>/dev/null ||
      bad "zsh: completing '$line' gives '$(tr '\n' ' ' <"$work/cand.$k" 2>/dev/null)', not '$want'"
    k=$((k + 1))
  done
  echo "zsh: zsh -n and ${#zcases[@]} completions checked"
else
  echo "SKIP: zsh is not installed (zsh -n and the zsh completions not checked)"
fi

# --- man ---
for s in $subs; do
  grep -qxF "\\fB${s//-/\\-}\\fR" "$work/meridian.1" || bad "man: SUBCOMMANDS does not list $s"
done
grep -q '^\.SH "EXIT STATUS"' "$work/meridian.1" || bad "man: no EXIT STATUS section"
for code in 0 1 2 3 4; do
  awk '/^\.SH "EXIT STATUS"/ {on = 1} on' "$work/meridian.1" | grep -qx ".B $code" || bad "man: exit status $code missing"
done
if command -v groff >/dev/null; then
  warnings=$(groff -man -ww -z "$work/meridian.1" 2>&1)
  [[ -z "$warnings" ]] || bad "man: groff -man -ww -z warns: $warnings"
  echo "man: groff -man -ww -z: no warnings"
else
  echo "SKIP: groff is not installed"
fi
if command -v man >/dev/null; then
  warnings=$(MANWIDTH=80 man --warnings -l "$work/meridian.1" 2>&1 >/dev/null)
  [[ -z "$warnings" ]] || bad "man: man --warnings -l warns: $warnings"
  echo "man: man --warnings -l: no warnings"
else
  echo "SKIP: man is not installed"
fi
echo "completion: $(echo "$subs" | wc -w) subcommands checked"
exit $fail
