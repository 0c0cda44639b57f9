#!/usr/bin/env bash
# The real dashboard on a three-stage reducer and a single pair (issue 26), in detached tmux
# sessions at 80x24 and 120x40, in colour and with NO_COLOR=1: the stages row and the rows per
# stage and shaft, every stage's wave and strip row in the phasing diagram, the phase map in the
# RMS pane's place (or the library's refusal while the engines do not simulate three stages),
# no phase parts for the single pair, colour codes only in colour, and q quits with status 0.
# Usage: tests/end_to_end/e2e_tmux_nstage.sh PATH/TO/gearphase [SCREENS_DIR]
# (tests/end_to_end/e2e_tmux.rs runs it; with SCREENS_DIR every checked screen is saved there)
set -euo pipefail

BIN=${1:?usage: e2e_tmux_nstage.sh PATH/TO/gearphase [SCREENS_DIR]}
SCREENS=${2:-}
SOCK="gearphase-e2e-nstage-$$"
# shellcheck source=tests/end_to_end/e2e_tmux_common.sh
source "$(dirname "$0")/e2e_tmux_common.sh"

# start PRESET W H ENV: the dashboard on PRESET at W x H under the environment ENV
start() {
    local old=$SESSION
    RUNS=$((RUNS + 1))
    SESSION="nstage$RUNS"
    T new-session -d -s "$SESSION" -x "$2" -y "$3" -c "$WORK" \
        "env $4 '$BIN' tui --preset $1; echo GEARPHASE_EXIT=\$?; sleep 120"
    [ "$old" = none ] || T kill-session -t "$old" 2>/dev/null || true
    wait_for "Parameters" 30
}

# the SGR colour parameters (30-38, 40-48, 90-97, 100-107) on screen, space-separated
colours() {
    T capture-pane -e -p -t "$SESSION" | grep -oP '\e\[[0-9;]*m' | tr -d '\033[m' |
        tr ';' '\n' | grep -E '^(3[0-8]|4[0-8]|9[0-7]|10[0-7])$' | sort -u | tr '\n' ' ' || true
}
check_colour() {
    local c
    c=$(colours)
    case $1 in
    NO_COLOR=1*) [ -z "$c" ] || fail "colour codes under NO_COLOR: $c" ;;
    *) [ -n "$c" ] || fail "no colour codes in colour" ;;
    esac
}
save() { [ -z "$SCREENS" ] || screen >"$SCREENS/$1.txt"; }

# reducer3 W H ENV
reducer3() {
    start reducer3 "$1" "$2" "$3"
    local tag="reducer3-$1x$2-${3%%=*}"
    wait_match "stages +3"
    wait_for "z6"
    wait_match "phase phi2 +0.0000 cyc"
    # the panes are filled in (or refused) by the workers: wait for the status bar's verdict
    wait_match "(not yet simulated|steady state failed|period-|NOT )" 60
    if [ "$1" -ge 110 ]; then
        wait_for "III"
        wait_for "k3"
        wait_for "Phase map"
        wait_match "(not yet simulated|optima)" 120
    else
        # compact: the phasing diagram's tab, then the phase map's
        keys Tab Tab Tab
        wait_for "k3"
        wait_for "III"
        save "$tag-phasing"
        keys Tab Tab
        wait_match "Phase map"
        wait_match "(not yet simulated|optima)" 120
    fi
    check_colour "$3"
    save "$tag"
    keys q
    wait_for "GEARPHASE_EXIT=0" 15
    echo "reducer3 run ($1x$2, $3): ok"
}

# single W H ENV
single() {
    start single "$1" "$2" "$3"
    local tag="single-$1x$2-${3%%=*}"
    wait_match "stages +1"
    wait_for "z2"
    if screen | grep -q "phase phi"; then fail "a phase row for a single pair"; fi
    if [ "$1" -ge 110 ]; then
        wait_for "a single pair: no phase"
        wait_for "No phase"
    else
        keys Tab Tab Tab
        wait_for "a single pair: no phase"
        save "$tag-phasing"
    fi
    wait_match "(not yet simulated|steady state failed|period-|NOT )" 60
    if screen | grep -q "phase phi"; then fail "a phase row for a single pair"; fi
    check_colour "$3"
    save "$tag"
    keys q
    wait_for "GEARPHASE_EXIT=0" 15
    echo "single run ($1x$2, $3): ok"
}

for size in "80 24" "120 40"; do
    for env in "TERM=xterm-256color" "NO_COLOR=1 TERM=xterm-256color"; do
        # shellcheck disable=SC2086
        reducer3 $size "$env"
        # shellcheck disable=SC2086
        single $size "$env"
    done
done
