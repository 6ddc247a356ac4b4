#!/usr/bin/env bash
# Regenerates data/eop/ (the small offline EOP extract shipped with Meridian) from the verbatim IERS files
# in SOURCE_DIR (see data/eop/SOURCE.md for their provenance and sha256). Lines are copied verbatim, selected by MJD:
#   finals2000A.2018-2027 : every line of finals2000A.all with MJD >= 58119 (2018-01-01) to the end
#   eopc04_IAU2000.2019-2022 : the 14 header lines of eopc04_IAU2000.62-now, then rows with MJD >= 58484
#                              (2019-01-01) to the end (2022-11-29, MJD 59912)
# Usage: scripts/make_eop_extract.sh SOURCE_DIR   (the folder holding finals2000A.all and eopc04_IAU2000.62-now)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
src=${1:?usage: scripts/make_eop_extract.sh SOURCE_DIR (the folder holding finals2000A.all and eopc04_IAU2000.62-now)}
out=$repo/data/eop
mkdir -p "$out"

check() {  # file, expected sha256: refuse to extract from anything but the documented originals
  local got
  got=$(sha256sum "$1" | cut -d' ' -f1)
  [[ "$got" == "$2" ]] || { echo "make_eop_extract: $1: sha256 $got, expected $2" >&2; exit 1; }
}
check "$src/finals2000A.all" b3f879d81c507f67dd14aba056bd67f54bb65c19fe563eebaf70d079ad700994
check "$src/eopc04_IAU2000.62-now" d07a64da0ffa45c9b54aaa06c3b780af6203c801ddea308950e1ed8b2de235dd

# finals2000A: fixed columns, MJD in bytes 8-15 (F8.2).
LC_ALL=C awk 'substr($0, 8, 8) + 0 >= 58119' "$src/finals2000A.all" > "$out/finals2000A.2018-2027.tmp"
mv "$out/finals2000A.2018-2027.tmp" "$out/finals2000A.2018-2027"
# EOP 14 C04: 14 header lines, then rows whose 4th field is the integer MJD.
LC_ALL=C awk 'NR <= 14 || $4 + 0 >= 58484' "$src/eopc04_IAU2000.62-now" > "$out/eopc04_IAU2000.2019-2022.tmp"
mv "$out/eopc04_IAU2000.2019-2022.tmp" "$out/eopc04_IAU2000.2019-2022"
(cd "$out" && sha256sum finals2000A.2018-2027 eopc04_IAU2000.2019-2022)
