#!/usr/bin/env python3
"""The cost model's estimate against the measured CPU time and peak memory, for
docs/limits.md ("Cost model: estimate against measurement").

Usage: scripts/cost_table.py [--gearphase target/release/gearphase] [--write docs/limits.md]
                             [--quick]

Each case runs `gearphase sweep -q CASE --force --csv TMP` under `/usr/bin/time` and reads the
estimate `sweep` prints before it starts ("... (X CPU s), Y MiB") against the CPU time measured
(user + system) and the peak resident memory (maximum RSS). CPU time is compared, not wall
time: on a busy machine the wall time is longer in proportion to the load, and on an idle one
it is the CPU time over the worker threads. `--write FILE` replaces the table between the
markers `<!-- cost-table -->` and `<!-- /cost-table -->` in FILE; otherwise it is printed.
`--quick` leaves out the 768-point sweep of the long-period set (about 10 CPU minutes).
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

LONG = ["--teeth", "100,9973,9967,100", "--ks", "1e9"]

CASES = [
    ("ratio1, default grid (121 x 25)", []),
    ("12/25/13/24, 41 x 25", ["--teeth", "12,25,13,24", "--omega", "0.1:2.5:41"]),
    (
        "ratio1 at Omega 0.02, 50 phases, 2000-cycle transient, march",
        ["--omega", "0.02", "--phase", "full:50", "--transient-cycles", "2000",
         "--record-cycles", "2", "--steady", "march"],
    ),
    ("ratio1, RK, 5 x 4", ["--engine", "rk", "--omega", "0.5:2.5:5", "--phase", "full:4"]),
    ("ratio1, RK, 5 x 4, march", ["--engine", "rk", "--omega", "0.5:2.5:5", "--phase",
                                  "full:4", "--steady", "march"]),
    ("ratio2, march, 25 x 9", ["--preset", "ratio2", "--steady", "march", "--omega",
                               "0.3:1.8:25", "--phase", "full:9"]),
    ("100/2003/1999/100, 1 x 8", ["--teeth", "100,2003,1999,100", "--ks", "1e9", "--omega",
                                  "1", "--phase", "full:8"]),
    ("100/4999/4993/100, 3 x 3", ["--teeth", "100,4999,4993,100", "--ks", "1e9", "--omega",
                                  "0.5:1.5:3", "--phase", "full:3"]),
    ("100/9973/9967/100, one point", [*LONG, "--omega", "1", "--phase", "0"]),
    ("100/9973/9967/100, one point, march", [*LONG, "--omega", "1", "--phase", "0",
                                              "--steady", "march"]),
    ("100/9973/9967/100, 1 x 4", [*LONG, "--omega", "1", "--phase", "full:4"]),
    ("100/9973/9967/100, 4 x 1", [*LONG, "--omega", "1:1.3:4", "--phase", "0"]),
    ("100/9973/9967/100, 6 x 4", [*LONG, "--omega", "0.3:1.8:6", "--phase", "full:4"]),
]

BIG = ("100/9973/9967/100, 48 x 16 (issue 25)",
       [*LONG, "--omega", "0.3:1.8:48", "--phase", "full:16"])

ESTIMATE = re.compile(r"\(([0-9.]+) CPU s\), ([0-9.]+) (MiB|GiB)")
MEASURED = re.compile(r"^MEASURED ([0-9.]+) ([0-9.]+) ([0-9]+)$", re.M)


def measure(gearphase, args, csv):
    cmd = ["/usr/bin/time", "-f", "MEASURED %U %S %M",
           gearphase, "sweep", "-q", *args, "--force", "--csv", csv]
    # --force lifts the time limit only: the 48 x 16 sweep's 4.3 GiB needs a higher memory limit
    env = {**os.environ, "GEARPHASE_MEMORY_LIMIT_GIB": "6"}
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{out.stderr}")
    est = ESTIMATE.search(out.stderr)
    got = MEASURED.search(out.stderr)
    if not (est and got):
        sys.exit(f"no estimate or measurement in:\n{out.stderr}")
    scale = 1024.0 if est.group(3) == "GiB" else 1.0
    est_cpu, est_mib = float(est.group(1)), float(est.group(2)) * scale
    cpu = float(got.group(1)) + float(got.group(2))
    rss_mib = int(got.group(3)) / 1024.0
    return est_cpu, cpu, est_mib, rss_mib


def table(gearphase, cases):
    rows = [
        "| run | CPU estimated | CPU measured | ratio | memory estimated | peak RSS | ratio |",
        "|---|---|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for label, args in cases:
            est_cpu, cpu, est_mib, rss = measure(gearphase, args, os.path.join(tmp, "x.csv"))
            rows.append(
                f"| {label} | {est_cpu:.3g} s | {cpu:.3g} s | {est_cpu / max(cpu, 1e-3):.2f} "
                f"| {est_mib:.0f} MiB | {rss:.0f} MiB | {est_mib / rss:.2f} |"
            )
            print(rows[-1], file=sys.stderr)
    return "\n".join(rows)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--gearphase", default="target/release/gearphase")
    p.add_argument("--write", help="the Markdown file whose marked table is replaced")
    p.add_argument("--quick", action="store_true", help="leave out the 768-point sweep")
    a = p.parse_args()
    cases = CASES if a.quick else [*CASES, BIG]
    text = table(a.gearphase, cases)
    if not a.write:
        print(text)
        return
    with open(a.write) as f:
        doc = f.read()
    start, end = "<!-- cost-table -->\n", "<!-- /cost-table -->"
    i, j = doc.index(start) + len(start), doc.index(end)
    with open(a.write, "w") as f:
        f.write(doc[:i] + text + "\n" + doc[j:])


if __name__ == "__main__":
    main()
