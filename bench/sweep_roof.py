#!/usr/bin/env python3
"""The bond loop against its roof from the instructions (docs/performance.md, "The sweep's roof").

Compiles src/bonds/sweep.cpp to assembly with the build's own flags, cuts out the inner loop of
the sweep's plain variant (no energy, no strength scatter) in double and in single precision, and
for each prints:
  - its instructions, and its vector arithmetic instructions (the FP pipes' work);
  - llvm-mca's throughput bound for the nearest CPU model LLVM 16 knows (znver4: Zen 4 runs a
    512-bit instruction as two 256-bit halves, so its bound is about twice a Zen 5's);
  - the bound on this core: vector arithmetic instructions / the 512-bit instructions a cycle the
    core retires when they mix FMA and add (bench/core_rates.cpp measures it, with the clock);
  - the cycles an iteration kernel_bench measures on the same lattice in the same minute.
An iteration is one stencil direction for one vector of cells (8 lanes in double, 16 in single);
the half sweep's iterations are the forward directions only, each pair once, with three loads and
three stores at the partner that the full sweep's have not.

  python3 bench/sweep_roof.py [--build build] [--lattice 104 200 5] [--mcpu znver4]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

from icepd import ROOT
VECTOR_OPS = re.compile(r"^\s*v(add|sub|mul|fmadd|fnmadd|fmsub|fnmsub|rsqrt14|rcp14|cmp|max|min|ptestm)\w*\s")


def flags(build):
    """The compile line of the bonds layer (flags.make) with the sweep's own options."""
    text = open(os.path.join(build, "src/CMakeFiles/icepd_bonds.dir/flags.make")).read()
    get = lambda key: (re.search(r"^%s = (.*)$" % key, text, re.M) or [None, ""])[1].split()
    return get("CXX_DEFINES") + get("CXX_INCLUDES") + get("CXX_FLAGS") + ["-O3", "-fopenmp-simd", "-fno-math-errno",
                                                                            "-ffp-contract=off"]


def loops(asm, marker):
    """Bodies of the innermost loops (label .. back-edge) that contain marker."""
    lines = asm.split("\n")
    found = []
    for i, line in enumerate(lines):
        if marker not in line:
            continue
        for j in range(i, max(0, i - 400), -1):
            m = re.match(r"^(\.L\w+):", lines[j])
            if not m:
                continue
            back = [k for k in range(i, min(len(lines), i + 400)) if re.match(r"^\s+j\w+\s+%s\s*$" % re.escape(m.group(1)), lines[k])]
            if back:
                body = [l for l in lines[j + 1:back[0] + 1] if l.strip() and not l.strip().startswith(".") and not re.match(r"^\.L\w+:", l)]
                found.append(body)
                break
    return found


STORE = re.compile(r"^\s*vmovup[sd]\s+%zmm\d+,\s*\S*\(")


def plain(bodies, half=False):
    """The variant without energy or scatter (no conversions), the full sweep's (no store) or the
    half sweep's (stores at the partner), the fewest instructions."""
    cands = [b for b in bodies if not any(re.search(r"vcvt|vpmovzx|vmaxp|vdivp", l) for l in b)
             and any(STORE.match(l) for l in b) == half]
    return min(cands, key=len) if cands else None


def mca(body, mcpu):
    tool = shutil.which("llvm-mca-16") or shutil.which("llvm-mca")
    if not tool:
        return None
    with tempfile.NamedTemporaryFile("w", suffix=".s", delete=False) as f:
        f.write("\n".join(body) + "\n")
    out = subprocess.run([tool, "-mcpu=" + mcpu, "-iterations=300", f.name], capture_output=True, text=True).stdout
    os.unlink(f.name)
    m = re.search(r"Block RThroughput:\s*([\d.]+)", out)
    return float(m.group(1)) if m else None


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--lattice", nargs=3, type=int, default=[104, 200, 5], help="kernel_bench's box, points a side (default: a sheet rank's part)")
    ap.add_argument("--mcpu", default="znver4")
    a = ap.parse_args()
    asm = run(["g++", *flags(a.build), "-S", "-o", "-", os.path.join(ROOT, "src/bonds/sweep.cpp")])
    rates = run([os.path.join(a.build, "bin/core_rates")])
    ghz = float(re.search(r"clock ([\d.]+) GHz", rates).group(1))
    mixed = float(re.search(r"mixed\s+([\d.]+) a cycle", rates).group(1))
    bench = run([os.path.join(a.build, "bin/kernel_bench"), *map(str, a.lattice), "4", "20"])
    ns = {"double": float(re.search(r"sweep: [\d.e+]+ iterations of 8 lanes, ([\d.]+) ns each", bench).group(1)),
          "single": float(re.search(r"single precision: [\d.e+]+ iterations of 16 lanes, ([\d.]+) ns each", bench).group(1))}
    rate = {"double": re.search(r"sweep: best of \d+: [\d.]+ ms per evaluation, ([\d.]+) M", bench).group(1),
            "single": re.search(r"sweep, single precision: [\d.]+ ms per evaluation, ([\d.]+) M", bench).group(1)}
    for p in ("double", "single"):
        m = re.search(r"half sweep, %s precision: [\d.]+ ms per evaluation, ([\d.]+) M.*? iterations of \d+ lanes, ([\d.]+) ns each" % p, bench)
        rate[p + ", half"], ns[p + ", half"] = m.group(1), float(m.group(2))
    fill = float(re.search(r"lanes that hold a bond: ([\d.]+) %", bench).group(1))
    load = re.search(r"load average ([\d.]+)", bench).group(1)
    print("sweep_roof: clock %.3f GHz, %.2f 512-bit FMA/add instructions a cycle (mixed), lattice %s, %.1f %% of lanes a bond, load average %s"
          % (ghz, mixed, " x ".join(map(str, a.lattice)), fill, load))
    print("| loop | instructions | vector arithmetic | llvm-mca %s bound | this core's FP bound | measured | of the bound | M pair-bond updates/s |" % a.mcpu)
    print("|---|---|---|---|---|---|---|---|")
    for name, marker in (("double", "vrsqrt14pd"), ("single", "vrcp14ps"), ("double, half", "vrsqrt14pd"), ("single, half", "vrcp14ps")):
        body = plain(loops(asm, marker), name.endswith("half"))
        if body is None:
            print("| %s | loop not found in the assembly | | | | | | |" % name)
            continue
        vec = sum(1 for l in body if VECTOR_OPS.match(l))
        bound = vec / mixed
        meas = ns[name] * ghz
        rt = mca(body, a.mcpu)
        print("| %s | %d | %d | %s | %.1f cycles | %.1f cycles | %.0f %% | %s |"
              % (name, len(body), vec, "%.1f cycles" % rt if rt else "no llvm-mca", bound, meas, 100 * bound / meas, rate[name]))


if __name__ == "__main__":
    sys.exit(main())
