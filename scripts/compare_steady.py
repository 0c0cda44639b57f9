#!/usr/bin/env python3
"""Agreement of two sweep CSVs of the same grid, e.g. `--steady auto` against `--steady march`.

Usage: scripts/compare_steady.py MARCH.csv OTHER.csv [--reference LONG.csv] [--tolerance 1e-6]

A cell agrees when both RMS columns are equal to the relative tolerance. The others are listed
with a reason. With --reference (the same grid marched with a much longer transient, e.g.
--transient-cycles 20000) a disagreement is "marching had not settled" when the reference
agrees with OTHER, and "another attractor" when it does not; without it, only "not periodic by
marching" (record halves differ) is told apart from "differs".
"""

import argparse
import csv
import sys


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
    return {(r["omega_nd"], r["phi_cycles"]): r for r in rows}


def rel(a, b):
    a, b = float(a), float(b)
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def gap(a, b):
    """Largest relative RMS difference of two rows (both stages)."""
    return max(rel(a["rms_u1_dot_nd"], b["rms_u1_dot_nd"]),
               rel(a["rms_u3_dot_nd"], b["rms_u3_dot_nd"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("march")
    ap.add_argument("other")
    ap.add_argument("--reference")
    ap.add_argument("--tolerance", type=float, default=1e-6)
    a = ap.parse_args()
    m, o = read(a.march), read(a.other)
    ref = read(a.reference) if a.reference else None
    if m.keys() != o.keys() or (ref is not None and ref.keys() != m.keys()):
        sys.exit("the tables are not of the same grid")
    paths = {}
    for r in o.values():
        p = r.get("steady", "march")
        paths[p] = paths.get(p, 0) + 1
    bad = [(k, gap(m[k], o[k])) for k in m if gap(m[k], o[k]) > a.tolerance]
    n = len(m)
    print(f"cells {n}; paths of {a.other}: "
          + ", ".join(f"{p} {c}" for p, c in sorted(paths.items())))
    print(f"agree to {a.tolerance:g} relative: {n - len(bad)} of {n} "
          f"({100.0 * (n - len(bad)) / n:.2f} %)")
    if ref is not None:
        near = sum(1 for k in m if gap(ref[k], o[k]) <= a.tolerance)
        print(f"{a.other} against {a.reference}: {near} of {n} ({100.0 * near / n:.2f} %) "
              f"agree; {a.march} against it: "
              f"{sum(1 for k in m if gap(ref[k], m[k]) <= a.tolerance)}")
    for p in sorted(paths):
        ks = [k for k in m if o[k].get("steady", "march") == p]
        line = (f"  {p}: {sum(1 for k in ks if gap(m[k], o[k]) <= a.tolerance)} of {len(ks)} "
                f"agree with {a.march}")
        if ref is not None:
            line += (f", {sum(1 for k in ks if gap(ref[k], o[k]) <= a.tolerance)} with "
                     f"{a.reference}")
        print(line)
    reasons = {}
    for (om, ph), d in sorted(bad, key=lambda x: (float(x[0][0]), float(x[0][1]))):
        mr, orow = m[(om, ph)], o[(om, ph)]
        if ref is not None:
            dr = gap(ref[(om, ph)], orow)
            why = ("marching had not settled" if dr <= a.tolerance
                   else f"another attractor (reference differs by {dr:.1e})")
        elif mr["periodic"] != "true":
            why = "not periodic by marching"
        else:
            why = "differs"
        key = why.split(" (")[0]
        reasons[key] = reasons.get(key, 0) + 1
        print(f"  Omega {float(om):.4f} phi {float(ph):.5f}: {orow.get('steady', 'march')}, "
              f"RMS u1' {float(mr['rms_u1_dot_nd']):.6g} (march) vs "
              f"{float(orow['rms_u1_dot_nd']):.6g} (rel {d:.2e}), "
              f"march periodic {mr['periodic']}: {why}")
    for why, c in sorted(reasons.items()):
        print(f"{why}: {c}")


if __name__ == "__main__":
    main()
