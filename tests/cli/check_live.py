#!/usr/bin/env python3
"""meridian solve --follow (docs/live.md): a log read as it is written.

Each case is one ctest test (cli.live_CASE), a few seconds each:
  strapdown (static, auto, kalman), indexed, carousel: a simulated record piped into `solve - --follow --json` in random
      chunks (1 byte to 200 kB, log-uniform, so that lines are cut anywhere; random pauses) gives
      updates with strictly increasing t_s and a last line equal, key for key and number for
      number, to the batch `solve - --json` of the same bytes with the same flags (and to the batch
      of the file, but for its "log" key); strapdown also with every reading flag given;
  until_sigma: --until-sigma-arcsec at twice the full record's sigma stops at a quarter of the
      record (a noise-model sigma of white noise goes as 1/sqrt(T): 2 sigma at T/4), exit 0, with
      input left unread;
  appended: a file that another process appends to every 50 ms, followed with --idle-timeout-s 1,
      ends with the batch solve of the whole file;
  signal: SIGINT during a follow exits 130 (SIGTERM 143) with the final estimate of what was read
      as the last line, and no output file half-written;
  malformed: a bad line mid-stream names "<stdin>:LINE", prints the estimate of the lines before
      it (the batch of them) and exits 1; one before anything can be solved is named too;
  stdin_batch: `solve -` without --follow is the batch solve of standard input;
  records: the same record as raw f64 records (--binary-layout) and as a structured .npy, piped in
      random chunks (records and the npy header cut anywhere): the final line equals the batch solve
      of the file and that of the text, key for key (static, inertial, kalman); a pipe closed inside
      the last record exits 1 naming "<stdin>: record N" and prints the batch of the records before it.
  usage: MERIDIAN=path/to/meridian check_live.py CASE
"""
import json
import math
import os
import random
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time

MERIDIAN = os.environ["MERIDIAN"]
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
fails = []


def fail(msg):
    fails.append(msg)
    print("FAIL:", msg)


def run(args, data=None, cwd=None):
    r = subprocess.run([MERIDIAN] + args, input=data, capture_output=True, cwd=cwd, timeout=120)
    return r.returncode, r.stdout.decode(), r.stderr.decode()


def batch(args, data):
    """The batch --json object of `solve - ARGS` on these bytes."""
    rc, out, err = run(["solve", "-"] + args + ["--json"], data)
    if rc != 0:
        raise SystemExit(f"FAIL: batch solve - {' '.join(args)}: exit {rc}: {err}")
    return json.loads(out)


def write_chunks(pipe, data, rng, stop_at=None, hold=None, sent=None):
    """Writes data[:stop_at] in log-uniform random chunks of 1 B .. 200 kB with random pauses; then
    sets `sent` and waits for `hold` (Events) before closing, if given."""
    end = len(data) if stop_at is None else stop_at
    at = 0
    try:
        while at < end:
            n = min(end - at, int(math.exp(rng.uniform(0, math.log(200_000)))))
            pipe.write(data[at:at + n])
            pipe.flush()
            at += n
            if rng.random() < 0.2:
                time.sleep(rng.uniform(0, 0.004))
        if sent is not None:
            sent.set()
        if hold is not None:
            hold.wait(30)
    except (BrokenPipeError, ValueError):
        pass  # the solve finished before the input did (--until-sigma-arcsec)
    try:
        pipe.close()
    except BrokenPipeError:
        pass


def follow(args, data, seed, cwd=None):
    """`solve - --follow --json ARGS` fed `data` by a writer thread: (rc, stdout lines, stderr)."""
    p = subprocess.Popen([MERIDIAN, "solve", "-", "--follow", "--json"] + args, stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd, bufsize=0)
    w = threading.Thread(target=write_chunks, args=(p.stdin, data, random.Random(seed)))
    w.start()
    out, err = drain(p)
    w.join()
    return p.returncode, out.decode().splitlines(), err.decode()


def drain(p, timeout=120):
    """stdout and stderr of p to its end (not communicate(), which would close the stdin a writer
    thread is still feeding)."""
    got = {}
    readers = [threading.Thread(target=lambda k=k, f=f: got.__setitem__(k, f.read()))
               for k, f in (("out", p.stdout), ("err", p.stderr))]
    for r in readers:
        r.start()
    p.wait(timeout)
    for r in readers:
        r.join()
    return got["out"], got["err"]


def check_updates(name, lines):
    """The updates (every line but the last) and the final object (the last)."""
    objs = []
    for k, line in enumerate(lines):
        try:
            objs.append(json.loads(line))
        except json.JSONDecodeError:
            fail(f"{name}: line {k + 1} of stdout is not one JSON object: {line[:100]}")
            return [], {}
    if not objs:
        fail(f"{name}: no output")
        return [], {}
    updates, final = objs[:-1], objs[-1]
    if not updates:
        fail(f"{name}: no update before the final estimate")
    for u in updates:
        for key in ("t_s", "azimuth_deg", "sigma_deg", "samples", "state", "method"):
            if key not in u:
                fail(f"{name}: an update has no '{key}': {u}")
                return updates, final
    ts = [u["t_s"] for u in updates]
    if any(b <= a for a, b in zip(ts, ts[1:])):
        fail(f"{name}: the updates' t_s do not increase strictly: {ts[:20]}")
    if "state" in final:
        fail(f"{name}: the last line is an update, not the final estimate")
    return updates, final


def same(name, got, want):
    if got == want:
        return True
    keys = sorted(k for k in set(got) | set(want) if got.get(k, "<absent>") != want.get(k, "<absent>"))
    fail(f"{name}: the final line differs from the batch solve in {keys}: " +
         "; ".join(f"{k}: {got.get(k, '<absent>')!r:.80} vs {want.get(k, '<absent>')!r:.80}" for k in keys[:4]))
    return False


def simulate_imu(tmp, seconds=300, rate=100, seed=5):
    path = os.path.join(tmp, "imu.csv")
    rc, _, err = run(["simulate-imu", path, "--latitude-deg", "45", "--heading-deg", "30", "--duration-s",
                      str(seconds), "--sample-rate-hz", str(rate), "--arw-dpsh", "0.002", "--vrw-m-s-sqrt-h", "0.01",
                      "--seed", str(seed)])
    if rc != 0:
        raise SystemExit(f"FAIL: simulate-imu: {err}")
    return path


STRAPDOWN = ["--strapdown", "--latitude-deg", "45", "--method", "static", "--arw-dpsh", "0.002",
             "--vrw-m-s-sqrt-h", "0.01"]


def final_equals_batch(name, path, args, seed, every="5"):
    data = open(path, "rb").read()
    rc, lines, err = follow(args + ["--every-s", every], data, seed)
    if rc != 0:
        fail(f"{name}: exit {rc}: {err}")
        return [], {}
    updates, final = check_updates(name, lines)
    want = batch(args, data)
    same(name, final, want)
    # The batch of the file is the same solve (only the log's name differs).
    rc, out, err = run(["solve", path] + args + ["--json"])
    from_file = json.loads(out)
    from_file["log"] = "-"
    same(name + " (batch of the file)", want, from_file)
    print(f"{name}: {len(updates)} updates, t_s {updates[0]['t_s'] if updates else '-'} .. "
          f"{updates[-1]['t_s'] if updates else '-'} s; final azimuth {final.get('azimuth_deg')} deg, "
          f"sigma {final.get('sigma_arcsec')} arcsec = batch")
    return updates, final


def case_strapdown(tmp):
    path = simulate_imu(tmp)
    updates, _ = final_equals_batch("strapdown static", path, STRAPDOWN, 1)
    if updates and updates[-1]["samples"] <= updates[0]["samples"]:
        fail("strapdown: the samples of the updates do not grow")
    # Every reading flag goes into the same request: the same record named by flags.
    flags = STRAPDOWN + ["--format", "text", "--time-column", "time_s", "--time-unit", "s", "--columns",
                         "dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s", "--unit",
                         "dtheta_x_rad=rad", "--delimiter", "comma"]
    final_equals_batch("strapdown static, reading flags", path, flags, 2, every="20")
    # The forward filter live, the smoother and the data-driven sigma in the final (= batch) one.
    for method in ("auto", "kalman"):
        args = [a if a != "static" else method for a in STRAPDOWN]
        updates, _ = final_equals_batch(f"strapdown {method}", path, args, 3, every="20")
        sig = [u["sigma_arcsec"] for u in updates if u["sigma_arcsec"] is not None]
        if len(sig) < len(updates) // 2:
            fail(f"strapdown {method}: most updates have no sigma: {sig}")


def case_indexed(tmp):
    path = os.path.join(tmp, "four.csv")
    scenario = os.path.join(DATA, "noise_mixed.toml")
    rc, _, err = run(["simulate", scenario, "--seed", "3", "--log", path])
    if rc != 0:
        raise SystemExit(f"FAIL: simulate: {err}")
    updates, _ = final_equals_batch("indexed four-position", path, ["--scenario", scenario], 3, every="10")
    if updates:
        if updates[0]["state"] != "warming_up" or updates[0]["azimuth_deg"] is not None:
            fail(f"indexed: the first update is not warming up without an azimuth: {updates[0]}")
        nexts = set(u["next_position"] for u in updates)
        if not (nexts <= {1, 2, 3, 4} and len(nexts) >= 3):
            fail(f"indexed: next_position does not go through the positions 1..4: {sorted(map(str, nexts))}")
        if not any(u["azimuth_deg"] is not None for u in updates):
            fail("indexed: no update has an azimuth (the four dwells finish before the end)")


def case_carousel(tmp):
    final_equals_batch("carousel", os.path.join(DATA, "carousel.csv"), ["--carousel", "--latitude-deg", "45"], 4,
                       every="30")


def case_until_sigma(tmp):
    seconds = 400
    path = simulate_imu(tmp, seconds=seconds, seed=6)
    data = open(path, "rb").read()
    full = batch(STRAPDOWN, data)
    target = 2 * full["sigma_arcsec"]
    rc, lines, err = follow(STRAPDOWN + ["--until-sigma-arcsec", repr(target), "--every-s", "1"], data, 5)
    if rc != 0:
        fail(f"until_sigma: exit {rc}: {err}")
        return
    _, final = check_updates("until_sigma", lines)
    span = final["t_last_s"] - full["t_first_s"]
    frac = span / (full["t_last_s"] - full["t_first_s"])
    # sigma ∝ 1/sqrt(T): 2 sigma(T) is reached at T/4, within the every-s granularity.
    if not (0.15 <= frac <= 0.40):
        fail(f"until_sigma: stopped after {frac:.3f} of the record (expected ~0.25)")
    if not final["sigma_arcsec"] <= target:
        fail(f"until_sigma: the final sigma {final['sigma_arcsec']} is above the target {target}")
    print(f"until_sigma: target {target:.2f}″ (2 × {full['sigma_arcsec']:.2f}″) met after {span:.1f} s of "
          f"{seconds} s = {frac:.3f} of the record, final sigma {final['sigma_arcsec']:.2f}″")


APPENDER = r"""
import sys, time
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
data = open(src, "rb").read()
step = len(data) // n + 1
print("ready", flush=True)
sys.stdin.readline()  # go
with open(dst, "ab", buffering=0) as f:
    for at in range(0, len(data), step):
        f.write(data[at:at + step])
        time.sleep(0.05)
"""


def case_appended(tmp):
    path = simulate_imu(tmp, seconds=200, seed=7)
    grow = os.path.join(tmp, "growing.csv")
    open(grow, "wb").close()
    # The solve opens the file while it is empty; the writer, started first (a Python start can
    # take seconds on a loaded machine, longer than the idle timeout), begins when told.
    writer = subprocess.Popen([sys.executable, "-c", APPENDER, path, grow, "40"], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE)
    writer.stdout.readline()
    t0 = time.monotonic()
    solve = subprocess.Popen([MERIDIAN, "solve", grow, "--follow", "--json", "--idle-timeout-s", "1", "--every-s", "10"]
                             + STRAPDOWN, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    writer.stdin.write(b"go\n")
    writer.stdin.flush()
    writer.wait(60)
    t_written = time.monotonic()
    out, err = solve.communicate(timeout=60)
    t_end = time.monotonic()
    if solve.returncode != 0:
        fail(f"appended: exit {solve.returncode}: {err.decode()}")
        return
    _, final = check_updates("appended", out.decode().splitlines())
    rc, want_text, err = run(["solve", grow] + STRAPDOWN + ["--json"])
    same("appended", final, json.loads(want_text))
    if open(grow, "rb").read() != open(path, "rb").read():
        fail("appended: the followed file is not the record (the writer failed?)")
    if t_end - t_written < 0.5:
        fail(f"appended: ended {t_end - t_written:.2f} s after the last append, before the 1 s idle timeout")
    print(f"appended: 40 appends in {t_written - t0:.2f} s, ended {t_end - t_written:.2f} s after the last; "
          f"final = batch of the file")


def case_signal(tmp):
    path = simulate_imu(tmp, seconds=300, seed=8)
    data = open(path, "rb").read()
    for sig, status in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
        work = tempfile.mkdtemp(dir=tmp)
        p = subprocess.Popen([MERIDIAN, "solve", "-", "--follow", "--json", "--every-s", "5", "--plot", "live.svg"]
                             + STRAPDOWN, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             cwd=work, bufsize=0)
        hold, sent = threading.Event(), threading.Event()
        w = threading.Thread(target=write_chunks,
                             args=(p.stdin, data, random.Random(9), len(data) * 2 // 5, hold, sent))
        w.start()
        lines = []
        deadline = time.monotonic() + 30
        while len(lines) < 3 and time.monotonic() < deadline:  # updates arrive while the input is open
            line = p.stdout.readline()
            if not line:
                break
            lines.append(line.decode().rstrip("\n"))
        if len(lines) < 3:
            fail(f"signal: fewer than 3 updates arrived before the signal ({lines})")
        # The writer has sent its 40 % (all but a pipe buffer read) and waits with the pipe open:
        # the solve reads the rest and waits too.
        sent.wait(30)
        time.sleep(0.5)
        p.send_signal(sig)
        rest, err = drain(p, 30)
        hold.set()
        w.join()
        lines += rest.decode().splitlines()
        name = f"signal {signal.Signals(sig).name}"
        if p.returncode != status:
            fail(f"{name}: exit {p.returncode}, expected {status}: {err.decode()}")
        _, final = check_updates(name, lines)
        frac = (final.get("t_last_s", 0) - final.get("t_first_s", 0)) / 300
        if not (0.3 <= frac <= 0.41):
            fail(f"{name}: the final estimate covers {frac:.3f} of the record; 0.4 was sent")
        files = sorted(os.listdir(work))
        if files not in ([], ["live.svg"]):
            fail(f"{name}: the folder holds {files}: a partial or temporary output file")
        if files and not open(os.path.join(work, "live.svg"), encoding="utf-8").read().rstrip().endswith("</svg>"):
            fail(f"{name}: live.svg is not a whole SVG")
        print(f"{name}: exit {p.returncode}, {len(lines) - 1} updates, final of {frac:.3f} of the record; "
              f"folder {files}")


def case_malformed(tmp):
    path = simulate_imu(tmp, seconds=200, seed=10)
    text = open(path, encoding="utf-8").read().split("\n")
    bad = int(len(text) * 0.6)  # 0-based index of the line spoiled; the message's line is bad + 1
    fields = text[bad].split(",")
    fields[2] = "abc"
    spoiled = "\n".join(text[:bad] + [",".join(fields)] + text[bad + 1:]).encode()
    rc, lines, err = follow(STRAPDOWN + ["--every-s", "10"], spoiled, 11)
    if rc != 1:
        fail(f"malformed: exit {rc}, expected 1 (bad input): {err}")
    if f"<stdin>:{bad + 1}:" not in err or "abc" not in err:
        fail(f"malformed: the message does not name <stdin>:{bad + 1} and the bad field: {err.strip()}")
    _, final = check_updates("malformed", lines)
    # What was solved is the batch of the lines before the bad one.
    want = batch(STRAPDOWN, ("\n".join(text[:bad]) + "\n").encode())
    same("malformed (partial estimate)", final, want)
    print(f"malformed: exit {rc}; {err.strip().splitlines()[-1][:120]}; partial estimate of {final.get('rows_read')} "
          f"rows = batch of the lines before it")
    # A bad line before anything can be solved (a serial line's cut first line): still it is named.
    early = next(k for k, line in enumerate(text) if line and not line.startswith("#")) + 3
    spoiled = "\n".join(text[:early] + ["0.5,1e-6"] + text[early + 1:]).encode()
    rc, lines, err = follow([a if a != "static" else "auto" for a in STRAPDOWN], spoiled, 12)  # auto: >= 60 s
    if rc != 1 or f"<stdin>:{early + 1}: expected 7 fields, found 2" not in err or lines:
        fail(f"malformed early: exit {rc}, stdout {lines[:2]}, stderr {err.strip()}")
    print(f"malformed early: exit {rc}; {err.strip()[:150]}")


def case_stdin_batch(tmp):
    rc, out, err = run(["solve", "-", "--schedule", "four-position", "--latitude-deg", "45", "--json"],
                       open(os.path.join(DATA, "four.csv"), "rb").read())
    rc2, out2, _ = run(["solve", os.path.join(DATA, "four.csv"), "--schedule", "four-position", "--latitude-deg", "45",
                        "--json"])
    if rc != 0 or rc2 != 0:
        fail(f"stdin_batch: exit {rc}: {err}")
        return
    a, b = json.loads(out), json.loads(out2)
    if a["log"] != "-":
        fail(f"stdin_batch: log is {a['log']!r}, not '-'")
    b["log"] = "-"
    same("stdin_batch", a, b)
    rc, out, err = run(["solve", "-", "--schedule", "four-position", "--latitude-deg", "45"],
                       open(os.path.join(DATA, "bad_text.csv"), "rb").read())
    if rc != 1 or "<stdin>:13: column 'rate_rad_s'" not in err:
        fail(f"stdin_batch: a bad line read from standard input: exit {rc}, {err.strip()}")
    print("stdin_batch: solve - = solve FILE; a bad line is named <stdin>:13")


def to_records(csv_path):
    """The columns of a CSV log as raw little-endian f64 records, a structured .npy of them (NumPy
    format 1.0, written here without numpy) and the binary layout; Python's float() is correctly
    rounded, so these are the very doubles the text reader gives."""
    lines = [l for l in open(csv_path, encoding="utf-8").read().splitlines() if l and not l.startswith("#")]
    names = lines[0].split(",")
    values = [float(x) for line in lines[1:] for x in line.split(",")]
    raw = struct.pack(f"<{len(values)}d", *values)
    rows = len(values) // len(names)
    header = ("{'descr': [" + "".join(f"('{n}', '<f8'), " for n in names) +
              f"], 'fortran_order': False, 'shape': ({rows},), }}")
    header += " " * (-(10 + len(header) + 1) % 64) + "\n"
    npy = b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + raw
    return raw, npy, ",".join(f"{n}:f64" for n in names), rows, len(names) * 8


def case_records(tmp):
    path = simulate_imu(tmp, seconds=200, seed=6)
    raw, npy, layout, rows, record = to_records(path)
    paths = {"binary": os.path.join(tmp, "imu.bin"), "npy": os.path.join(tmp, "imu.npy")}
    open(paths["binary"], "wb").write(raw)
    open(paths["npy"], "wb").write(npy)
    for k, method in enumerate(("static", "inertial", "kalman")):
        args = [a if a != "static" else method for a in STRAPDOWN]
        _, text_final = final_equals_batch(f"records: text {method}", path, args, 20 + k, every="20")
        for kind, data in (("binary", raw), ("npy", npy)):
            flags = args + (["--binary-layout", layout] if kind == "binary" else [])
            name = f"records: {kind} {method}"
            rc, lines, err = follow(flags + ["--every-s", "20"], data, 30 + k)
            if rc != 0:
                fail(f"{name}: exit {rc}: {err}")
                continue
            updates, final = check_updates(name, lines)
            rc, out, err = run(["solve", paths[kind]] + flags + ["--json"])  # the batch of the mapped file
            if rc != 0:
                fail(f"{name}: batch of the file: exit {rc}: {err}")
                continue
            want = json.loads(out)
            want["log"] = "-"
            if same(name, final, want) and same(name + " (= the text)", final, text_final):
                print(f"{name}: {len(updates)} updates; final azimuth {final.get('azimuth_deg')} deg = batch of "
                      f"the file = the text's")
    # The writer stops 5 bytes into the last record: a truncated log, named by its record number;
    # the estimate printed is the batch of the records before it.
    flags = STRAPDOWN + ["--binary-layout", layout]
    rc, lines, err = follow(flags + ["--every-s", "20"], raw[:-(record - 5)], 40)
    named = f"<stdin>: record {rows}: the input ends inside this record (5 of its {record} bytes)"
    if rc != 1 or named not in err:
        fail(f"records truncated: exit {rc}, expected 1 and '{named}': {err.strip()}")
    _, final = check_updates("records truncated", lines)
    same("records truncated (partial estimate)", final, batch(flags, raw[:(rows - 1) * record]))
    print(f"records truncated: exit {rc}; {err.strip().splitlines()[-1][:150]}")


CASES = {k[5:]: v for k, v in globals().items() if k.startswith("case_")}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in CASES:
        raise SystemExit(f"usage: check_live.py {'|'.join(CASES)}")
    with tempfile.TemporaryDirectory() as tmp:
        CASES[sys.argv[1]](tmp)
    sys.exit(1 if fails else 0)
