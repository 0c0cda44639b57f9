# Shared by tests/e2e_tmux.sh and tests/e2e_tmux_mono.sh (sourced, not run): a private tmux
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
# wait_for TEXT [SECONDS]: poll the screen until TEXT appears
wait_for() {
    local text=$1 limit=${2:-30} i
    for ((i = 0; i < limit * 10; i++)); do
        if screen | grep -qF -- "$text"; then return 0; fi
        sleep 0.1
    done
    fail "did not see '$text' within ${limit}s"
}
# wait_match REGEX [SECONDS]: poll the screen until a line matches the extended REGEX
wait_match() {
    local re=$1 limit=${2:-30} i
    for ((i = 0; i < limit * 10; i++)); do
        if screen | grep -qE -- "$re"; then return 0; fi
        sleep 0.1
    done
    fail "did not see /$re/ within ${limit}s"
}
keys() { T send-keys -t "$SESSION" "$@"; }
