#!/usr/bin/env bash
# Compiler/linker launcher that logs each step's CPU time (build-time measurements,
# docs/performance.md): configure with
#   -DCMAKE_CXX_COMPILER_LAUNCHER=<this> -DCMAKE_CXX_LINKER_LAUNCHER=<this>
# and set MERIDIAN_CPU_LOG=<file>; each step appends "user_s sys_s wall_s output" to it.
# The command runs as given (argument vector, no shell); its exit status is returned.
set -u
out=-
prev=
for a in "$@"; do
  [[ "$prev" == -o ]] && out=$a
  prev=$a
done
log=${MERIDIAN_CPU_LOG:-/dev/null}
exec /usr/bin/time -a -o "$log" -f "%U %S %e $out" "$@"
