# Shared by tests/end_to_end/e2e_tmux.sh and tests/end_to_end/e2e_tmux_mono.sh (sourced, not run): a private tmux
# server on socket $SOCK, a scratch directory, and the helpers that read the current run's
# screen. The sourcing script sets BIN and SOCK first.
WORK=$(mktemp -d)
T() { tmux -L "$SOCK" "$@"; }
cleanup() { T kill-server 2>/dev/null || true; rm -rf "$WORK"; }
trap cleanup EXIT

# the current run's session (each run gets a new one; see the script's start)
SESSION=none
RUNS=0
screen() { T capture-pane -p -t "$SESSION"; }
fail() {
    echo "FAIL ($SESSION): $*" >&2
    echo "----- screen -----" >&2
    screen >&2 || true
    exit 1
}
# poll F|E PATTERN SECONDS: poll the screen until grep -F (text) or -E (regex) finds PATTERN
poll() {
    local how=$1 pattern=$2 limit=$3 i
    for ((i = 0; i < limit * 10; i++)); do
        if screen | grep -q"$how" -- "$pattern"; then return 0; fi
        sleep 0.1
    done
    fail "did not see '$pattern' within ${limit}s"
}
# wait_for TEXT [SECONDS], wait_match REGEX [SECONDS]
wait_for() { poll F "$1" "${2:-30}"; }
wait_match() { poll E "$1" "${2:-30}"; }
keys() { T send-keys -t "$SESSION" "$@"; }
