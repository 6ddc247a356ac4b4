#!/usr/bin/env python3
"""Every command's table (and its --help, and its stderr) is valid UTF-8: nothing cuts a
multi-byte character (io/text_width.hpp pads and truncates by display width).
  usage: MERIDIAN=path/to/meridian check_utf8_tables.py SOURCE_DIR"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_runs  # noqa: E402

meridian, src = os.path.abspath(os.environ["MERIDIAN"]), os.path.abspath(sys.argv[1])
fails, n = [], 0
with tempfile.TemporaryDirectory() as tmp:
    cli_runs.setup(meridian, src, tmp)
    todo = list(cli_runs.runs(src, tmp))
    subs = subprocess.run([meridian, "--help"], capture_output=True, text=True, check=True).stdout
    for name in sorted({c for c, _, _ in todo} | {"reproduce", "simulate-imu", "completion"}):
        todo.append((name, ["--help"], 0))
    todo.append(("reproduce", ["--output", os.path.join(tmp, "repro"), "--no-plots"], 0))
    todo.append(("completion", ["bash"], 0))
    todo.append(("simulate-imu", [os.path.join(tmp, "imu.csv"), "--latitude-deg", "45", "--duration-s", "5",
                                  "--sample-rate-hz", "10", "--arw-dpsh", "0.01"], 0))
    for command, args, want in todo:
        if command not in subs:
            continue  # a subcommand this build does not have
        n += 1
        try:
            out, err = cli_runs.run(meridian, command, args, want, tmp)
        except RuntimeError as e:
            fails.append(str(e))
            continue
        for stream, text in (("stdout", out), ("stderr", err)):
            try:
                text.decode("utf-8", "strict")
            except UnicodeDecodeError as e:
                fails.append(f"meridian {command} {' '.join(args)}: {stream} is not UTF-8 at byte {e.start}: "
                             f"{text[max(0, e.start - 40):e.start + 10]!r}")
for f in fails:
    print("FAIL:", f)
print(f"{n - len(fails)} of {n} command outputs are valid UTF-8")
sys.exit(1 if fails or n == 0 else 0)
