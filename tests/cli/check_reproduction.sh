#!/usr/bin/env bash
# docs/reproduction.md must be exactly what `meridian reproduce` generates now.
set -euo pipefail
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
"$MERIDIAN" reproduce --output "$out" --no-plots >/dev/null
if ! diff -u "$1/docs/reproduction.md" "$out/reproduction.md"; then
  echo "docs/reproduction.md is out of date: run 'build/release/tools/meridian reproduce --output docs' and commit the result"
  exit 1
fi
echo "reproduction up to date"
