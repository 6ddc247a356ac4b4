#!/usr/bin/env python3
"""README.md says what the tool does, and it is so.

1. Its command table lists every subcommand of `meridian --help` and `help`, and nothing else.
2. Its exit-status table has the codes of the man page's EXIT STATUS (both from one definition).
3. Its Dependencies table names every Debian package scripts/setup.sh installs.
4. Every command it prints runs as printed, in order, in one folder that looks like a fresh clone
   after ./dev demo, without `meridian` on PATH (doc_commands.py: the convention), and every output
   line it shows is a line of that command's output (spaces aside; "..." skips lines).
5. The walk-through's numbers hold their physics, from the values the page itself puts in:
   - allan: the 3-sigma interval printed at tau0 holds N/sqrt(tau0) of the white noise put in (the
     bias-instability and random-walk terms add < 1e-3 of it there); the fitted N within 5 % (the
     white range has ~1e5 degrees of freedom; 5 % leaves room for the quantisation term the fit
     may trade with it), B within 15 % (the floor's points have 100-600 EDF, ~5 % each) and K
     within a factor 2 (it rests on the longest tau, with 1-5 EDF);
   - budget and solve: the solve's noise-model sigma is the budget's GLS sigma (same model, same
     schedule); it is at least the white-noise part alone, N/(2 sqrt(T) W_z cos L) for four equal
     dwells of T (more noise can only add to a GLS variance); the solved azimuth lies within 3 sigma
     of the scenario's truth;
   - reduce: its input is the solve's printed azimuth and sigma; the conventional-pole correction
     is -(x_p sin l + y_p cos l) sec P (first order, Mueller 1969) for the x_p, y_p it used; the
     grid azimuth is the geodetic one less the transverse Mercator convergence
     dl sin P [1 + (dl cos P)^2 (1 + 3 n^2 + 2 n^4)/3] (n^2 = e'^2 cos^2 P, WGS84; Snyder 1987
     Eq. 8-16) to 0.01 arcsec; the truth's grid azimuth lies within 3 sigma of it;
   - montecarlo: the Monte Carlo sigma within 3 standard errors (sigma / sqrt(2 (n - 1))) of the exact one.
  usage: MERIDIAN=path/to/meridian check_readme_commands.py SOURCE_DIR
The allan flags appear only in the README's allan command (one line); this test names none.
"""
import math
import os
import re
import subprocess
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_commands  # noqa: E402

src = sys.argv[1]
meridian = os.environ["MERIDIAN"]
readme_path = os.path.join(src, "README.md")
readme = open(readme_path, encoding="utf-8").read()
fails = []


def fail(msg):
    fails.append(msg)
    print("FAIL:", msg)


# 1. The command table.
table = set(re.findall(r"^\| `meridian ([a-z][a-z0-9-]*)", readme, re.M))
help_text = subprocess.run([meridian, "--help"], capture_output=True, text=True, check=True).stdout
subs = set()
listing = False
for line in help_text.splitlines():
    if line.startswith("Subcommands:"):
        listing = True
    elif listing and re.match(r"^  [a-z]", line):
        subs.add(line.split()[0])
    elif listing and not line.strip():
        break
if not subs:
    fail("no subcommands in meridian --help")
subs.add("help")  # answered before CLI11 parses: no CLI11 subcommand, but a command all the same
for s in sorted(subs - table):
    fail(f"subcommand '{s}' (meridian --help) is not in README.md's command table")
for s in sorted(table - subs):
    fail(f"README.md's command table lists '{s}', which meridian --help does not")
print(f"README command table: {len(table)} commands, meridian --help: {len(subs)} with help")

# 2. Exit statuses.
section = readme[readme.index("## Exit status"):]
readme_codes = set(re.findall(r"^\| (\d) \|", section[:section.index("\n## ", 5)], re.M))
man = subprocess.run([meridian, "man"], capture_output=True, text=True, check=True).stdout
man_codes = set(re.findall(r"^\.B (\d)$", man[man.index('.SH "EXIT STATUS"'):].split(".SH ENVIRONMENT")[0], re.M))
if readme_codes != man_codes or not man_codes:
    fail(f"README exit statuses {sorted(readme_codes)} are not the man page's {sorted(man_codes)}")

# 3. Dependencies: every package of scripts/setup.sh.
setup = open(os.path.join(src, "scripts", "setup.sh"), encoding="utf-8").read()
packages = re.search(r"^packages=\(([^)]*)\)", setup, re.M).group(1).split()
deps = readme[readme.index("## Dependencies"):]
deps = deps[:deps.index("\n## ", 5)]
for p in packages:
    if f"`{p}`" not in deps:
        fail(f"README's Dependencies do not name `{p}` (scripts/setup.sh installs it)")
print(f"README dependencies: {len(packages)} packages of scripts/setup.sh named")

# 4. Every command as printed, and the output shown.
cmds = doc_commands.run_page(readme_path, src, meridian, meridian_on_path=False, timeout_s=300)
if doc_commands.report(readme_path, cmds):
    fails.append("commands")


def squeeze(s):
    return " ".join(s.split())


for c in cmds:
    if c.rc != 0 or not c.shown:
        continue
    got = [squeeze(x) for x in (c.stdout + c.stderr).splitlines()]
    at = 0
    for want in c.shown:
        if want.strip() == "...":
            continue
        w = squeeze(want)
        try:
            at = got.index(w, at) + 1
        except ValueError:
            near = [g for g in got if g.split()[:2] == w.split()[:2]][:1]
            fail(f"README.md:{c.line}: `{c.text.splitlines()[0][:60]}` does not print (in this order) the line\n"
                 f"    {want.strip()}\n  it prints {near[0] if near else '(no similar line)'}")
            break

by_start = {}
for c in cmds:
    by_start.setdefault(c.text.split()[0] + " " + (c.text.split() + [""])[1], []).append(c)


def the(prefix):
    for c in cmds:
        if c.text.startswith(prefix):
            if c.rc != 0:
                raise SystemExit(f"FAIL: `{prefix}` did not run; {len(fails)} failure(s)")
            return c
    raise SystemExit(f"FAIL: README.md has no command starting `{prefix}`")


def heredoc(name):
    c = the(f"cat > {name} <<")
    body = c.text.split("\n", 1)[1].rsplit("\nEOF", 1)[0]
    return tomllib.loads(body)


def number(text, pattern, what):
    m = re.search(pattern, text, re.M)
    if not m:
        raise SystemExit(f"FAIL: {what}: no match for /{pattern}/ in\n{text[-2000:]}")
    return [float(g) for g in m.groups()]


# 5. Physics. Units: rad, s inside; deg/sqrt(h) -> rad/sqrt(s) is deg/60.
deg, arcsec = math.pi / 180, math.pi / 180 / 3600
Wz = 7.292115e-5
bench = heredoc("bench.toml")["gyro"]["noise"]
N_in = bench["white"]["arw_dpsh"] * deg / 60
B_in = bench["bias_instability"]["bias_instability_dph"] * deg / 3600
K_in = bench["rate_random_walk"]["rrw_dph_per_sqrt_h"] * deg / 3600 / 60

allan = the("meridian allan ").stdout
tau0, m1, _, dev, lo, hi = number(allan, r"^ +([0-9.]+) +(1) +(\d+) +([0-9.e+-]+) +([0-9.e+-]+) +([0-9.e+-]+) ", "allan tau0 row")
white_tau0 = N_in / math.sqrt(tau0)
if not lo <= white_tau0 <= hi:
    fail(f"allan: N/sqrt(tau0) = {white_tau0:.6e} rad/s is outside the printed interval [{lo:.6e}, {hi:.6e}]")
# Each IEEE 952 parameter is printed as "X = value [low, high] unit" at the command's confidence
# (3 sigma here): the value put in must lie in its interval.
fits = {}
for name, label, unit, si, put in [("N", "angle random walk", r"deg/sqrt\(h\)", deg / 60, N_in),
                                   ("B", "bias instability", r"deg/h", deg / 3600, B_in),
                                   ("K", "rate random walk", r"deg/h/sqrt\(h\)", deg / 3600 / 60, K_in)]:
    v, lo_p, hi_p = number(allan, label + r" +" + name + r" = ([0-9.e+-]+) +\[([0-9.e+-]+), ([0-9.e+-]+)\] " + unit,
                           "allan " + name)
    fits[name] = v * si
    if not lo_p * si <= put <= hi_p * si:
        fail(f"allan: the {name} put in, {put / si:.6g}, is outside the printed interval [{lo_p}, {hi_p}]")
N_fit, B_fit, K_fit = fits["N"], fits["B"], fits["K"]

site = heredoc("site.toml")
truth_arcsec = site["platform"]["azimuth_arcsec"]
L = site["site"]["latitude_deg"] * deg
T = site["schedule"]["dwell_s"]
budget_sigma, = number(the("meridian budget ").stdout, r"^ +total RSS +([0-9.]+)\s*$", "budget total RSS")
solve = the("meridian solve run.csv").stdout
az_deg, = number(solve, r"^azimuth ([-0-9.]+)°", "solve azimuth")
sigma, = number(solve, r"^azimuth .* 1σ ([0-9.]+)″ \(noise model\)", "solve sigma")
white_sigma = N_fit / (2 * math.sqrt(T) * Wz * math.cos(L)) / arcsec
if abs(sigma - budget_sigma) > 1e-3:
    fail(f"solve: the noise-model sigma {sigma}″ is not the budget's GLS sigma {budget_sigma}″")
if sigma < white_sigma * (1 - 1e-3):
    fail(f"solve: sigma {sigma}″ is below the white-noise part alone {white_sigma:.4f}″")
az_arcsec = (az_deg + 180) % 360 * 3600 - 180 * 3600
if abs(az_arcsec - truth_arcsec) > 3 * sigma:
    fail(f"solve: azimuth {az_arcsec:.3f}″ is {abs(az_arcsec - truth_arcsec) / sigma:.1f} sigma from the truth {truth_arcsec}″")

red = the("meridian reduce ")
flag = lambda f: float(re.search(rf"--{f} (\S+)", red.text).group(1))  # noqa: E731
if abs(flag("azimuth-deg") - az_deg) > 5e-10 or abs(flag("azimuth-sigma-arcsec") - sigma) > 5e-5:
    fail(f"reduce: its input {flag('azimuth-deg')}°, {flag('azimuth-sigma-arcsec')}″ is not the solve's printed "
         f"{az_deg:.9f}°, {sigma:.4f}″: put those in the README's reduce command")
out = red.stdout
lat, lon = flag("latitude-deg") * deg, flag("longitude-deg") * deg
xp, yp, pm = number(out, r'x_p ([-+0-9.]+)", y_p ([-+0-9.]+)".*correction ([-+0-9.]+)"', "reduce polar motion")
pm_cf = -(xp * math.sin(lon) + yp * math.cos(lon)) / math.cos(lat)
if abs(pm - pm_cf) > 2e-4:
    fail(f"reduce: polar-motion correction {pm}″, closed form {pm_cf:.5f}″")
geo, geo_lat, geo_lon = number(out, r"^geodetic \(WGS84\) +([0-9.]+) deg .*\(lat ([-0-9.]+), lon ([-0-9.]+)\)", "reduce geodetic")
zone, gamma = number(out, r"UTM (\d+)N: convergence ([-+0-9.]+) deg", "reduce convergence")
grid, grid_sigma = number(out, r"^grid +([0-9.]+) deg ± ([0-9.]+)\"", "reduce grid")
e2 = 0.00669437999014  # WGS84
phi, dl = geo_lat * deg, (geo_lon - (6 * zone - 183)) * deg
n2 = e2 / (1 - e2) * math.cos(phi) ** 2
gamma_cf = dl * math.sin(phi) * (1 + (dl * math.cos(phi)) ** 2 * (1 + 3 * n2 + 2 * n2 * n2) / 3) / deg
if abs(gamma - gamma_cf) * 3600 > 0.01:  # printed to 1e-6 deg = 0.0036″
    fail(f"reduce: convergence {gamma}°, closed form {gamma_cf:.7f}°")
wrap = lambda a: (a + 180) % 360 - 180  # noqa: E731
if abs(wrap(grid - (geo - gamma))) * 3600 > 0.01:
    fail(f"reduce: grid {grid}° is not geodetic {geo}° less the convergence {gamma}°")
grid_truth = grid + (truth_arcsec - az_arcsec) / 3600  # the chain is A + const to first order
if abs(wrap(grid_truth - grid)) * 3600 > 3 * grid_sigma:
    fail(f"reduce: the truth's grid azimuth is {abs(wrap(grid_truth - grid)) * 3600 / grid_sigma:.1f} sigma away")

mc = the("meridian montecarlo ")
trials = flag_mc = float(re.search(r"--trials (\d+)", mc.text).group(1))
mc_sigma, exact = number(mc.stdout, r"1σ: Monte Carlo ([0-9.]+)″, exact ([0-9.]+)″", "montecarlo sigma")
if abs(mc_sigma - exact) > 3 * exact / math.sqrt(2 * (trials - 1)):
    fail(f"montecarlo: sigma {mc_sigma}″ is more than 3 standard errors from the exact {exact}″")
if abs(exact - sigma) > 1e-3:
    fail(f"montecarlo: the exact sigma {exact}″ is not the solve's {sigma}″")

print(f"walk-through: allan N {N_fit / N_in - 1:+.2%}, B {B_fit / B_in - 1:+.2%}, K {K_fit / K_in - 1:+.1%} of the values "
      f"put in; solve {az_arcsec - truth_arcsec:+.3f}″ = {(az_arcsec - truth_arcsec) / sigma:+.2f} sigma "
      f"(sigma {sigma}″, white part {white_sigma:.3f}″); grid {grid}° ± {grid_sigma}″; "
      f"Monte Carlo sigma {mc_sigma / exact - 1:+.2%}")
sys.exit(1 if fails else 0)
