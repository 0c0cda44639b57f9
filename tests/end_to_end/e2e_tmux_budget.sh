#!/usr/bin/env bash
# The dashboard's map and phase sweep priced before they allocate (issue 25): the long-period
# set 100/9973/9967/100 in the real binary, at 120x40 in colour and 80x24 without. The phase
# sweep (60 states) and the map (48 x 16) are each over the 2 GiB limit beside the live
# point, so each pane says "failed" with the estimate and the limit, no map cell is computed,
# the process stays under the budget's figure, and q quits with the terminal restored.
# Usage: tests/end_to_end/e2e_tmux_budget.sh PATH/TO/gearphase   (tests/end_to_end/e2e_tmux.rs runs it)
set -euo pipefail

BIN=${1:?usage: e2e_tmux_budget.sh PATH/TO/gearphase}
SOCK="gearphase-e2e-budget-$$"
# shellcheck source=tests/end_to_end/e2e_tmux_common.sh
source "$(dirname "$0")/e2e_tmux_common.sh"

AFTER='echo GEARPHASE_EXIT=$?; sleep 120'
LONG="--teeth 100,9973,9967,100 --ks 1e9"

run() {
    local cols=$1 rows=$2 env=$3
    RUNS=$((RUNS + 1))
    SESSION="budget$RUNS"
    T new-session -d -s "$SESSION" -x "$cols" -y "$rows" -c "$WORK" \
        "cd '$WORK' && env $env '$BIN' tui $LONG; $AFTER"
    wait_for "Parameters" 60
}

# ---- 120x40, colour: both refusals read whole in their panes
run 120 40 "TERM=xterm-256color"
wait_match "failed: invalid grid = 768 steady states" 120
wait_for "invalid grid = 60 steady states" 30
screen | grep -qF "GEARPHASE_MEMORY_LIMIT_GIB" || fail "no way to raise the limit named"
screen | grep -qE "[0-9.]+ GiB\): too" || fail "no memory figure in the refusal"
screen | grep -qE "[0-9]+/768 cells" && fail "map cells computed despite the refusal"
pid=$(T display -p -t "$SESSION" '#{pane_pid}')
gp=$(pgrep -P "$pid" -f "tui $LONG" || true)
if [ -n "$gp" ]; then
    peak_kb=$(awk '/VmHWM/ {print $2}' "/proc/$gp/status")
    # the live point's run (series and engine) alone: about 2.5 GB; the refused map would
    # have added about 4 GB (17 MB a cell, issue 25)
    [ "$peak_kb" -lt 3500000 ] || fail "peak memory $peak_kb kB"
fi
keys q
wait_for "GEARPHASE_EXIT=0" 30
echo "budget run (120x40: sweep and map refused with their figures, q): ok"

# ---- 80x24 without colour: the refusal is still said
run 80 24 "NO_COLOR=1 TERM=xterm-256color"
wait_match "sweep failed|failed: invalid grid" 120
keys q
wait_for "GEARPHASE_EXIT=0" 30
echo "budget run (80x24, NO_COLOR=1: refused, q): ok"
