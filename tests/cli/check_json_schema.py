#!/usr/bin/env python3
"""docs/json.md is the schema of every command's --json: this runs each command with --json over the
inputs of cli_runs.py and checks, against the tables of docs/json.md,
  - every printed key is documented for that command (placeholders `{name}` per docs/json.md);
  - every documented key is printed wherever its parent object is (keys under a placeholder, and
    the elements of an empty array, excepted), and each appears in at least one run;
  - the value has the documented type (text, true/false, integer, object, array, else a number);
  - a value is null only where the "null when" column allows it (not "—");
  - every object carries meridian_version (= `meridian --version`) and schema_version 1.
  usage: MERIDIAN=path/to/meridian check_json_schema.py SOURCE_DIR"""
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_runs  # noqa: E402

SCHEMA_VERSION = 1
COMMON = "*"  # the section "Every command"


def tokens(key):
    """'curves.{family}[].x' -> ['curves', '{family}', '[]', 'x']."""
    out = []
    for part in key.split("."):
        n = 0
        while part.endswith("[]"):
            part, n = part[:-2], n + 1
        if part:
            out.append(part)
        out += ["[]"] * n
    return out


def parse_schema(path):
    """Returns (sections: {command: {key: entry}}, groups: {command: the commands of its section},
    placeholders: {name: set or None})."""
    sections, groups, placeholders, current = {}, {}, {}, None
    for line in open(path, encoding="utf-8"):
        if line.startswith("## "):
            title = line[3:].strip()
            if title == "Every command":
                current = [COMMON]
            elif title == "Placeholders":
                current = ["placeholders"]
            else:
                current = re.findall(r"`([^`]+)`", title)
            for c in current:
                sections.setdefault(c, {})
                groups[c] = tuple(current)
            continue
        if current is None or not line.startswith("| `"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        key = re.match(r"`([^`]+)`", cells[0]).group(1)
        if current == ["placeholders"]:
            values = re.findall(r"`([^`]+)`", cells[1])
            placeholders[key] = None if cells[1].startswith("any key") else set(values)
            continue
        if len(cells) != 4:
            raise SystemExit(f"{path}: a schema row needs 4 cells: {line.strip()}")
        unit, null_when = cells[1], cells[3]
        entry = {"key": key, "tokens": tokens(key), "unit": unit, "nullable": null_when not in ("—", "-", "")}
        m = re.search(r"keys of `([^`]+)`", unit)
        entry["include"] = m.group(1) if m else None
        for c in current:
            sections[c][key] = entry
    sections.pop("placeholders", None)
    groups.pop("placeholders", None)
    # "object (keys of `eop`)": the keys of that section (without the version keys) under this one.
    for name, entries in sections.items():
        for key, e in list(entries.items()):
            if e["include"]:
                if e["include"] not in sections:
                    raise SystemExit(f"{path}: '{key}' refers to the keys of '{e['include']}', which has no section")
                for sub, se in sections[e["include"]].items():
                    entries[f"{key}.{sub}"] = dict(se, key=f"{key}.{sub}", tokens=e["tokens"] + se["tokens"])
    return sections, groups, placeholders


def type_ok(unit, value):
    if unit.startswith("text"):
        return isinstance(value, str)
    if unit.startswith("true/false"):
        return isinstance(value, bool)
    if unit.startswith("integer"):
        return isinstance(value, int) and not isinstance(value, bool)
    if unit.startswith("object"):
        return isinstance(value, dict)
    if unit.startswith("array"):
        return isinstance(value, list)
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def matches(doc_tokens, path, placeholders):
    if len(doc_tokens) != len(path):
        return False
    for d, p in zip(doc_tokens, path):
        if d.startswith("{") and d.endswith("}"):
            allowed = placeholders.get(d, set())
            if p == "[]" or (allowed is not None and p not in allowed):
                return False
        elif d != p:
            return False
    return True


def check_object(obj, entries, placeholders, where, seen, fails):
    """Walks one printed object; records the documented keys seen."""
    def lookup(path):
        exact = [e for e in entries.values() if e["tokens"] == path]
        if exact:
            return exact[0]
        found = [e for e in entries.values() if matches(e["tokens"], path, placeholders)]
        return found[0] if found else None

    def walk(value, path):
        if isinstance(value, dict):
            for k, v in value.items():
                p = path + [k]
                e = lookup(p)
                if e is None:
                    fails.append(f"{where}: key '{'.'.join(p).replace('.[]', '[]')}' is not in docs/json.md")
                    continue
                seen.add(e["key"])
                if v is None:
                    if not e["nullable"]:
                        fails.append(f"{where}: '{e['key']}' is null, but docs/json.md says it never is")
                    continue
                if not type_ok(e["unit"], v):
                    fails.append(f"{where}: '{e['key']}' is {type(v).__name__}, docs/json.md says {e['unit']!r}")
                walk(v, p)
            # the documented keys of this object (no placeholder) must all be there
            for e in entries.values():
                t = e["tokens"]
                if len(t) == len(path) + 1 and t[:-1] == path and not t[-1].startswith("{"):
                    if t[-1] not in value:
                        fails.append(f"{where}: documented key '{e['key']}' is missing")
                elif (len(t) == len(path) + 1 and len(path) > 0 and not t[-1].startswith("{")
                      and matches(t[:-1], path, placeholders) and t[:-1] != path and t[-1] not in value):
                    fails.append(f"{where}: documented key '{e['key']}' is missing")
        elif isinstance(value, list):
            for x in value:
                if isinstance(x, (dict, list)):
                    walk(x, path + ["[]"])

    walk(obj, [])


def main():
    meridian, src = os.path.abspath(os.environ["MERIDIAN"]), os.path.abspath(sys.argv[1])
    sections, groups, placeholders = parse_schema(os.path.join(src, "docs", "json.md"))
    version = subprocess.run([meridian, "--version"], capture_output=True, text=True, check=True).stdout.split()[-1]
    fails, seen, ran = [], {}, {}
    # every subcommand that has --json has its section here
    listing = False
    for line in subprocess.run([meridian, "--help"], capture_output=True, text=True, check=True).stdout.splitlines():
        listing = listing or line.startswith("Subcommands:")
        if listing and re.match(r"^  [a-z]", line):
            sub = line.split()[0]
            h = subprocess.run([meridian, sub, "--help"], capture_output=True, text=True).stdout
            if re.search(r"^\s*--json\b", h, re.M) and sub not in sections:
                fails.append(f"meridian {sub} has --json but docs/json.md has no section for it")
    with tempfile.TemporaryDirectory() as tmp:
        cli_runs.setup(meridian, src, tmp)
        for command, args, want in cli_runs.runs(src, tmp):
            name = command + (" --sweep" if "--sweep" in args else "")
            where = f"meridian {command} {' '.join(os.path.relpath(a, src) if a.startswith(src) else a for a in args)} --json"
            ran[name] = ran.get(name, 0) + 1
            if name not in sections:
                fails.append(f"{where}: docs/json.md has no section for '{name}'")
                continue
            try:
                out, _ = cli_runs.run(meridian, command, args + ["--json"], want, tmp)
                obj = json.loads(out)
            except (RuntimeError, ValueError) as e:
                fails.append(f"{where}: {e}")
                continue
            if not isinstance(obj, dict):
                fails.append(f"{where}: not one JSON object")
                continue
            if obj.get("meridian_version") != version:
                fails.append(f"{where}: meridian_version {obj.get('meridian_version')!r}, expected {version!r}")
            if obj.get("schema_version") != SCHEMA_VERSION:
                fails.append(f"{where}: schema_version {obj.get('schema_version')!r}, expected {SCHEMA_VERSION}")
            entries = dict(sections[name])
            entries.update(sections[COMMON])
            check_object(obj, entries, placeholders, where, seen.setdefault(groups[name], set()), fails)
    for name, entries in sections.items():
        if name == COMMON:
            continue
        if name not in ran:
            fails.append(f"docs/json.md documents '{name}', which no run of cli_runs.py prints")
            continue
        for key in entries:  # over the runs of every command of its section
            if key not in seen.get(groups[name], set()):
                fails.append(f"docs/json.md: '{name}' key '{key}' is never printed by the runs")
    for f in fails:
        print("FAIL:", f)
    total = sum(ran.values())
    print(f"{total} JSON objects of {len(ran)} commands checked against docs/json.md; {len(fails)} problem(s)")
    return 1 if fails or total == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
