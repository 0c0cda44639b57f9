#!/usr/bin/env bash
# End-to-end run of the real dashboard in a detached tmux session at 120x40: preset 2, change
# Omega, help, export, a snapshot, quit; then a second run ended by SIGTERM (exit status 143); then quits
# (q, SIGHUP: 129) while a slow Omega computes, which must take under a second; then Esc after
# an edit (never quits) and q asking before an edited gear set is lost, at 80x24. Checks what
# is on the screen and that the terminal was restored (raw mode off, alternate screen left,
# mouse off). Run 7 opens a design search's ranked sets (key d) at 120x40 and 80x24; run 8
# drives the lesson plan's keys (docs/teaching.md).
# Usage: tests/end_to_end/e2e_tmux.sh PATH/TO/gearphase   (tests/end_to_end/e2e_tmux.rs runs it)
set -euo pipefail

BIN=${1:?usage: e2e_tmux.sh PATH/TO/gearphase}
SOCK="gearphase-e2e-$$"
# shellcheck source=tests/end_to_end/e2e_tmux_common.sh
source "$(dirname "$0")/e2e_tmux_common.sh"

wait_gone() {
    local text=$1 i
    for ((i = 0; i < 100; i++)); do
        if ! screen | grep -qF -- "$text"; then return 0; fi
        sleep 0.1
    done
    fail "'$text' still on screen"
}
# after the program: its exit code and the terminal modes as the shell sees them
AFTER='echo GEARPHASE_EXIT=$?; echo MODES $(stty -a | tr " ;" "\n\n" | grep -E "^-?(icanon|echo)$" | tr "\n" " "); sleep 120'

# start [ARGS]: no arguments runs plain `gearphase` (the default dashboard, exports to the
# working directory $WORK); arguments go to `gearphase tui`; the size is $COLS x $ROWS
COLS=120
ROWS=40
start() {
    local cmd="'$BIN'"
    [ $# -gt 0 ] && cmd="'$BIN' tui $*"
    # the new session first, then the old one closed: killing the only session ends the tmux
    # server, and a new-session right after it could reach the server while it exited
    local old=$SESSION
    RUNS=$((RUNS + 1))
    SESSION="e2e$RUNS"
    T new-session -d -s "$SESSION" -x $COLS -y $ROWS -c "$WORK" "cd '$WORK' && TERM=xterm-256color $cmd; $AFTER"
    [ "$old" = none ] || T kill-session -t "$old" 2>/dev/null || true
    wait_for "${START_TEXT:-Parameters}" 30
}

check_restored() {
    wait_for "GEARPHASE_EXIT=$1" 15
    # the modes line is echoed after the exit code: wait for it too (checking at once raced it)
    wait_for "MODES " 15
    screen | grep -qE "MODES .*(^| )icanon( |$)" || screen | grep -q "MODES icanon" ||
        fail "raw mode still on (icanon off)"
    screen | grep -q "MODES.* echo" || fail "echo still off"
    [ "$(T display -p -t "$SESSION" '#{alternate_on}')" = 0 ] || fail "alternate screen not left"
    [ "$(T display -p -t "$SESSION" '#{mouse_any_flag}')" = 0 ] || fail "mouse capture not released"
    [ "$(T display -p -t "$SESSION" '#{cursor_flag}')" = 1 ] || fail "cursor still hidden"
    screen | grep -qF "Parameters" && fail "dashboard text left on the normal screen"
    return 0
}

# ---- run 1: keys
start
wait_for "Theory"
wait_for "g/z2 = 0.5000"
wait_for "12  not coprime"
wait_for "I 1.511  II 1.511"
for pane in "Time response" "Phasing diagram" "Spectrum" "RMS vs phase" "Map RMS"; do
    wait_for "$pane"
done
[ "$(T display -p -t "$SESSION" '#{alternate_on}')" = 1 ] || fail "not on the alternate screen"

keys 2
wait_for "12/25/13/24"
wait_for "g/z2 = 0.0400"
wait_for "1  coprime"
wait_for "preset ratio2 loaded"

# select Omega (6th row) and step it, then type a value
keys Down Down Down Down Down
keys Right
wait_for "Omega           0.810"
wait_for "RMS vs phase at Omega 0.810"
keys Enter 1 . 1 Enter
wait_for "Omega           1.100"
wait_for "RMS vs phase at Omega 1.100"
# an invalid value is refused in place
keys Enter 0 Enter
wait_for "refused: invalid omega = 0"
keys Escape
wait_for "Omega           1.100"

keys '?'
wait_for "Help: Keys (1/3)"
wait_for "select a parameter"
keys x
wait_gone "Help: Keys"

# the library's steady state on the status bar (settling... until it is known, then its
# verdict and the RMS in m/s), the phase sweep (optimal phases or no effect)
wait_match "^ live · (period-|NOT ).* m/s\)" 60
# (the RMS pane's title gives the points of the finished sweep)
wait_for "48 points" 120
screen | grep -qE "optimal u1'|u1': phase has no effect" || fail "no optimal-phase verdict"
keys e
wait_for "exporting to CSV"
wait_for "exported"
# named after the gear set and the time (docs/dashboard.md), parameters in # lines first
for k in series spectrum rms-vs-phase; do
    ls "$WORK"/gearphase-ratio2-12-25-13-24-*-"$k".csv >/dev/null 2>&1 || fail "export did not write the $k CSV"
done
grep -v '^#' "$WORK"/gearphase-ratio2-*-rms-vs-phase.csv | head -1 | grep -q "^phase,rms_u1_dot,rms_u3_dot" || fail "bad RMS CSV header"
# the snapshot key with the RMS curve focused: the screen as SVG, the curve as PNG
keys Tab Tab Tab Tab Tab
keys c
wait_match "snapshot ratio2-[0-9T]*Z\.svg, ratio2-[0-9T]*Z\.png in " 60
ls "$WORK"/ratio2-*Z.svg >/dev/null 2>&1 || fail "snapshot did not write the SVG"
ls "$WORK"/ratio2-*Z.png >/dev/null 2>&1 || fail "snapshot did not write the PNG"
grep -q "Parameters" "$WORK"/ratio2-*Z.svg || fail "the SVG does not hold the screen's text"
head -c 8 "$WORK"/ratio2-*Z.png | od -An -c | grep -q "P   N   G" || fail "the PNG is not a PNG"

screen > "$WORK/screen.txt"
keys q
check_restored 0
echo "run 1 (keys, help, export, quit): ok"

# ---- run 2: SIGTERM restores the terminal too
start --preset ratio3 --omega 0.9
wait_for "11/24/12/23"
shell_pid=$(T display -p -t "$SESSION" '#{pane_pid}')
app_pid=$(pgrep -P "$shell_pid" -x gearphase || true)
[ -n "$app_pid" ] || fail "cannot find the gearphase process"
kill -TERM "$app_pid"
check_restored 143
echo "run 2 (SIGTERM): ok"

# quit_within_a_second: press q and wait for the shell's exit line, at most 1 s
quit_within_a_second() {
    local t0 t1 i
    t0=$(date +%s%N)
    keys q
    for ((i = 0; i < 40; i++)); do
        if screen | grep -qF "GEARPHASE_EXIT="; then break; fi
        sleep 0.025
    done
    t1=$(date +%s%N)
    screen | grep -qF "GEARPHASE_EXIT=" || fail "q did not quit within 1 s"
    echo "quit took $(((t1 - t0) / 1000000)) ms"
}

# type_omega VALUE: select Omega (the 6th row of a freshly started dashboard) and type VALUE
type_omega() {
    keys Down Down Down Down Down
    keys Enter
    keys -l "$1"
    keys Enter
}

# ---- run 3: a slow Omega (about 10 s per chunk of 4 mesh cycles, half an hour per steady
# state): setting Omega back recovers, and q quits within a second while a chunk computes.
# (An Omega refused in place is as good: nothing then computes.)
start
type_omega 0.000001
sleep 1.5
if screen | grep -qF "refused"; then
    echo "run 3 (slow Omega refused in place): ok"
else
    keys Enter
    keys -l 0.8
    keys Enter
    wait_for "Omega           0.800"
    wait_for " · RMS " 60
    keys Enter
    keys -l 0.000001
    keys Enter
    sleep 1.5
    quit_within_a_second
    check_restored 0
    echo "run 3 (slow Omega, back and again, q): ok"
fi

# ---- run 4: an extreme Omega: q within a second; refused before drawing is as good
RUNS=$((RUNS + 1))
old=$SESSION
SESSION="e2e$RUNS"
T new-session -d -s "$SESSION" -x 120 -y 40 -c "$WORK" "cd '$WORK' && TERM=xterm-256color '$BIN' tui --omega 1e-7; $AFTER"
T kill-session -t "$old" 2>/dev/null || true
for ((i = 0; i < 300; i++)); do
    if screen | grep -qF -e "Parameters" -e "GEARPHASE_EXIT="; then break; fi
    sleep 0.1
done
if screen | grep -qF "GEARPHASE_EXIT="; then
    screen | grep -q "error:.*omega" || fail "Omega 1e-7 ended without a message"
    echo "run 4 (Omega 1e-7): refused before drawing: ok"
else
    sleep 2
    quit_within_a_second
    check_restored 0
    echo "run 4 (Omega 1e-7, q): ok"
fi

# ---- run 5: SIGHUP while a slow Omega computes restores the terminal within a second
start
type_omega 0.000001
sleep 2
shell_pid=$(T display -p -t "$SESSION" '#{pane_pid}')
app_pid=$(pgrep -P "$shell_pid" -x gearphase || true)
[ -n "$app_pid" ] || fail "cannot find the gearphase process"
kill -HUP "$app_pid"
for ((i = 0; i < 40; i++)); do
    if screen | grep -qF "GEARPHASE_EXIT="; then break; fi
    sleep 0.025
done
screen | grep -qF "GEARPHASE_EXIT=" || fail "SIGHUP did not end the dashboard within 1 s"
check_restored 129
echo "run 5 (SIGHUP at a slow Omega): ok"

# ---- run 6 (80x24): Esc after an accepted edit never quits; q asks before an edited gear set
# is lost (Esc keeps running), q again quits
COLS=80
ROWS=24
start
wait_for "Parameters"
keys Enter 1 3 Enter
wait_for "z1                 13"
keys Escape Escape Escape
sleep 0.5
screen | grep -qF "GEARPHASE_EXIT=" && fail "Esc quit the dashboard"
keys q
wait_for "quit? gear set 13/24/12/24 was edited"
keys Escape
wait_gone "quit? gear set"
screen | grep -qF "GEARPHASE_EXIT=" && fail "Esc at the question quit"
keys q
wait_for "quit? gear set"
keys q
check_restored 0
echo "run 6 (80x24: Esc never quits, q asks, q quits): ok"

# ---- run 7 (120x40, then 80x24): the design view of a search's outputs: the ranked sets
# listed as designs.csv has them, Enter opens the second at its best phase in the live panes,
# d and Esc go back and forth
"$BIN" design --ratio 1.5 --ratio-tol 0.005 --teeth-min 17 --teeth-max 24 --omega 0.6:1.0:5 \
    --phase-points 8 --top 5 --initial-states 1 -q --out "$WORK/search" >/dev/null 2>&1 ||
    fail "the design search did not run"
# rank,z1,z2,z3,z4,...,best_phase_cycles (column 17) of the first two ranked rows
first=$(awk -F, 'NR == 2 { print $2 "/" $3 "/" $4 "/" $5 }' "$WORK/search/designs.csv")
second=$(awk -F, 'NR == 3 { print $2 "/" $3 "/" $4 "/" $5 }' "$WORK/search/designs.csv")
phi2=$(awk -F, 'NR == 3 { printf "%.4f", $17 }' "$WORK/search/designs.csv")
for size in 120x40 80x24; do
    COLS=${size%x*}
    ROWS=${size#*x}
    START_TEXT="Design: " start --design "$WORK/search"
    wait_for "Design: $WORK/search (1/13)"
    wait_for ">    1 $first"
    wait_for "     2 $second"
    wait_for "Enter opens at best phase"
    keys j
    wait_for ">    2 $second"
    wait_for "Design: $WORK/search (2/13)"
    keys Enter
    wait_for "set $second (rank 2) at its best phase"
    wait_match "phase phi +$phi2 cyc" 30
    wait_gone "Design: "
    screen | grep -qF "Parameters" || fail "the live panes are not back"
    keys d
    wait_for "Design: $WORK/search (2/13)"
    keys Escape
    wait_gone "Design: "
    keys q
    wait_for "quit? gear set $second was edited"
    keys q
    check_restored 0
done
echo "run 7 (design view at 120x40 and 80x24: list, open at best phase, back): ok"

# ---- run 8 (120x40, then 80x24): the lesson plan's keys (docs/teaching.md): the gears (g)
# follow phi, the harmonics (f) list the meeting harmonics, the linear model (n) is said on the
# status bar and n again goes back
for size in 120x40 80x24; do
    COLS=${size%x*}
    ROWS=${size#*x}
    start --preset ratio1
    keys g
    wait_for "gear 3 turned 0.000° = 0.0000 teeth"
    keys Down Down Down Down
    wait_for "phase phi"
    keys Enter 0 . 2 5 Enter
    wait_for "gear 3 turned 7.500° = 0.2500 teeth"
    wait_for "against gear 2 · same every 15.000°"
    keys f
    wait_for "meet at order 1: I h1 - II h2"
    wait_for "shaft RMS"
    keys n
    wait_for "LINEAR"
    keys n
    wait_for "backlash model (the paper's)"
    wait_gone "LINEAR"
    keys q
    check_restored 0
done
echo "run 8 (lesson keys at 120x40 and 80x24: g, phi, f, n): ok"

echo "----- screen at quit (run 1) -----"
cat "$WORK/screen.txt"
