#!/usr/bin/env python3
"""Auto against march on the compare maps, checked against a long march.

Usage: scripts/steady_evidence.py [--bin PATH] [--out DIR] [--long 5000] [--tolerance 1e-4]
                                  [--sets ratio1,ratio2,ratio3,custom] [--jobs 2]

For each gear set (the three presets and the set 19/48/17/53, module 3.2 mm, face width 16 mm)
it runs the compare map (`sweep`, Omega 0.1:2.5:121, phi full:26) with `--steady march` and with
`--steady auto`, then re-runs every cell where the two differ (an RMS by more than the
tolerance, relative, or the verdict) as a march with a LONG-cycle transient (`simulate
--steady march --transient-cycles LONG`). A differing cell agrees when auto is periodic and
equal to the long march to the tolerance (both stages' RMS, the long march periodic too), or
when neither repeats (a window average is no steady value); the others are listed. It also
counts the verdicts of each map. docs/orbits.md quotes its output.
"""

import argparse
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from compare_steady import gap, read

SETS = {
    "ratio1": ["--preset", "ratio1"],
    "ratio2": ["--preset", "ratio2"],
    "ratio3": ["--preset", "ratio3"],
    "custom": ["--teeth", "19,48,17,53", "--module-mm", "3.2", "--face-width-mm", "16"],
}
GRID = ["--omega", "0.1:2.5:121", "--phase", "full:26"]


def sweep(binary, gear, steady, path, extra=()):
    subprocess.run([binary, "-q", "sweep", *gear, *GRID, "--steady", steady, *extra,
                    "--csv", path], check=True, stdout=subprocess.DEVNULL)
    return read(path)


def run_json(binary, gear, cell, extra):
    out = subprocess.run([binary, "-q", "simulate", *gear, "--omega", cell[0], "--phase",
                          cell[1], *extra, "--json"], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)


def long_march(binary, gear, cell, cycles):
    d = run_json(binary, gear, cell, ["--steady", "march", "--transient-cycles", str(cycles)])
    return {"rms_u1_dot_nd": d["rms_u1_dot"], "rms_u3_dot_nd": d["rms_u3_dot"],
            "verdict": d["verdict"], "period_mesh_cycles": d["period_mesh_cycles"],
            "record_cycles": d["record_cycles"]}


def kind(a, r):
    """Which kind of disagreement auto's `a` and the long march's `r` are (docs/orbits.md)."""
    if a["verdict"] == "periodic" and r["verdict"] == "periodic":
        if int(a["period_mesh_cycles"]) != int(r["period_mesh_cycles"]):
            return "another attractor (another period)"
        if int(r["record_cycles"]) % int(r["period_mesh_cycles"]):
            return "the same period, the record not a whole number of it"
        return "the same period, RMS apart"
    if a["verdict"] == "periodic":
        return "the long march not yet periodic"
    return "periodic only after more than auto's transient"


def counts(rows):
    c = {}
    for r in rows.values():
        c[r["verdict"]] = c.get(r["verdict"], 0) + 1
    return ", ".join(f"{k} {v}" for k, v in sorted(c.items()))


def classify(a, r, tol):
    """Why auto's result `a` and the long march's `r` go together, or None when they do not."""
    if a["verdict"] == "periodic":
        if r["verdict"] == "periodic" and gap(a, r) <= tol:
            return "equal"
        return None
    # a window average is no steady value: both records not repeating is the agreement
    return "both not periodic" if r["verdict"] != "periodic" else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="target/release/gearphase")
    ap.add_argument("--out", default="steady-evidence")
    ap.add_argument("--long", type=int, default=5000)
    ap.add_argument("--tolerance", type=float, default=1e-4)
    ap.add_argument("--sets", default=",".join(SETS))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--sample", type=int, default=20,
                    help="cells auto calls not periodic re-marched with 10x their transient")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for name in a.sets.split(","):
        gear = SETS[name]
        march = sweep(a.bin, gear, "march", f"{a.out}/{name}_march.csv")
        auto = sweep(a.bin, gear, "auto", f"{a.out}/{name}_auto.csv")
        differ = sorted((k for k in march
                         if gap(march[k], auto[k]) > a.tolerance
                         or march[k]["verdict"] != auto[k]["verdict"]),
                        key=lambda k: (float(k[0]), float(k[1])))
        with ThreadPoolExecutor(a.jobs) as pool:
            longs = list(pool.map(lambda k: long_march(a.bin, gear, k, a.long), differ))
        why = [classify(auto[k], r, a.tolerance) for k, r in zip(differ, longs)]
        print(f"{name}: {len(march)} cells; march: {counts(march)}; auto: {counts(auto)}")
        print(f"  auto and march differ (RMS by more than {a.tolerance:g} or verdict) in "
              f"{len(differ)} cells; against the {a.long}-cycle march: "
              f"{why.count('equal')} periodic and equal to {a.tolerance:g}, "
              f"{why.count('both not periodic')} not periodic in both, "
              f"{why.count(None)} otherwise")
        with open(f"{a.out}/{name}_differ.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["omega_nd", "phi_cycles", "auto_steady", "auto_verdict", "march_verdict",
                        "long_verdict", "auto_vs_long", "march_vs_long", "agreement"])
            for k, r, y in zip(differ, longs, why):
                w.writerow([*k, auto[k]["steady"], auto[k]["verdict"], march[k]["verdict"],
                            r["verdict"], f"{gap(auto[k], r):.2e}", f"{gap(march[k], r):.2e}",
                            y or "none"])
        kinds = {}
        for k, r, y in zip(differ, longs, why):
            if y is None:
                kinds[kind(auto[k], r)] = kinds.get(kind(auto[k], r), 0) + 1
        for x, n in sorted(kinds.items()):
            print(f"    {x}: {n}")
        for k, r, y in zip(differ, longs, why):
            if y is None:
                print(f"  Omega {k[0]} phi {k[1]}: auto {auto[k]['steady']} "
                      f"{auto[k]['verdict']} {auto[k]['period_mesh_cycles']}, {a.long}-cycle "
                      f"march {r['verdict']} {r['period_mesh_cycles']}, "
                      f"RMS apart {gap(auto[k], r):.1e}")
        aperiodic = sorted((k for k in auto if auto[k]["verdict"] == "not-periodic"),
                           key=lambda k: (float(k[0]), float(k[1])))
        if a.sample == 0:
            continue
        sample = aperiodic[::max(1, len(aperiodic) // a.sample)][:a.sample]
        with ThreadPoolExecutor(a.jobs) as pool:
            used = list(pool.map(lambda k: run_json(a.bin, gear, k, ["--steady", "auto"]),
                                 sample))
        transient = {k: 10 * u["transient_cycles"] for k, u in zip(sample, used)}
        with ThreadPoolExecutor(a.jobs) as pool:
            tenfold = list(pool.map(lambda k: long_march(a.bin, gear, k, transient[k]), sample))
        still = sum(r["verdict"] != "periodic" for r in tenfold)
        print(f"  not periodic by auto: {len(aperiodic)}; of {len(sample)} sampled, "
              f"{still} still do not repeat with a 10x longer transient")
        for k, r in zip(sample, tenfold):
            if r["verdict"] == "periodic":
                print(f"    Omega {k[0]} phi {k[1]}: periodic after {transient[k]} cycles")
    return 0


if __name__ == "__main__":
    sys.exit(main())
