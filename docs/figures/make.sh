#!/bin/sh
# Regenerate the figures of docs/branches.md from the release binary.
# Run from the repository root: sh docs/figures/make.sh
set -eu
cargo build --release --quiet
bin=target/release/gearphase
dir=docs/figures
# the S of the softening resonance: two folds, the jumps of the marching sweeps between them
$bin branch --preset ratio1 --phase 0 --omega 0.8:0.68 --plot "$dir/branch_ratio1.png" >/dev/null
# the whole branch of docs/branches.md's timing, period-2 branches switched to
$bin branch --preset ratio1 --phase 0 --omega 0.3:2.0 --sweep-points 80 \
    --plot "$dir/branch_ratio1_wide.png" >/dev/null
