#!/usr/bin/env python3
"""Every command printed in README.md and docs/*.md runs as printed.

The convention the pages follow (and this test enforces):
  * A command is a line of a code block -- indented by four spaces, or inside a ``` fence with no
    language or with sh, shell, bash or console -- that starts with "$ " or with "meridian ".
  * It goes on over the next lines of the block while the shell text is incomplete (a trailing
    backslash, an open quote, a for ... done, a here-document), as `bash -n` judges it.
  * The lines after a "$ " command, up to the next command or the end of the block, are the output
    it shows ("..." stands for lines left out); they are not run.
  * A synopsis, with placeholders such as FILE or [--json], starts with "usage: " and is not run.
  * A page's commands run in the order printed, in one bash process (so `export` and the files one
    command writes carry over to the next), with `set -o pipefail`, in a new empty folder that looks
    like a clone after `./dev demo`: examples/, tests/ and data/ link to the source tree's, and
    build/release/tools/meridian to the binary under test. For docs/*.md that folder is on PATH
    (`meridian ...`, as after the README's first step); README.md is run without it, since its
    walk-through puts it there itself. Each command must exit 0: the run stops at the first that
    does not, naming the page, line and command, with its stderr.

  usage: MERIDIAN=path/to/meridian doc_commands.py SOURCE_DIR PAGE.md [PAGE.md ...]
As a module: commands(page_text) and run_page(page, source_dir, meridian) (check_readme_commands.py).
"""
import os
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field

SHELL_FENCES = {"", "sh", "shell", "bash", "console"}


@dataclass
class Command:
    line: int  # 1-based line of the page where it starts
    text: str  # the shell text, without "$ ", continuation lines joined with newlines
    shown: list = field(default_factory=list)  # the output lines the page shows after it
    rc: int = None
    stdout: str = ""
    stderr: str = ""


def complete(text):
    """True when bash can parse `text` as a whole command (not cut off mid-line or mid-construct)."""
    if text.endswith("\\"):
        return False
    r = subprocess.run(["bash", "-n", "-c", text], capture_output=True, text=True)
    return r.returncode == 0 and "here-document" not in r.stderr  # an open here-document only warns


def blocks(page_text):
    """The page's code blocks: lists of (line number, text without the block's indentation)."""
    out, cur, fence = [], None, None
    lines = page_text.split("\n")
    for n, line in enumerate(lines, 1):
        m = re.match(r"^\s*```\s*([\w+-]*)", line)
        if fence is not None:
            if m:
                if fence in SHELL_FENCES and cur:
                    out.append(cur)
                fence, cur = None, None
            else:
                cur.append((n, line))
            continue
        if m:
            fence, cur = m.group(1).lower(), []
            continue
        if line.startswith("    ") and (cur is not None or n == 1 or not lines[n - 2].strip()):
            if cur is None:
                cur = []
            cur.append((n, line[4:]))
        elif not line.strip() and cur is not None:
            cur.append((n, ""))
        else:
            if cur:
                out.append(cur)
            cur = None
    if cur and fence is None:
        out.append(cur)
    return out


def commands(page_text):
    """The commands of a page, in order (see the module's docstring)."""
    found = []
    for block in blocks(page_text):
        i, current = 0, None
        while i < len(block):
            n, line = block[i]
            if line.startswith("$ ") or line.startswith("meridian "):
                text = line[2:] if line.startswith("$ ") else line
                start = n
                while not complete(text) and i + 1 < len(block):
                    i += 1
                    text += "\n" + block[i][1]
                if not complete(text):
                    raise SystemExit(f"line {start}: the command never completes: {text[:200]}")
                current = Command(start, text.rstrip())
                found.append(current)
                if not line.startswith("$ "):
                    current = None  # a bare "meridian ..." line shows no output
            elif current is not None and line.strip():
                current.shown.append(line)
            i += 1
    return found


def clone_like_folder(work, source_dir, meridian):
    """A folder that looks like a clone after ./dev demo (see the module's docstring)."""
    for d in ("examples", "tests", "data"):
        os.symlink(os.path.join(source_dir, d), os.path.join(work, d))
    tools = os.path.join(work, "build", "release", "tools")
    os.makedirs(tools)
    os.symlink(os.path.abspath(meridian), os.path.join(tools, "meridian"))
    return tools


def run_page(page, source_dir, meridian, meridian_on_path=None, timeout_s=600):
    """Runs the commands of `page` (a path) as printed; returns them with rc, stdout and stderr filled
    (rc None for those after the first failure)."""
    cmds = commands(open(page, encoding="utf-8").read())
    if meridian_on_path is None:
        meridian_on_path = os.path.basename(page) != "README.md"
    with tempfile.TemporaryDirectory() as work, tempfile.TemporaryDirectory() as logs:
        tools = clone_like_folder(work, os.path.abspath(source_dir), meridian)
        script = ["set -o pipefail", f"cd {sh_quote(work)}"]
        for k, c in enumerate(cmds):
            base = sh_quote(os.path.join(logs, str(k)))
            # Each command runs in the page's one shell (not a subshell), its streams to files.
            script += ["{", c.text, f"}} >{base}.out 2>{base}.err </dev/null", f"echo $? >{base}.rc",
                       f'[ "$(cat {base}.rc)" = 0 ] || exit 1']
        env = dict(os.environ)
        env["PATH"] = (tools + os.pathsep if meridian_on_path else "") + env.get("PATH", "")
        env.pop("MERIDIAN", None)
        shell = subprocess.run(["bash", "-c", "\n".join(script)], env=env, timeout=timeout_s, cwd=work,
                               capture_output=True, text=True)
        for k, c in enumerate(cmds):
            base = os.path.join(logs, str(k))
            if not os.path.exists(base + ".rc"):
                break
            c.rc = int(open(base + ".rc").read().strip() or "-1")
            c.stdout = open(base + ".out", encoding="utf-8", errors="replace").read()
            c.stderr = open(base + ".err", encoding="utf-8", errors="replace").read()
        for c in cmds:
            if c.rc is None:  # why the page's shell stopped (a syntax error, ...)
                c.stderr = shell.stderr
                break
    return cmds


def sh_quote(s):
    return "'" + s.replace("'", "'\\''") + "'"


def report(page, cmds):
    """Prints each failure; returns the number of failures (a command not reached counts)."""
    name = os.path.relpath(page)
    fails = 0
    for c in cmds:
        if c.rc is None:
            print(f"FAIL: {name}:{c.line}: not reached: {c.text.splitlines()[0]}" + (f"\n{c.stderr[-1500:]}" if c.stderr else ""))
            fails += 1
        elif c.rc != 0:
            print(f"FAIL: {name}:{c.line}: exit {c.rc}: {c.text}\n{c.stderr[-1500:]}")
            fails += 1
    print(f"{name}: {len(cmds) - fails} of {len(cmds)} commands ran as printed")
    return fails


def main(argv):
    if len(argv) < 3:
        raise SystemExit(__doc__)
    source_dir, pages = argv[1], argv[2:]
    fails = 0
    for page in pages:
        cmds = run_page(page, source_dir, os.environ["MERIDIAN"])
        fails += report(page, cmds)  # a page without commands passes: it has none to get wrong
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
