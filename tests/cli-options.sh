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
echo "1..$n"
exit $fail
