#!/usr/bin/env python3
"""The degradation tables of docs/disturbances.md, from the commands printed there.

For each scenario of a family (tests/cli/data/disturbed/<family>_<scale>.toml) it runs, in a scratch
folder that links the source tree's tests/ folder, exactly the commands the page prints (each must
appear there verbatim as "    $ meridian ..."):
  simulate SCENARIO --seed 3 --log F.csv --json          (a) the report's difference
  solve F.csv --scenario SCENARIO --json                  noise-weighted solver (GLS)
  solve ... --exclude-disturbed --json                    (b) GLS with disturbance exclusion
  solve ... --tilt-north-column ... --tilt-east-column ... --json                    (c) slope
  solve ... --tilt-north-column ... --tilt-east-column ... --tilt-rate integrated --json (c) integrated
and builds each family's table; the page's table (between "<!-- table:FAMILY -->" and
"<!-- end table -->") must hold the same numbers (to the printed precision). --write rewrites them.
Usage: MERIDIAN=path/to/meridian check_disturbance_tables.py DOC.md SOURCE_DIR [--write]
"""
import json
import os
import re
import subprocess
import sys
import tempfile

FAMILIES = {
    "sway": ("scale", ["0", "0.1", "0.3", "1", "3", "10"]),
    "bumps": ("bumps", ["1", "3", "10", "30", "100"]),
}
TILT = ["--tilt-north-column", "tilt_north_arcsec", "--tilt-east-column", "tilt_east_arcsec"]
TRUE_AZIMUTH_ARCSEC = 30.0


def commands(prefix, scale):
    sc = f"tests/cli/data/disturbed/{prefix}_{scale}.toml"
    log = f"{prefix}_{scale}.csv"
    return [
        ["simulate", sc, "--seed", "3", "--log", log, "--json"],
        ["solve", log, "--scenario", sc, "--json"],
        ["solve", log, "--scenario", sc, "--exclude-disturbed", "--json"],
        ["solve", log, "--scenario", sc] + TILT + ["--json"],
        ["solve", log, "--scenario", sc] + TILT + ["--tilt-rate", "integrated", "--json"],
    ]


def row(scale, out):
    sim, gls, ex, slope, integ = out
    err = lambda d: d["azimuth_arcsec"] - TRUE_AZIMUTH_ARCSEC
    excluded = sum(1 for s in ex.get("disturbances", []) if s.get("excluded"))
    cells = [
        scale,
        f"{sim['error_arcsec']:.2f}",
        f"{sim['budget']['e2_sigma_arcsec']:.2f}",
        f"{err(gls):.2f}",
        f"{gls['sigma_arcsec']:.2f}",
        f"{gls['chi2'] / gls['dof']:.3g}",
        f"{err(ex):.2f}",
        f"{ex['sigma_arcsec']:.2f}",
        f"{ex['chi2'] / ex['dof']:.3g}",
        str(excluded),
        f"{err(slope):.2f}",
        f"{err(integ):.2f}",
        f"{integ['sigma_arcsec']:.2f}",
    ]
    return "| " + " | ".join(cells) + " |"


HEADER = (
    "| scale ″ | (a) error ″ | (a) σ ″ | GLS error ″ | GLS σ ″ | GLS χ²/dof | (b) error ″ | (b) σ ″ | (b) χ²/dof "
    "| (b) windows excluded | (c) slope error ″ | (c) integrated error ″ | (c) σ ″ |\n"
    "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
)


def numbers(line):
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[+-]?\d+)?", line)]


def main():
    doc, src = sys.argv[1], sys.argv[2]
    write = "--write" in sys.argv[3:]
    meridian = os.path.abspath(os.environ["MERIDIAN"])
    text = open(doc, encoding="utf-8").read()
    printed = set(l[len("    $ meridian "):].strip() for l in text.splitlines() if l.startswith("    $ meridian "))
    failures = []
    tables = {}
    with tempfile.TemporaryDirectory() as work:
        os.symlink(os.path.join(os.path.abspath(src), "tests"), os.path.join(work, "tests"))
        for family, (prefix, scales) in FAMILIES.items():
            rows = []
            for scale in scales:
                out = []
                for c in commands(prefix, scale):
                    if " ".join(c) not in printed:
                        failures.append(f"not printed in {doc}: meridian {' '.join(c)}")
                    p = subprocess.run([meridian] + c, cwd=work, capture_output=True, text=True)
                    if p.returncode != 0:
                        failures.append(f"FAIL ({p.returncode}): meridian {' '.join(c)}\n{p.stderr[:600]}")
                        out.append(None)
                        continue
                    out.append(json.loads(p.stdout))
                if None not in out:
                    rows.append(row(scale, out))
            tables[family] = HEADER + "\n" + "\n".join(rows)
    for family, table in tables.items():
        pat = re.compile(rf"(^<!-- table:{family} -->\n)(.*?)(^<!-- end table -->$)", re.S | re.M)
        m = pat.search(text)
        if not m:
            failures.append(f"{doc}: no <!-- table:{family} --> ... <!-- end table --> block")
            continue
        if write:
            text = text[: m.start(2)] + table + "\n" + text[m.end(2) :]
            continue
        have = m.group(2).strip().splitlines()[2:]  # after the header and the rule
        want = table.splitlines()[2:]
        if len(have) != len(want):
            failures.append(f"table {family}: {len(have)} rows in the page, {len(want)} computed")
            continue
        for h, w in zip(have, want):
            a, b = numbers(h), numbers(w)
            if len(a) != len(b) or any(abs(x - y) > 0.011 + 2e-3 * abs(y) for x, y in zip(a, b)):
                failures.append(f"table {family}:\n  page:     {h}\n  computed: {w}")
    if write:
        open(doc, "w", encoding="utf-8").write(text)
    for f in failures:
        print(f)
    print(f"disturbance tables: {sum(len(s) for _, s in FAMILIES.values())} scenarios, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
