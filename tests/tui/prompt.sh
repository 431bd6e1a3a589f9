#!/bin/sh
# prompt.sh - the interactive prompt, driven through tmux: it starts, Tab
# completes a parameter name, a declared option and an option's word, Ctrl-C
# at the prompt and during a command leaves the session alive, Ctrl-C during
# `source` stops the files, `quit` exits.  Completion and the history file
# are readline's: without it those points SKIP, the rest runs.  TAP output.
set -u
sock="sdtest$$"
. "$(dirname "$0")/lib.sh"
T -f /dev/null new-session -d -s sd -x 100 -y 30 \
    "env SPURDYN_HISTORY=$tmp/hist XDG_CONFIG_HOME=$tmp TERM=screen $SPURDYN; echo EXITED \$?; sleep 30"
if wait_for '^spurdyn> *$'; then pass "prompt appears"; else flunk "prompt appears"; fi
if screen | grep -q "Type 'help'"; then pass "banner shown"; else flunk "banner shown"; fi

T send-keys -t sd 'set omeg' Tab
if skip_unless readline "Tab completes 'omeg' to 'omega'"; then
    if wait_for '^spurdyn> set omega *$' 5; then pass "Tab completes 'omeg' to 'omega'"
    else flunk "Tab completes 'omeg' to 'omega'"; fi
fi
T send-keys -t sd 'imp' Tab Tab
T send-keys -t sd C-c
if wait_for '\^C' 5 && wait_for '^spurdyn> *$' 5; then pass "Ctrl-C at the prompt clears the line"
else flunk "Ctrl-C at the prompt clears the line"; fi

T send-keys -t sd 'show omega' Enter
if wait_for '^  omega +1\.2 ' 5; then pass "the cleared line was not executed; session alive"
else flunk "the cleared line was not executed; session alive"; fi

T send-keys -t sd 'pause 30' Enter
sleep 0.5
T send-keys -t sd C-c
if wait_for 'error: pause: interrupted' 5; then pass "Ctrl-C interrupts a running command"
else flunk "Ctrl-C interrupts a running command"; fi
T send-keys -t sd 'echo still alive' Enter
if wait_for '^still alive$' 5; then pass "session alive after interrupting a command"
else flunk "session alive after interrupting a command"; fi

# Ctrl-C during `source` stops the file (and the file that sourced it),
# not only the command running: the lines after it never run.
printf 'pause 30\necho INNER-AFTER\n' > "$tmp/inner.sd"
printf 'source %s\necho OUTER-AFTER\n' "$tmp/inner.sd" > "$tmp/outer.sd"
T send-keys -t sd "source $tmp/outer.sd" Enter
sleep 0.5
T send-keys -t sd C-c
if wait_for 'inner\.sd:1: warning: interrupted: the rest of' 5 \
   && wait_for 'outer\.sd:1: warning: interrupted: the rest of' 5
then pass "Ctrl-C during source names the files it stops"
else flunk "Ctrl-C during source names the files it stops"; fi
T send-keys -t sd 'echo back at the prompt' Enter
if wait_for '^back at the prompt$' 5 && ! screen | grep -q '^INNER-AFTER$\|^OUTER-AFTER$'
then pass "Ctrl-C during source: the rest of both files did not run"
else flunk "Ctrl-C during source: the rest of both files did not run"; fi

T send-keys -t sd 'set impacts o' Tab
if skip_unless readline "Tab completes an enumerated value"; then
    if wait_for '^spurdyn> set impacts off *$' 5; then pass "Tab completes an enumerated value"
    else flunk "Tab completes an enumerated value"; fi
fi
T send-keys -t sd C-u 'spectrum x --harm' Tab
if skip_unless readline "Tab completes a declared option"; then
    if wait_for '^spurdyn> spectrum x --harmonics *$' 5; then pass "Tab completes a declared option"
    else flunk "Tab completes a declared option"; fi
fi
T send-keys -t sd C-u 'stiffness --side b' Tab
if skip_unless readline "Tab completes an option's word"; then
    if wait_for '^spurdyn> stiffness --side back *$' 5; then pass "Tab completes an option's word"
    else flunk "Tab completes an option's word"; fi
fi
# At the prompt cd, pwd and !CMD run without --allow-shell (issue 24).
mkdir -p "$tmp/there"
T send-keys -t sd C-u "cd $tmp/there" Enter
T send-keys -t sd 'pwd' Enter
if wait_for "^$(cd "$tmp/there" && pwd -P)\$" 5; then pass "cd and pwd at the prompt"
else flunk "cd and pwd at the prompt"; fi
T send-keys -t sd '!echo from-the-shell > shell.txt; echo done-$((6 * 7))' Enter
if wait_for '^done-42$' 5 && [ -s "$tmp/there/shell.txt" ]; then
    pass "!CMD at the prompt runs the rest of the line in the shell, in the new directory"
else flunk "!CMD at the prompt runs the rest of the line in the shell, in the new directory"; fi
T send-keys -t sd C-u 'quit' Enter
if wait_for '^EXITED 0$' 5; then pass "quit exits with status 0"; else flunk "quit exits with status 0"; fi
if skip_unless readline "history file written"; then
    if grep -q 'echo still alive' "$tmp/hist" 2>/dev/null; then pass "history file written"
    else flunk "history file written"; fi
fi
echo "1..$n"
exit $fail
