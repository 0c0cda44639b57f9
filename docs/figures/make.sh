#!/bin/sh
# Regenerate every computed figure and table kept in docs/ from the release binary:
# docs/figures/ (the branches of docs/branches.md) and docs/paper-compare/ (the paper's study).
# Run from the repository root: sh docs/figures/make.sh
# tests/cli/docs_figures.rs recomputes a slice of docs/paper-compare/ and fails when it is stale.
set -eu
cargo build --release --quiet
bin=target/release/gearphase
dir=docs/figures
# the S of the softening resonance: two folds, the jumps of the marching sweeps between them
$bin branch --preset ratio1 --phase 0 --omega 0.8:0.68 --plot "$dir/branch_ratio1.png" >/dev/null
# the whole branch of docs/branches.md's timing, period-2 branches switched to
$bin branch --preset ratio1 --phase 0 --omega 0.3:2.0 --sweep-points 80 \
    --plot "$dir/branch_ratio1_wide.png" >/dev/null
# the four sets of docs/branches.md over Omega 0.05-2.5 (the paper's, then the coprime
# 19/48/17/53 set of module 3.2 mm): the branch from the marched orbit at 0.05 and those
# restarted from marching where one stops short; then that set's case of issue 23, 0.09:0.18
own="--teeth 19,48,17,53 --module-mm 3.2 --face-width-mm 16"
for set in ratio1 ratio2 ratio3; do
    $bin branch --preset "$set" --phase 0 --omega 0.05:2.5 --no-switch --sweep-points 120 \
        --plot "$dir/branch_${set}_full.png" >/dev/null
done
# shellcheck disable=SC2086
$bin branch $own --phase 0 --omega 0.05:2.5 --no-switch --sweep-points 120 \
    --plot "$dir/branch_19-48-17-53_full.png" >/dev/null
# shellcheck disable=SC2086
$bin branch $own --phase 0 --omega 0.09:0.18 --no-switch --sweep-points 91 \
    --plot "$dir/branch_19-48-17-53.png" >/dev/null

# the paper's study on the default grid; only the files listed in docs/paper-compare/README.md
# are kept (the full maps and the SVGs are large and are rewritten by the same command)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
$bin compare --preset ratio1 --preset ratio2 --preset ratio3 --out "$out" >/dev/null
for f in report.md phase_table.md phase_table.csv summary.csv resonances.csv maxmin.csv \
    optimal_ratio1.csv optimal_ratio2.csv optimal_ratio3.csv \
    map_ratio1.png map_ratio2.png rms_max.png rms_min.png optimal_distribution.png; do
    cp "$out/$f" docs/paper-compare/
done
