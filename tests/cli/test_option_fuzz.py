"""Every option -help lists, fed malformed values: refused in one line that names it, nothing written.

Property-style: the options are read from `icepd -help` (IcePD's own blocks and the TS options
IcePD checks), each is given values that no option of its kind accepts, drawn with a fixed seed
from its kind's list (a real: text, NaN, an overflow, hex, empty; an integer: a fraction, a wrapped
64-bit value, text; a list: too few entries, a bad entry; an enum: an unknown name; a flag: not a
truth value; a file: one that cannot be read).  For each run:
* exit status 1 (not 0, not a crash, not a hang: a 30 s limit),
* exactly one line `icepd: error: ...` on stderr, and it names the option given,
* nothing written: the output folder does not exist afterwards.
Two bases, so every block is read: the smoke cylinder (structure, sheet, cracks, snapshots) and
bar_tension with a probe (boundary regions, probes).
"""
import random, re
from icepd_test import *

# an option's kind from its default or its help text, in this order (after enums, flags and lists)
KIND_RULES = [("default", r"^-?[0-9]+$", "int"),
              ("default", r"^-?[0-9.]+(e[+-]?[0-9]+)?$", "real"),
              ("help", r"xmin,ymin,zmin,xmax,ymax,zmax", "list6"),
              ("help", r"\bx,y,z\b|vx,vy,vz", "list3"),
              ("help", r"\bx,y\b", "list2"),
              ("help", r"\((m|s|m/s|N|J|Pa|1|kg/m\^3|m/s\^2|N/m\^3|J/m\^2|dx|degrees)\)", "real")]
# lists of any length (their -help default is empty); a fixed-length list's length is its default's
VARIABLE_LISTS = ("-monitor_cracks_radii", "-snapshot_times", "-body_0_velocity")
# two bases, so that every block is read: the smoke cylinder (structure, sheet, cracks, snapshots)
# and the bar (boundary regions), with a probe
BASES = [["-scene", "cylinder_penetration_smoke", "-ts_max_steps", "2", "-monitor_progress", "0"],
         ["-scene", "bar_tension", "-ts_max_steps", "2", "-monitor_progress", "0", "-probe_0_box", "0,0,0,0.1,0.1,0.1"]]
opts, base_of = {}, {}
block = ""
help_lines = []
for b, BASE in enumerate(BASES):
    help_lines += [(b, l) for l in run(*(BASE + ["-help"])).stdout.splitlines()]
for b, line in help_lines:
    if not line.startswith(" "):
        block = line  # a block's title: "IcePD material: ...", "Time stepping (TS) options:", ...
    m = re.match(r"^  (-[a-z][a-z0-9_]*) <(now )?(.*?)( : (formerly )?.*?)?>:? (.*)$", line)
    if not m:
        continue
    name, default, rest = m.group(1), m.group(3).strip(), m.group(6)
    ts_checked = block.startswith("Time stepping") and name in ("-ts_dt", "-ts_max_time", "-ts_max_steps", "-ts_type")
    if not (block.startswith("IcePD") or ts_checked) or name in opts:
        continue
    if name in VARIABLE_LISTS:
        kind = "list"
    elif "(choose one of)" in rest or name == "-ts_type":
        kind = "enum"
    elif default in ("TRUE", "FALSE"):
        kind = "bool"
    elif re.fullmatch(r"-?[0-9.e+-]+(,-?[0-9.e+-]+)+", default):
        kind = "list%d" % (default.count(",") + 1)
    else:  # the first rule that matches the default ("default") or the help text ("help")
        kind = next((k for where, pattern, k in KIND_RULES if re.search(pattern, default if where == "default" else rest)), "text")
    opts[name] = kind
    base_of[name] = BASES[b]

BAD = {"real": ["abc", "nan", "1e999", "0x10", "", "-inf", "1.5.2"],
       "int": ["abc", "1.5", "18446744073709551620", "", "0x10", "1e3"],
       "list": ["1,abc,3", "", "nan,1,2", "1,,2"],
       "enum": ["nosuch", "", "1"],
       "bool": ["maybe", "2"],
       "text": None}
TEXT_BAD = {"-scene": ["no_such_scene"], "-restart": ["/nonexistent/checkpoint.h5", "/etc/hostname"],
            "-output_dir": ["/proc/icepd_cannot"], "-checkpoint_file": ["/proc/icepd_cannot/ck.h5"]}
rng = random.Random(20261216)
cases = []
for name, kind in sorted(opts.items()):
    if kind.startswith("list") and kind != "list":  # a fixed length n: one entry short or one too many as well
        n = int(kind[4:])
        pool = BAD["list"] + [",".join(["1"] * (n - 1)), ",".join(["1"] * (n + 1))]
    else:
        pool = BAD.get(kind) or []
    values = TEXT_BAD.get(name, []) if kind == "text" else rng.sample(pool, min(2, len(pool)))
    cases += [(name, kind, v) for v in values]
kinds = {}
for _, k in opts.items():
    kinds[k] = kinds.get(k, 0) + 1
print("%d options from -help (%s), %d cases" % (len(opts), ", ".join("%d %s" % (n, k) for k, n in sorted(kinds.items())), len(cases)))
check("-help lists IcePD's options", len(opts) > 60, len(opts))

bad = []
for name, kind, value in cases:
    d = outdir("fuzz") + "/out"
    try:
        BASE = base_of[name]
        p = run(*(BASE + ["-output_dir", d, name, value] if name != "-output_dir" else BASE + [name, value]),
                expect_ok=False, timeout=30)
    except subprocess.TimeoutExpired:
        bad.append("%s %r: hangs (30 s)" % (name, value))
        continue
    errs = [l for l in p.stderr.splitlines() if l.startswith("icepd: error:")]
    why = []
    if p.returncode != 1:
        why.append("exit %d" % p.returncode)
    if len(errs) != 1:
        why.append("%d error lines" % len(errs))
    elif name not in errs[0]:
        why.append("the error does not name it: %s" % errs[0])
    if os.path.exists(d):
        why.append("wrote %s" % os.listdir(d))
    if why:
        bad.append("%s %r (%s): %s" % (name, value, kind, "; ".join(why)))
for b in bad:
    print("  ", b)
check("every malformed value refused in one line naming its option, exit 1, nothing written", not bad,
      "%d of %d cases fail" % (len(bad), len(cases)))
finish()
