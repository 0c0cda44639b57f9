#!/usr/bin/env bash
# Run the release binary on a fixed set of two-stage operating points and write every output
# (stdout, stderr and exit code of each command) into DIR, one file per command. Run it on two
# builds and compare the folders with `diff -r`: a refactoring that must keep the results bit
# for bit leaves no difference.
#
#   scripts/identity_outputs.sh DIR [BINARY]    (BINARY defaults to target/release/gearphase)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 DIR [BINARY]" >&2
  exit 2
fi
out=$1
bin=${2:-target/release/gearphase}
[ -x "$bin" ] || { echo "no binary at $bin (cargo build --release)" >&2; exit 2; }
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

# run NAME ARGS...: stdout, stderr and the exit code of `gearphase ARGS...` into DIR/NAME.*
run() {
  local name=$1
  shift
  local rc=0
  "$bin" "$@" >"$out/$name.out" 2>"$out/$name.err" || rc=$?
  echo "$rc" >"$out/$name.rc"
}

# 24 operating points: every preset, both engines, four (Omega, phi)
for preset in ratio1 ratio2 ratio3; do
  for engine in exact rk; do
    for point in 0.6:0 0.8:0.1 1.2:0.05 1.6:0.2; do
      omega=${point%%:*}
      phase=${point##*:}
      run "simulate-$preset-$engine-$omega-$phase" simulate --preset "$preset" \
        --engine "$engine" --omega "$omega" --phase "$phase" --json
    done
  done
done
# the readable table, a long transient, exact RMS, a transmission error, a staircase, per-stage inputs
run simulate-text-ratio2 simulate --preset ratio2 --omega 0.7 --phase 0.019
run simulate-text-unsettled simulate --preset ratio1 --omega 1.3 --transient-cycles 2
run simulate-json-unsettled simulate --preset ratio1 --omega 1.3 --transient-cycles 2 --json
run simulate-exact-rms simulate --preset ratio3 --omega 0.9 --rms exact --json
run simulate-te simulate --preset ratio1 --omega 0.9 --te-amplitude-mm 0.01,0.02 --json
run simulate-curve simulate --preset ratio1 --omega 0.9 --stiffness ishikawa --tvms curve --json
run simulate-custom simulate --teeth 19,48,17,53 --module-mm 3.2 --face-width-mm 16 \
  --backlash-mm 0.05,0.03 --kt 3e8,4e8 --omega 1.1 --phase 0.01 --json
# the steady-state modes, with auto's fallbacks of each kind (their reasons are in the JSON)
run simulate-shoot simulate --preset ratio2 --omega 0.7 --phase 0.019 --steady shoot --json
for point in 0.2:0.09615384615384616 0.52:0 1.6:0.4423076923076923 0.64:0.11538461538461539 0.8:0; do
  omega=${point%%:*}
  phase=${point##*:}
  run "simulate-auto-$omega" simulate --omega "$omega" --phase "$phase" --steady auto --json
  run "simulate-auto-text-$omega" simulate --omega "$omega" --phase "$phase" --steady auto
done
run orbit-ratio1 orbit --omega 0.8 --json
run orbit-static orbit --omega 0.8 --from static
# sweeps
run phase-sweep-json phase-sweep --preset ratio2 --omega 0.7 --points 25 --json
run phase-sweep-text phase-sweep --preset ratio1 --omega 0.9 --points 25
run phase-sweep-csv phase-sweep --preset ratio3 --omega 1.1 --points 17 --csv phase.csv
cp phase.csv "$out/phase-sweep.csv"
run sweep-csv sweep --preset ratio1 --omega 0.5:1.5:5 --phase full:5 --csv sweep.csv
cp sweep.csv "$out/sweep.csv"
run sweep-up sweep --preset ratio2 --omega 0.6:1.0:4 --phase full:3 --continuation both \
  --csv sweep-up.csv
cp sweep-up.csv "$out/sweep-up.csv"
run sweep-starts sweep --preset ratio2 --omega 0.7 --phase 0 --initial-states 4 --csv starts.csv
cp starts.csv "$out/sweep-starts.csv"
run sweep-json sweep --preset ratio3 --omega 0.8:1.2:3 --phase full:3 --json
run sweep-multi-json sweep --preset ratio1 --omega 1.0 --phase 0.1 --initial-states 3 --json
run spectrum spectrum --preset ratio1 --omega 0.9 --phase 0 --phase 0.2 --out spec
run response response --preset ratio2 --omega 0.7 --phase 0.01 --out resp
for f in spec/*.csv spec/*.svg resp/*.csv resp/*.svg; do
  [ -e "$f" ] && cp "$f" "$out/$(dirname "$f")-$(basename "$f")"
done
run optimal-csv optimal --preset ratio1 --omega 0.5:1.5:5 --phase full:9 --csv optimal.csv
cp optimal.csv "$out/optimal.csv"
run optimal-json optimal --preset ratio3 --omega 0.6:1.2:3 --phase full:9 --stage 2 --json
run theory-ratio1 theory --preset ratio1 --json
run theory-ratio2 theory --preset ratio2
run compare compare --preset ratio1 --preset ratio2 --omega 0.5:1.5:4 --phase full:5 --out cmp
# its progress line gives the wall-clock time: masked
sed -i -E 's/ in [0-9.]+ (s|min)/ in T \1/' "$out/compare.err"
for f in cmp/*.md cmp/*.csv cmp/*.json; do
  [ -e "$f" ] && cp "$f" "$out/compare-$(basename "$f")"
done
# refusals whose messages carry a hint
run err-rk-shoot simulate --engine rk --steady shoot
run err-memory simulate --samples-per-cycle 1000000 --record-cycles 100000
run err-samples simulate --samples-per-cycle 100000000
run err-deflection simulate --torque 1e9
run err-rk-steps simulate --engine rk --steps-per-cycle 4
run err-range sweep --omega 0.5:0.4:3
run err-speed sweep --omega=-1:2:3
run err-optimal optimal --phase 0:0.01:2 --omega 0.5
run err-budget sweep --omega 0.1:2.5:3000 --phase full:3000 --transient-cycles 100000
echo "identity outputs in $out ($(ls "$out" | wc -l) files)"
