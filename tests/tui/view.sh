#!/bin/sh
# view.sh - the full-screen explorer, driven through tmux: `view` opens with
# its four panes, a key nudges omega and the status line follows, `?` lists
# the keys, a resize redraws, `q` returns to a working prompt with the new
# value kept, Ctrl-C in the view also returns to a sane prompt, under
# mapping operating the keys nudge speed and torque, and batch mode
# refuses `view`.  Built without ncurses, `view` must say so and the
# screen checks SKIP.  TAP output.
set -u
sock="sdview$$"
. "$(dirname "$0")/lib.sh"
check() { if "$@"; then pass "$desc"; else flunk "$desc"; fi; }
# wait_file_grep FILE PATTERN: poll until FILE exists and holds PATTERN.
wait_file_grep() {
    i=0
    while [ $i -lt $(( 50 * slack )) ]; do
        [ -f "$1" ] && grep -q -- "$2" "$1" && return 0
        sleep 0.1; i=$((i + 1))
    done
    return 1
}
# wait_row ROW PATTERN [SECONDS]: poll until screen row ROW (1-based) matches.
wait_row() {
    i=0; lim=$(( ${3:-10} * 10 * slack ))
    while [ $i -lt $lim ]; do
        screen | sed -n "$1p" | grep -Eq -- "$2" && return 0
        sleep 0.1; i=$((i + 1))
    done
    return 1
}

T -f /dev/null new-session -d -s sd -x 100 -y 30 \
    "env SPURDYN_HISTORY=$tmp/hist XDG_CONFIG_HOME=$tmp TERM=screen LC_ALL=C $SPURDYN; echo EXITED \$?; sleep 30"
desc="prompt appears"; check wait_for '^spurdyn> *$'

if have ncurses; then
    T send-keys -t sd 'view' Enter
    desc="view opens with the phase portrait pane"; check wait_for '^Phase portrait'
    desc="the Poincare map pane shows"; check wait_for 'Poincare map' 2
    desc="the force history pane shows"; check wait_for '^Force history' 2
    desc="the sweep pane shows (no sweep yet)"; check wait_for 'Sweep' 2
    desc="the status line shows the parameters, omega selected"
    check wait_for '^ Fm 0\.5 \[omega 1\.2\] xi 0\.05 +eps 0\.12 +D 1 +impacts boundary' 2
    desc="the run settles and the motion type is shown"; check wait_for 'motion: P-[0-9]+' 10

    T send-keys -t sd '+'
    desc="+ raises omega by the step and the status line follows"; check wait_for '\[omega 1\.21\]' 5
    desc="the nudged run settles again"; check wait_for 'motion: P-[0-9]+' 10
    T send-keys -t sd Tab
    desc="Tab selects the next parameter"; check wait_for '\[xi 0\.05\]' 5
    T send-keys -t sd BTab
    desc="Shift-Tab goes back to omega"; check wait_for '\[omega 1\.21\]' 5

    T send-keys -t sd '?'
    desc="? lists the keys"; check wait_for 'Keys of view' 5
    desc="the key list names the step keys"; check wait_for 'halve or double the step' 2
    T send-keys -t sd x
    desc="any key closes the key list"; check wait_gone 'Keys of view' 5

    T resize-window -t sd -x 120 -y 40
    desc="a resize redraws: the status line moves to the new bottom row"
    check wait_row 40 '^period [0-9]+ +motion:' 5
    desc="a resize redraws: the panes span the new width"
    check wait_row 3 '^.{110,}$' 5
    T resize-window -t sd -x 100 -y 30
    # The view takes this resize before q: a q read first would leave it for
    # the next view to find (ASan builds under load saw that race).
    desc="a second resize redraws: the status line is back on row 30"
    check wait_row 30 '^period [0-9]+ +motion:' 5

    T send-keys -t sd 'q'
    desc="q returns to the prompt with a summary"; check wait_for '^view: .*omega=1\.21.*: P-' 5
    desc="the prompt is back after q"; check wait_for '^spurdyn> *$' 5
    T send-keys -t sd 'show omega' Enter
    desc="the nudged omega is kept after q"; check wait_for '^\* omega +1\.21 ' 5
    # save replays what the view computed: its runs, the nudge between them.
    T resize-window -t sd -x 200 -y 30
    T send-keys -t sd 'state' Enter
    desc="state after the view"; check wait_for '^period [0-9]+, tau ' 5
    live=$(screen | grep '^period [0-9]*, tau ' | tail -n 1)
    T send-keys -t sd "save $tmp/view.sd" Enter
    desc="save after the view writes its runs and the nudge as set omega=1.21"
    check wait_file_grep "$tmp/view.sd" '^set omega=1\.21$'
    desc="... with runs before and after the nudge"
    check awk '/^run / { r++ } /^set omega=1\.21$/ { s = r > 0; r = 0 } END { exit !(s && r > 0) }' "$tmp/view.sd"
    replayed=$("$SPURDYN" -b --no-init -c "source $tmp/view.sd; state" 2>&1 | tail -n 1)
    desc="the saved view session replays to the same state"
    check test "$live" = "$replayed"
    [ "$live" = "$replayed" ] || printf '# live:     %s\n# replayed: %s\n' "$live" "$replayed"
    T resize-window -t sd -x 100 -y 30

    T send-keys -t sd 'view' Enter
    desc="view opens again"; check wait_for '^Phase portrait' 5
    T send-keys -t sd C-c
    desc="Ctrl-C in view returns to the prompt"; check wait_for '^spurdyn> *$' 5
    T send-keys -t sd 'echo still alive' Enter
    desc="after Ctrl-C the terminal is sane and a command works"
    check wait_for '^spurdyn> echo still alive$' 5
    desc="... and prints its output"; check wait_for '^still alive$' 5

    # Under mapping operating omega, Fm and eps follow: the keys nudge the
    # speed, the torque and the static TE instead, in their units.
    T send-keys -t sd 'gear load industrial; set mapping operating torque 200 Nm static_te 8 um' Enter
    T send-keys -t sd 'view' Enter
    desc="under mapping operating the knobs are torque, speed, xi, static_te, speed selected"
    check wait_for '^ torque 200 \[speed 1000\] xi 0\.05 +static_te 8 +D 1 +impacts boundary +step 100 rpm' 5
    desc="under mapping operating the panes are in engineering units (um, m/s, N, ms)"
    check wait_for "^Phase portrait x' \\[m/s\\] over x \\[um\\].*Poincare map x' \\[m/s\\] over x \\[um\\]" 5
    T send-keys -t sd '+'
    desc="+ raises the speed by 100 rpm"; check wait_for '\[speed 1100\]' 5
    T send-keys -t sd BTab '-'
    desc="the torque steps by 10 N m"; check wait_for '\[torque 190\].*step 10 Nm' 5
    T send-keys -t sd 'q'
    desc="q after nudging the operating point"; check wait_for '^view: .*omega=0\.129153' 5
    T send-keys -t sd 'show speed omega' Enter
    desc="omega follows the nudged speed: 1100/1000 of 0.1174116366"
    check wait_for '^\* omega +0\.1291528003 ' 5

    T send-keys -t sd 'quit' Enter
    desc="quit exits with status 0"; check wait_for '^EXITED 0$' 5
else
    # Built without ncurses: `view` is refused with the reason and the
    # session goes on; the checks of the screen itself cannot run.
    T send-keys -t sd 'view' Enter
    desc="without ncurses, view says why it is not available"
    check wait_for 'view is not available: this spurdyn was built without ncurses' 5
    T send-keys -t sd 'echo still alive' Enter
    desc="... and the session goes on"; check wait_for '^still alive$' 5
    T send-keys -t sd 'quit' Enter
    desc="quit exits with status 0"; check wait_for '^EXITED 0$' 5
    n=$((n + 1))
    echo "ok $n - the full-screen view: panes, keys, resize, q, Ctrl-C # SKIP built without ncurses"
fi

out=$("$SPURDYN" -b --no-init -c view 2>&1); rc=$?
desc="view in batch mode exits 1"; check test "$rc" = 1
desc="view in batch mode says why"
check sh -c 'printf "%s\n" "$1" | grep -q "view needs an interactive terminal"' sh "$out"
echo "1..$n"
exit $fail
