#!/usr/bin/env python3
"""The README's command table lists every subcommand of `meridian --help`, and only those.
  usage: MERIDIAN=path/to/meridian check_readme_commands.py SOURCE_DIR"""
import os
import re
import subprocess
import sys

readme = open(os.path.join(sys.argv[1], "README.md"), encoding="utf-8").read()
table = set(re.findall(r"^\| `meridian ([a-z][a-z0-9-]*)", readme, re.M))
help_text = subprocess.run([os.environ["MERIDIAN"], "--help"], capture_output=True, text=True, check=True).stdout
subs = set()
listing = False
for line in help_text.splitlines():
    if line.startswith("Subcommands:"):
        listing = True
    elif listing and re.match(r"^  [a-z]", line):
        subs.add(line.split()[0])
    elif listing and not line.strip():
        break
fail = 0
for s in sorted(subs - table):
    print(f"FAIL: subcommand '{s}' (meridian --help) is not in README.md's command table")
    fail = 1
for s in sorted(table - subs):
    print(f"FAIL: README.md's command table lists '{s}', which meridian --help does not")
    fail = 1
if not subs:
    print("FAIL: no subcommands in meridian --help")
    fail = 1
print(f"README command table: {len(table)} commands, meridian --help: {len(subs)} subcommands")
sys.exit(fail)
