#!/bin/sh
# resize.sh - the terminal follows the user, driven through tmux: after the
# window is resized at the prompt, `phase` fits the new width (wider, then
# narrower) and `view` opens at the new size; Tab completes the names of
# what `export` and `plot` take; a long `run` shows its progress line on
# stderr, the exponent stage included, and clears it.  Completion is
# readline's and the view is curses': without them those points SKIP.
# TAP output.
set -u
sock="sdsize$$"
. "$(dirname "$0")/lib.sh"
check() { if "$@"; then pass "$desc"; else flunk "$desc"; fi; }
# wait_row ROW PATTERN [SECONDS]: poll until screen row ROW (1-based) matches.
wait_row() {
    i=0; lim=$(( ${3:-10} * 10 * slack ))
    while [ $i -lt $lim ]; do
        screen | sed -n "$1p" | grep -Eq -- "$2" && return 0
        sleep 0.1; i=$((i + 1))
    done
    return 1
}
screen_has() { screen | grep -Eq -- "$1"; }
screen_lacks() { ! screen | grep -Eq -- "$1"; }
# The listing of export <Tab><Tab>: the last names, and no file (the
# scratch directory's files are not offered).
all_listed() { screen_has 'meshforce-peaks' && screen_has 'transitions' && screen_lacks 'afile'; }
# The width of the last plot frame on the screen (LC_ALL=C: one byte a cell).
frame_width() { screen | grep -E '^ *\+-{20,}' | tail -n 1 | awk '{ print length }'; }
# wait_frame WIDTH: poll until the last frame is WIDTH columns wide.
wait_frame() {
    i=0
    while [ $i -lt $(( 50 * slack )) ]; do
        [ "$(frame_width)" = "$1" ] && return 0
        sleep 0.1; i=$((i + 1))
    done
    return 1
}

: > "$tmp/afile.txt"    # a file in the session's directory, never an export name
T -f /dev/null new-session -d -s sd -x 100 -y 30 -c "$tmp" \
    "env SPURDYN_HISTORY=$tmp/hist XDG_CONFIG_HOME=$tmp TERM=screen LC_ALL=C SPURDYN_PROGRESS_DELAY=0 $SPURDYN; echo EXITED \$?; sleep 30"
desc="prompt appears"; check wait_for '^spurdyn> *$'
T send-keys -t sd 'run' Enter
desc="run finishes"; check wait_for '^run: 700 periods' 20
T send-keys -t sd 'phase' Enter
desc="phase at 100 columns spans them"; check wait_frame 100

# Resized at the prompt: the plot takes the terminal's new width, not the
# COLUMNS of the start (readline exported one before this change).
T resize-window -t sd -x 140 -y 40
sleep 0.3
T send-keys -t sd 'phase' Enter
desc="after a resize to 140 columns phase spans 140"; check wait_frame 140
T resize-window -t sd -x 72 -y 30
sleep 0.3
T send-keys -t sd 'phase' Enter
desc="after a resize to 72 columns phase fits in 72"; check wait_frame 72
desc="... and no line of the screen is wider"
check test "$(screen | awk '{ if (length > m) m = length } END { print m + 0 }')" -le 72

if have ncurses; then
    T resize-window -t sd -x 120 -y 40
    sleep 0.3
    T send-keys -t sd 'view' Enter
    desc="view after a resize at the prompt opens at the new height (status on row 40)"
    check wait_row 40 '^period [0-9]+ +motion:' 10
    desc="... and the new width (the panes span 120 columns)"
    check wait_row 3 '^.{110,}$' 5
    T send-keys -t sd 'q'
    desc="q returns to the prompt"; check wait_for '^spurdyn> *$' 5
    T resize-window -t sd -x 90 -y 26
    sleep 0.3
    T send-keys -t sd 'view' Enter
    desc="view again after another resize: status on the new last row 26"
    check wait_row 26 '^period [0-9]+ +motion:' 10
    desc="... and no row wider than 90"
    check test "$(screen | awk '{ if (length > m) m = length } END { print m + 0 }')" -le 90
    T send-keys -t sd 'q'
    wait_for '^spurdyn> *$' 5
else
    n=$((n + 1))
    echo "ok $n - view follows a resize at the prompt # SKIP built without ncurses"
fi
T resize-window -t sd -x 120 -y 30

T send-keys -t sd C-u 'export ' Tab Tab
if skip_unless readline "export <Tab><Tab> lists the results"; then
    desc="export <Tab><Tab> lists the results"
    check wait_for '^basins +[a-z]' 5   # the listing's first row, whatever its columns
    desc="... every one, to transitions, not files"
    check all_listed
fi
T send-keys -t sd C-u 'export meshf' Tab
if skip_unless readline "export meshf<Tab> completes to meshforce"; then
    desc="export meshf<Tab> completes to meshforce"
    check wait_for '^spurdyn> export meshforce *$' 5
fi
T send-keys -t sd Tab Tab
if skip_unless readline "... and Tab Tab lists the three meshforce results"; then
    desc="... and Tab Tab lists the three meshforce results"
    check wait_for '^meshforce +meshforce-events +meshforce-peaks *$' 5
fi
T send-keys -t sd C-u 'plot pha' Tab
if skip_unless readline "plot pha<Tab> completes to phase"; then
    desc="plot pha<Tab> completes to phase"; check wait_for '^spurdyn> plot phase *$' 5
fi
T send-keys -t sd C-u 'export phaze p.csv' Enter
desc="an unknown export name: the nearest and the results"
check wait_for "error: export: no 'phaze' result; did you mean 'phase'. .choose basins, bifurcation, branch, episode, events" 5

# A long run at the prompt: its progress line on stderr, first the periods,
# then the exponent its motion type needs (chaotic: keep 25000 periods for
# the exponent, about a second).  The pane's output is logged, since each
# line overwrites the last.
T pipe-pane -t sd -o "cat >> $tmp/pane.log"
T send-keys -t sd C-u 'set Fm 0.005 omega 1.2 xi 0.3 eps 0.12 backside literal keep 25000; run 50000 --from-rest' Enter
desc="the long run ends: chaos"; check wait_for '^run: 50000 periods \(now 50000.*: chaos' 120
T pipe-pane -t sd
desc="its progress line counts the periods"
check grep -Eq 'run: [0-9]+/50000 periods, [0-9.]+ periods/s' "$tmp/pane.log"
desc="... then the exponent's periods"
check grep -Eq 'run, exponent: [0-9]+/25000 periods, [0-9.]+ periods/s' "$tmp/pane.log"
desc="the line is cleared when the run ends"
check screen_lacks 'periods/s'

# A long sweep says up front about how long it will take (timed on a few
# periods here: the test reads the form, never the figure), and Ctrl-C
# stops it; 40001 points of 400 periods are minutes on any machine.
T send-keys -t sd C-u 'set keep 100 transient 300; sweep omega 0.5 2.5 40001' Enter
desc="a long sweep: an up-front time estimate"
check wait_for 'sweep: 40001 points of 400 periods: about [0-9.]+ (s|min|h) on [0-9]+ threads? \(timed on 32 periods' 30
T send-keys -t sd C-c
desc="... and Ctrl-C stops the sweep it announced"; check wait_for 'sweep: interrupted: kept' 30

T send-keys -t sd 'quit' Enter
desc="quit exits with status 0"; check wait_for '^EXITED 0$' 5

# Batch mode shows no progress line, on a terminal too.  (A short run
# with standard error a pipe, as once here, shows none in any mode.)  The
# same run of about 2 s at a prompt is the control; both on a pty of
# script(1), the delay 0 as above.
if command -v script > /dev/null 2>&1; then
    for b in "" -b; do
        printf 'run 200000\nquit\n' | env SPURDYN_HISTORY=$tmp/hist XDG_CONFIG_HOME=$tmp \
            SPURDYN_PROGRESS_DELAY=0 script -qec "$SPURDYN $b --no-init" /dev/null \
            > "$tmp/pty$b.txt" 2>&1
    done
    desc="control: at a prompt on a terminal the run shows its progress line"
    check grep -q 'run: [0-9]*/200000 periods, .*periods/s' "$tmp/pty.txt"
    desc="no progress line in batch mode, on a terminal too"
    check sh -c 'grep -q "^run: 200000 periods" "$1" && ! grep -q "periods/s" "$1"' sh "$tmp/pty-b.txt"
else
    desc="no progress line in batch mode # SKIP no script(1)"; pass "$desc"
fi
echo "1..$n"
exit $fail
