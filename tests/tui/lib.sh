# lib.sh - shared helpers of the tmux-driven screen tests (sourced, not run).
# Before sourcing, set sock (a private tmux socket name).  Provides T (tmux
# on that socket), tmp (a scratch directory removed at exit, with the
# server), TAP counters and pass/flunk, screen (the pane's text), and
# wait_for / wait_gone (poll the screen for a grep -E pattern), and have /
# need / skip_unless of ../features.sh for what the binary was built with.
# Skips the whole test when tmux is not installed.
TMUX_BIN=${TMUX_BIN:-tmux}
command -v "$TMUX_BIN" >/dev/null 2>&1 || { echo "1..0 # SKIP tmux not installed"; exit 0; }
. "$(dirname "$0")/../features.sh"
T() { "$TMUX_BIN" -L "$sock" "$@"; }
tmp=$(mktemp -d) || exit 99
trap 'T kill-server 2>/dev/null; rm -rf "$tmp"' EXIT
n=0; fail=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
flunk() { n=$((n + 1)); echo "not ok $n - $1"; T capture-pane -p -t sd 2>/dev/null | sed 's/^/# /'; fail=1; }
screen() { T capture-pane -p -t sd 2>/dev/null; }
# The waits below poll until the screen shows what is wanted and return at
# once when it does; their SECONDS are a bound for a screen that never
# shows it, not a speed a test asks for.  They are multiplied by slack
# (SD_TUI_SLACK, default 6), so that a slow or loaded machine, or a
# sanitizer build, waits long enough (issue 24 item 1: no check may depend
# on how fast something runs).
slack=${SD_TUI_SLACK:-6}
# wait_for PATTERN [SECONDS]: poll the screen until grep -E matches.
wait_for() {
    i=0; lim=$(( ${2:-10} * 10 * slack ))
    while [ $i -lt $lim ]; do
        screen | grep -Eq -- "$1" && return 0
        sleep 0.1; i=$((i + 1))
    done
    return 1
}
# wait_gone PATTERN [SECONDS]: poll until grep -E no longer matches.
wait_gone() {
    i=0; lim=$(( ${2:-10} * 10 * slack ))
    while [ $i -lt $lim ]; do
        screen | grep -Eq -- "$1" || return 0
        sleep 0.1; i=$((i + 1))
    done
    return 1
}
