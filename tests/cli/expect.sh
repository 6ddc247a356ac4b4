#!/usr/bin/env bash
# Runs $MERIDIAN with the arguments after "--" and checks what it did.
#   --exit N          expected exit status (default 0)
#   --stdout REGEX    stdout must match (grep -E); may repeat
#   --stderr REGEX    stderr must match (grep -E); may repeat
#   --no-stdout REGEX stdout must not match (grep -E); may repeat
#   --no-stderr REGEX stderr must not match (grep -E); may repeat
#   --absent FILE     FILE must not exist afterwards (checked also for FILE.tmp.*)
#   --exists FILE     FILE must exist afterwards
#   --json-key KEY    stdout must be JSON with this top-level key (python3 -c json); may repeat
#   --workdir DIR     run in DIR (created fresh)
set -u
exp_exit=0; outs=(); errs=(); nouts=(); nerrs=(); absent=(); exists=(); keys=(); workdir=""
while [[ $# -gt 0 && "$1" != "--" ]]; do
  case "$1" in
    --exit) exp_exit=$2; shift 2 ;;
    --stdout) outs+=("$2"); shift 2 ;;
    --stderr) errs+=("$2"); shift 2 ;;
    --no-stdout) nouts+=("$2"); shift 2 ;;
    --no-stderr) nerrs+=("$2"); shift 2 ;;
    --absent) absent+=("$2"); shift 2 ;;
    --exists) exists+=("$2"); shift 2 ;;
    --json-key) keys+=("$2"); shift 2 ;;
    --workdir) workdir=$2; shift 2 ;;
    *) echo "expect.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
shift
if [[ -n "$workdir" ]]; then rm -rf "$workdir"; mkdir -p "$workdir"; cd "$workdir"; fi
out=$(mktemp); err=$(mktemp)
"$MERIDIAN" "$@" >"$out" 2>"$err" </dev/null
rc=$?
fail=0
say() { echo "FAIL: $*"; fail=1; }
[[ $rc -eq $exp_exit ]] || say "exit status $rc, expected $exp_exit"
for r in "${outs[@]+"${outs[@]}"}"; do grep -Eq -- "$r" "$out" || say "stdout does not match /$r/"; done
for r in "${errs[@]+"${errs[@]}"}"; do grep -Eq -- "$r" "$err" || say "stderr does not match /$r/"; done
for r in "${nouts[@]+"${nouts[@]}"}"; do grep -Eq -- "$r" "$out" && say "stdout matches /$r/ but must not"; done
for r in "${nerrs[@]+"${nerrs[@]}"}"; do grep -Eq -- "$r" "$err" && say "stderr matches /$r/ but must not"; done
for f in "${absent[@]+"${absent[@]}"}"; do
  [[ -e "$f" ]] && say "$f exists but must not"
  compgen -G "$f.tmp.*" >/dev/null && say "temporary $f.tmp.* left behind"
done
for f in "${exists[@]+"${exists[@]}"}"; do [[ -e "$f" ]] || say "$f does not exist"; done
for k in "${keys[@]+"${keys[@]}"}"; do
  /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if sys.argv[2] in d else 1)" "$out" "$k" \
    || say "stdout is not JSON with key '$k'"
done
if [[ $fail -ne 0 ]]; then
  echo "--- command: $MERIDIAN $*"; echo "--- stdout:"; head -c 4000 "$out"; echo "--- stderr:"; head -c 4000 "$err"
fi
rm -f "$out" "$err"
exit $fail
