#!/usr/bin/env python3
"""RMS and Poincare mismatch against the length of the transient, for docs/engine.md ("The
same answer at any run length").

Usage: scripts/long_runs.py [--gearphase target/release/gearphase]
                            [--cycles 300,3000,100000,700000,2000000,10000000]
                            [--rk-cycles 3000,1000000] [--reference 100000]

For each case and each transient length N it runs
`gearphase simulate CASE --transient-cycles N --json -q` with the exact engine (and with
`--engine rk` for the --rk-cycles lengths) and prints one Markdown table row per run: the
RMS of u1' and u3', the larger relative difference of the two from the exact engine's run
with the --reference transient, the verdict with its period, and the Poincare mismatch. The
exact engine takes about 3 us per stage-I cycle (30 s for 10,000,000 cycles), RK about 70 us.
"""

import argparse
import json
import subprocess
import sys

CASES = [
    ("ratio1, Omega 0.8", ["--preset", "ratio1", "--omega", "0.8"]),
    ("ratio2, Omega 0.74", ["--preset", "ratio2", "--omega", "0.74"]),
    ("ratio3, Omega 1.0", ["--preset", "ratio3", "--omega", "1.0"]),
    (
        "19/48/17/53, Omega 1.2",
        ["--teeth", "19,48,17,53", "--module-mm", "3.2", "--face-width-mm", "16", "--omega", "1.2"],
    ),
]


def simulate(gearphase, case, cycles, engine):
    cmd = [gearphase, "simulate", *case, "--transient-cycles", str(cycles), "--engine", engine]
    out = subprocess.run([*cmd, "--json", "-q"], capture_output=True, text=True)
    if out.returncode != 0:
        return {"error": out.stderr.strip().splitlines()[-1]}
    return json.loads(out.stdout)


def verdict(d):
    if "error" in d:
        return d["error"]
    period = d.get("period_mesh_cycles")
    return f"{d['verdict']} {period}" if period else d["verdict"]


def rms(d):
    return [d["rms_u1_dot"], d["rms_u3_dot"]]


def cells(d, ref):
    if "error" in d:
        return ["", "", "", verdict(d), ""]
    if ref is None or "error" in ref:
        diff = ""
    else:
        diff = f"{max(abs(a - b) / abs(b) for a, b in zip(rms(d), rms(ref))):.1e}"
    return [
        f"{d['rms_u1_dot']:.10f}",
        f"{d['rms_u3_dot']:.10f}",
        diff,
        verdict(d),
        f"{d['poincare_mismatch']:.1e}",
    ]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gearphase", default="target/release/gearphase")
    ap.add_argument("--cycles", default="300,3000,100000,700000,2000000,10000000")
    ap.add_argument("--rk-cycles", default="3000,1000000")
    ap.add_argument("--reference", type=int, default=100000)
    args = ap.parse_args()
    lengths = [int(n) for n in args.cycles.split(",")]
    rk_lengths = [int(n) for n in args.rk_cycles.split(",") if n]
    print(
        f"| case | transient cycles | engine | RMS u1' | RMS u3' | rel. diff. from "
        f"{args.reference:,} | verdict (period) | Poincare mismatch |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, case in CASES:
        ref = simulate(args.gearphase, case, args.reference, "exact")
        runs = [(n, "exact") for n in lengths] + [(n, "rk") for n in rk_lengths]
        for n, engine in sorted(runs):
            same = n == args.reference and engine == "exact"
            d = ref if same else simulate(args.gearphase, case, n, engine)
            print("| " + " | ".join([name, f"{n:,}", engine, *cells(d, ref)]) + " |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
