#!/bin/sh
# cli-options.sh - the program's GNU contract: --help, --version, -c, -e, -x,
# script operands, exit codes 0/1/2.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
n=0; fail=0
t() {  # t DESCRIPTION EXPECTED_RC COMMAND...
    desc=$1; want=$2; shift 2
    "$@" > "$tmp/out" 2> "$tmp/err" < /dev/null
    rc=$?
    n=$((n + 1))
    if [ "$rc" = "$want" ]; then echo "ok $n - $desc (exit $rc)"
    else echo "not ok $n - $desc: exit $rc, expected $want"; sed 's/^/# /' "$tmp/err"; fail=1; fi
}
has() {  # has DESCRIPTION FILE PATTERN
    n=$((n + 1))
    if grep -q -e "$3" "$tmp/$2"; then echo "ok $n - $1"
    else echo "not ok $n - $1: no '$3' in $2"; sed 's/^/# /' "$tmp/$2" | head -n 10; fail=1; fi
}
empty() {
    n=$((n + 1))
    if [ ! -s "$tmp/$2" ]; then echo "ok $n - $1"
    else echo "not ok $n - $1"; sed 's/^/# /' "$tmp/$2" | head -n 10; fail=1; fi
}

t "--help" 0 "$S" --help
has "--help shows usage on stdout" out "^Usage: spurdyn"
empty "--help writes nothing on stderr" err
t "--version" 0 "$S" --version
has "--version names the program" out "^spurdyn [0-9]"
t "unknown option" 2 "$S" --frobnicate
has "bad usage points to --help" err "Try 'spurdyn --help'"
t "bad --jobs" 2 "$S" -j 0 -c echo
t "bad --shard" 2 "$S" --shard 3/2 -c echo
t "--shard with trailing text" 2 "$S" --shard 1/2x -c echo
t "--shard past int" 2 "$S" --shard 1/99999999999 -c echo
t "-c runs and exits 0" 0 "$S" -c "echo hello; echo world"
has "-c output" out "^world$"
t "-c failing command exits 1" 1 "$S" -c "set z1 -3"
has "-c error names the range" err "z1 must be an integer >= 12 (teeth), got -3"
t "several -c" 0 "$S" -c "set omega 1.4" -c "show omega"
has "second -c sees the first" out "1.4"
t "without -e the rest still runs" 1 "$S" -c "set z1 -3; echo after"
has "command after the error ran" out "^after$"
t "-e stops at the first failure" 1 "$S" -e -c "set z1 -3; echo after"
empty "-e: nothing after the error" out
t "-x echoes commands" 0 "$S" -x -c "set Fm 0.3; show Fm"
has "-x echo line" out "^set Fm 0.3$"
printf 'echo from script\nset xi 20\necho after error\n' > "$tmp/s.sd"
t "script operand with an error exits 1" 1 "$S" -b "$tmp/s.sd"
has "script error is FILE:LINE" err "s.sd:2: error: xi must be a number <= 10, got 20"
has "script continues after an error" out "^after error$"
t "-e on a script" 1 "$S" -b -e "$tmp/s.sd"
n=$((n + 1))
if grep -q "after error" "$tmp/out"; then echo "not ok $n - -e stopped the script"; fail=1
else echo "ok $n - -e stopped the script"; fi
t "missing script" 1 "$S" -b "$tmp/nonexistent.sd"
has "missing script is reported" err "cannot open"
printf 'echo piped\nquit 3\necho never\n' > "$tmp/p.sd"
n=$((n + 1))
"$S" -b < "$tmp/p.sd" > "$tmp/out" 2>&1; rc=$?
if [ "$rc" = 3 ] && grep -q piped "$tmp/out" && ! grep -q never "$tmp/out"; then
    echo "ok $n - stdin commands, quit STATUS"
else echo "not ok $n - stdin commands, quit STATUS (rc $rc)"; fail=1; fi
# After a failure `quit` alone exits 1, `quit STATUS` with STATUS, 0 too
# (it once gave 1 for 0 only).
t "a failure, then quit: exit 1" 1 "$S" -b --no-init -c "set nosuch 1; quit"
t "a failure, then quit 0: exit 0" 0 "$S" -b --no-init -c "set nosuch 1; quit 0"
t "a failure, then quit 4: exit 4" 4 "$S" -b --no-init -c "set nosuch 1; quit 4"
mkdir "$tmp/gone"
t "quit 0, then the output file fails at the end: exit 1" 1 "$S" -b --no-init --allow-shell \
    -c "output $tmp/gone/o.txt; echo x; system rm -r $tmp/gone; quit 0"
printf 'set omega 1.7\n' > "$tmp/init"
t "--init runs a start-up file" 0 "$S" --init "$tmp/init" -c "show omega"
has "init file applied before -c" out "1.7"
mkdir -p "$tmp/xdg/spurdyn" && cp "$tmp/init" "$tmp/xdg/spurdyn/init"
t "XDG init file" 0 env XDG_CONFIG_HOME="$tmp/xdg" "$S" -c "show omega"
has "XDG init applied" out "1.7"
t "--no-init skips it" 0 env XDG_CONFIG_HOME="$tmp/xdg" "$S" --no-init -c "show omega"
has "--no-init keeps the default" out " 1.2 "
t "unknown command" 1 "$S" -c "geomtry"
has "unknown command suggests" err "did you mean 'geometry'"
t "ambiguous command" 1 "$S" -c "s"
has "ambiguous command lists candidates" err "ambiguous command 's', could be: .*set, show"
t "ambiguous parameter" 1 "$S" -c "set imp off"
has "ambiguous parameter lists candidates" err "could be: impacts, impact_damping, impact_k"
t "write error on stdout is exit 1" 1 sh -c "'$S' -c help > /dev/full"
# The motion of a short run is judged over the periods it has: with keep
# 10^6 an unresolved `run 2000` computed an exponent over 10^6 periods
# (98 s).  Now well under a second; 60 s leaves room for sanitizers.  The
# default mem_limit refuses keep 10^6 before it starts (tests/readers.sh), so
# it is raised here: the buffers are reserved, only what 2000 periods write
# is touched.
# Under a sanitizer the leak checker scans the 15 GB reserved at exit, which
# alone outlasts the bound: there keep 10^5 runs the same code path.
if ldd "$S" 2>/dev/null | grep -q 'libasan'; then bigkeep=100000; else bigkeep=1000000; fi
t "a short run with a huge keep ends at once" 0 timeout 60 "$S" -c "set mem_limit 1048576 keep $bigkeep; run 2000"
has "... and summarises its motion" out "^run: 2000 periods"
# The bare form of a command with forms (`sweep` alone) is listed as the
# name alone: its usage text was once left unwritten and printed as garbage.
t "help sweep" 0 "$S" -b -c "help sweep"
has "help sweep: the bare form is the name alone" out "^    sweep$"
# -c and SCRIPT run in the order given, as gnuplot runs -e and files
# (issue 24); -c before the file stays first (tests/reproduce.sh).
printf 'echo script\n' > "$tmp/o.sd"
t "-c, SCRIPT, -c" 0 "$S" -b --no-init -c "echo first" "$tmp/o.sd" -c "echo last"
n=$((n + 1))
if [ "$(tr '\n' ' ' < "$tmp/out")" = "first script last " ]; then
    echo "ok $n - ... run in the order given"
else echo "not ok $n - ... run in the order given: $(tr '\n' ' ' < "$tmp/out")"; fail=1; fi
t "SCRIPT before -c" 0 "$S" -b --no-init "$tmp/o.sd" -c "echo after"
n=$((n + 1))
if [ "$(tr '\n' ' ' < "$tmp/out")" = "script after " ]; then echo "ok $n - ... the script first"
else echo "not ok $n - ... the script first: $(tr '\n' ' ' < "$tmp/out")"; fail=1; fi
t "an error in the second -c" 1 "$S" -b --no-init -c "echo a" "$tmp/o.sd" -c "set z1 -3"
has "... is -c:2" err "^-c:2: error: z1 must be"
# getopt's messages name the program, not the path that ran it.
t "a misspelt long option" 2 "$S" --no-int
has "... names spurdyn and the nearest option" err "^spurdyn: unknown option '--no-int'; did you mean '--no-init'?"
t "a command's option given to the program" 2 "$S" --trasient
has "... names the options there are" err "^spurdyn: unknown option '--trasient' (options: -b, -c"
t "a short option without its value" 2 "$S" -j
has "... names the option" err "^spurdyn: option '-j' needs a value"
t "an unknown short option" 2 "$S" -bZ
has "... names it alone" err "^spurdyn: unknown option '-Z' (options:"
t "a value for a flag" 2 "$S" --no-init=yes
has "... is named" err "^spurdyn: option '--no-init' takes no value"
t "merge: an unknown option" 2 "$S" merge -Z
# In the main program's words (it was getopt's "invalid option -- 'Z'").
has "... names spurdyn merge and the option" err "^spurdyn merge: unknown option '-Z' (options: -o FILE"
t "merge: -o without its file" 2 "$S" merge -o
has "... says it needs a value" err "^spurdyn merge: option '-o' needs a value"
# Shell escapes and cd: at the prompt only, unless --allow-shell.
t "!CMD in a -c" 1 "$S" -b --no-init -c "!echo no"
has "... is refused, naming --allow-shell" err "system: refused outside the interactive prompt (start spurdyn with --allow-shell"
empty "... and runs nothing" out
t "system CMD in a script" 1 sh -c "echo 'system echo no' | '$S' -b --no-init"
has "... is refused" err "^<stdin>:1: error: system: refused"
t "cd in a script" 1 "$S" -b --no-init -c "cd /"
has "... is refused" err "cd: refused outside the interactive prompt"
t "--allow-shell: !CMD, cd and pwd" 0 "$S" -b --no-init --allow-shell -c "cd $tmp; pwd; system echo sys; !echo shell"
n=$((n + 1))
if [ "$(tr '\n' ' ' < "$tmp/out")" = "$(cd "$tmp" && pwd -P) sys shell " ]; then
    echo "ok $n - ... run in turn"
else echo "not ok $n - ... run in turn: $(tr '\n' ' ' < "$tmp/out")"; fail=1; fi
t "a failing shell command" 1 "$S" -b --no-init --allow-shell -c "!exit 3"
has "... is an error with its status" err "system: 'exit 3' exited with status 3"
t "pwd in batch" 0 "$S" -b --no-init -c pwd
t "-x echoes a shell command too" 0 "$S" -b --no-init -x --allow-shell -c "echo a; !echo b"
n=$((n + 1))
if [ "$(tr '\n' ' ' < "$tmp/out")" = "echo a a !echo b b " ]; then echo "ok $n - ... before its output"
else echo "not ok $n - ... before its output: $(tr '\n' ' ' < "$tmp/out")"; fail=1; fi
# timer: each command's time on stderr, never in the output.
t "timer on" 0 "$S" -b --no-init -c "timer on; geometry > $tmp/g.txt; echo x; timer off; echo y"
has "... times each command on stderr" err "^time: real [0-9.]* s, cpu [0-9.]* s$"
n=$((n + 1))
if [ "$(grep -c '^time:' "$tmp/err")" = 2 ] && [ "$(tr '\n' ' ' < "$tmp/out")" = "x y " ]; then
    echo "ok $n - ... the two commands between on and off, the output untouched"
else echo "not ok $n - timer lines: $(grep -c '^time:' "$tmp/err")"; fail=1; fi
# output FILE: complete (renamed into place) at `output` or at the end.
t "output FILE to the end of the session" 0 "$S" -b --no-init -c "output $tmp/o.txt; echo kept"
has "... the file is complete at exit" o.txt "^kept$"
echo old > "$tmp/keep.txt"
t "a failing command with > FILE" 1 "$S" -b --no-init -c "run 0 > $tmp/keep.txt"
has "... keeps the old file" keep.txt "^old$"
n=$((n + 1))
# Temporaries are FILE.sd~XXXXXX (once FILE.tmp.PID): both names.
if ls -a "$tmp" | grep -q -e '\.sd~' -e '\.tmp\.'; then echo "not ok $n - ... and leaves no temporary"; fail=1
else echo "ok $n - ... and leaves no temporary"; fi
# An empty name: refused at once (it was taken, and failed only at the
# rename, with every later command's text).
t 'output "" is refused' 1 "$S" -b --no-init -c 'echo a; output ""; echo b'
has "... saying the name is empty" err "output: cannot write '': the file name is empty"
has "... and the next command's text stays on standard output" out "^b$"
t 'source "" is refused' 1 "$S" -b --no-init -c 'source ""'
has "... saying the name is empty" err "source: the file name is empty"
t "an option where a value should be" 1 "$S" -b --no-init -c "sweep omega 1 2 2 --keep --lyap"
has "... says the value is missing" err "sweep: --keep needs a value before the option --lyap"
t "a named form's missing value" 1 "$S" -b --no-init -c "sweep transitions --refine"
has "... names the form" err "sweep transitions: --refine needs TOL|orbit"
t "--periods beyond the kept history" 1 "$S" -b --no-init -c "set keep 20 transient 10; run; plot phase --periods 1000 script -"
has "... in the user's terms" err "plot: --periods 1000: the kept history holds 20 periods (11..30"
t "a word's unique beginning gets its hint" 1 "$S" -b --no-init -c "run 3; spectrum fo"
has "... spectrum fo: force" err "spectrum: VAR must be x, v, force or k, got 'fo'; did you mean 'force'?"
t "a word in the wrong case gets its hint" 1 "$S" -b --no-init -c "timer ON"
has "... timer ON: on" err "timer: unknown word 'ON'; did you mean 'on'?"
t "output to a directory" 1 "$S" -b --no-init -c "output $tmp; echo still here"
has "... is refused" err "output: "
has "... and the text stays on standard output" out "^still here$"
echo "1..$n"
exit $fail
