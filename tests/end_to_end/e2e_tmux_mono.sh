#!/usr/bin/env bash
# The real dashboard at 80x24 without colour, in a detached tmux session: once with NO_COLOR=1,
# once with TERM=dumb. Checks the help pages fit and page, the legends carry glyphs (u1'⠒ u3'•,
# the strip's █▀▄·), no colour escape codes reach the screen, and q restores the terminal.
# Usage: tests/end_to_end/e2e_tmux_mono.sh PATH/TO/gearphase   (tests/end_to_end/e2e_tmux.rs runs it)
set -euo pipefail

BIN=${1:?usage: e2e_tmux_mono.sh PATH/TO/gearphase}
SOCK="gearphase-e2e-mono-$$"
# shellcheck source=tests/end_to_end/e2e_tmux_common.sh
source "$(dirname "$0")/e2e_tmux_common.sh"

# start ENV: the dashboard on ratio2 under the environment ENV (e.g. NO_COLOR=1 TERM=xterm)
start() {
    local old=$SESSION
    RUNS=$((RUNS + 1))
    SESSION="mono$RUNS"
    T new-session -d -s "$SESSION" -x 80 -y 24 -c "$WORK" \
        "env $1 '$BIN' tui --preset ratio2; echo GEARPHASE_EXIT=\$?; sleep 120"
    [ "$old" = none ] || T kill-session -t "$old" 2>/dev/null || true
    wait_for "Parameters" 30
}

# no SGR colour parameter (30-38, 40-48, 90-97, 100-107) in what tmux holds for the screen;
# 39 and 49 (default colours) are how tmux writes a reset
no_colour() {
    local bad
    bad=$(T capture-pane -e -p -t "$SESSION" | grep -oP '\e\[[0-9;]*m' | tr -d '\033[m' |
        tr ';' '\n' | grep -E '^(3[0-8]|4[0-8]|9[0-7]|10[0-7])$' | sort -u | tr '\n' ' ' || true)
    [ -z "$bad" ] || fail "colour codes on screen: $bad"
}

run() {
    start "$1"
    wait_for "u1'⠒ u3'•"
    # the library's steady state first on the status bar once it is known
    wait_match "^ live · (period-|NOT )" 60
    no_colour
    # the help: the keys page fits 80x24 with its footer, and pages on
    keys '?'
    wait_for "Help: Keys (1/3)"
    wait_for "page 1/"
    keys Right
    wait_for "Help: Keys (2/3)"
    keys Right
    wait_for "Help: Keys (3/3)"
    keys Right
    wait_for "Help: Parameters"
    wait_for "Backspace fixes it, Esc cancels."
    keys x
    # the phasing view: a window of the 25-cycle period, the strip's legend in glyphs
    keys Tab Tab Tab
    wait_for "4 of 25 cyc (+/-)"
    wait_for "█2+2 ▀2+1 ▄1+2 ·1+1"
    keys '?'
    wait_for "Help: Phasing diagram"
    wait_for "+ / -  show fewer / more cycles"
    keys x
    no_colour
    keys q
    wait_for "GEARPHASE_EXIT=0" 15
    echo "mono run ($1): ok"
}

# the design view without colour: the selected set is marked by a glyph, not a colour
design_run() {
    "$BIN" design --ratio 1.5 --ratio-tol 0.005 --teeth-min 17 --teeth-max 24 \
        --omega 0.6:1.0:5 --phase-points 8 --top 5 --initial-states 1 -q \
        --out "$WORK/search" >/dev/null 2>&1 || fail "the design search did not run"
    local first
    first=$(awk -F, 'NR == 2 { print $2 "/" $3 "/" $4 "/" $5 }' "$WORK/search/designs.csv")
    local old=$SESSION
    RUNS=$((RUNS + 1))
    SESSION="mono$RUNS"
    T new-session -d -s "$SESSION" -x 80 -y 24 -c "$WORK" \
        "env NO_COLOR=1 TERM=xterm-256color '$BIN' tui --preset ratio2 --design '$WORK/search'; echo GEARPHASE_EXIT=\$?; sleep 120"
    T kill-session -t "$old" 2>/dev/null || true
    wait_for ">    1 $first" 30
    wait_for "marks: c coexisting"
    no_colour
    keys '?'
    wait_for "Help: Keys (1/3)"
    keys Right Right
    wait_for "In the design view (d):"
    wait_for "open the set at its best phase in the live panes"
    keys x
    keys Enter
    wait_for "set $first (rank 1) at its best phase"
    no_colour
    keys q q
    wait_for "GEARPHASE_EXIT=0" 15
    echo "mono design run (NO_COLOR=1, 80x24): ok"
}

run "NO_COLOR=1 TERM=xterm-256color"
run "TERM=dumb"
design_run
