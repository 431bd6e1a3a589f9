#!/bin/sh
# readers.sh - hostile input for every reader (issue 12): each case must end
# with the expected exit status and message, without hanging (60 s) and,
# in a build without a sanitizer, within 100 MiB of address space.  Fixtures are in tests/readers/; big inputs (/dev/zero, long lines,
# fan-outs of `source`) are made here.  TAP output.
set -u
S="$SPURDYN"
src=${SD_SRCDIR:-.}/tests/readers
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cp "$src"/* "$tmp"/ || exit 99
cd "$tmp" || exit 99

# ASan reserves terabytes of address space: no memory bound there.
# No test depends on the machine's speed (issue 24 item 1): a hang is
# caught by `timeout 60` (exit 124), about 100 times the slowest case
# (0.5 s); the time each case took is printed, not judged.
if ldd "$S" 2>/dev/null | grep -q 'libasan\|libubsan'; then
    mem=unlimited
else
    mem=102400
fi
n=0; fail=0

# run DESCRIPTION WANT_RC ARGS... (stdin from $in, default /dev/null)
run() {
    desc=$1; want=$2; shift 2
    t0=$(date +%s%N)
    ( ulimit -v "$mem" 2>/dev/null; exec timeout 60 "$S" -b ${noinit---no-init} "$@" ) \
        < "${in:-/dev/null}" > out 2> err
    rc=$?
    t1=$(date +%s%N)
    ms=$(( (t1 - t0) / 1000000 ))
    n=$((n + 1))
    if [ "$rc" = "$want" ]; then
        echo "ok $n - $desc (exit $rc, ${ms} ms)"
    else
        echo "not ok $n - $desc: exit $rc (want $want; 124: still running after 60 s), ${ms} ms"
        sed 's/^/# /' err | head -n 5
        fail=1
    fi
}
has() {  # has DESCRIPTION FILE PATTERN
    n=$((n + 1))
    if grep -q -e "$3" "$2"; then echo "ok $n - $1"
    else echo "not ok $n - $1: no '$3' in $2"; sed 's/^/# /' "$2" | head -n 5; fail=1; fi
}
hasnt() {
    n=$((n + 1))
    if grep -q -e "$3" "$2"; then echo "not ok $n - $1: '$3' in $2"; fail=1
    else echo "ok $n - $1"; fi
}

# --- Command files, scripts, the init file: read errors are not end of file.
run "source /dev/zero" 1 -c "source /dev/zero"
has "/dev/zero: the line limit is named" err "line longer than 1048576 bytes"
mkdir dir
run "source DIR" 1 -c "source dir"
has "source DIR: is a directory" err "cannot read dir: Is a directory"
run "script operand DIR" 1 dir
has "spurdyn -b DIR: is a directory" err "cannot read dir: Is a directory"
printf 'echo second\n' > second.sd
run "-e: an unreadable script stops the rest" 1 -e dir second.sd
hasnt "-e: the second script did not run" out "^second$"
noinit= run "--init=DIR" 1 --init=dir -c "echo ran"
unset noinit
has "--init=DIR: is a directory" err "cannot read dir: Is a directory"
# A line over 1 MiB on standard input stops the stream at once.
head -c 1100000 /dev/zero | tr '\0' 'x' > long.sd
printf '\necho never\n' >> long.sd
in=long.sd run "a 1.1 MB line on stdin" 1
in=
has "long line: the limit is named" err "<stdin>:1: error: line longer than"
hasnt "nothing after a long line runs" out "never"

# --- Invisible bytes: refused with the column, the rest of the file runs.
run "a DEL in a line" 1 del.sd
has "DEL named with its column" err "del.sd:2: error: invisible character in the line: the control character DEL (0x7f) at column 7"
has "the file went on after the DEL line" out "^after$"
hasnt "the DEL line did not run" out "^a.b$"
run "a NUL in a line" 1 nul.sd
has "NUL named with its column" err "nul.sd:2: error: invisible character in the line: a NUL byte at column 9"
hasnt "the line with the NUL did not run" out "^nul"
run "a DEL in -c" 1 -c "$(printf 'echo \177')"
has "-c: DEL named" err "DEL (0x7f) at column 6"
run "a UTF-8 BOM before a script" 0 bom.sd
has "the BOM is dropped, the command runs" out "^bom skipped$"

# --- source: nesting and total lines.
run "a file that sources itself 3 times per level" 1 -c "source self3.sd; echo after"
has "nesting stops every file" err "nesting deeper than 16 files (a file sources itself?); every file stopped"
has "the -c line goes on after the files stopped" out "^after$"
i=0; : > fan-a.sd; : > fan-b.sd
while [ $i -lt 1000 ]; do echo "source fan-b.sd" >> fan-a.sd; echo "source fan-c.sd" >> fan-b.sd; i=$((i + 1)); done
echo "# one line" > fan-c.sd
run "a fan-out of 10^6 nested files" 1 -c "source fan-a.sd"
has "the nested-lines budget is named" err "more than 100000 lines read from nested command files"

# --- History keeps at most 4 KiB of a line.
{ printf 'echo '; head -c 200000 /dev/zero | tr '\0' 'y'; printf '\nhistory\n'; } > hist.sd
in=hist.sd run "history of a 200 kB line" 0
in=
n=$((n + 1))
w=$(awk 'NR == 3 { print length($0) }' out)
if [ "${w:-0}" -le 4200 ] && grep -q 'yyy\.\.\.$' out; then echo "ok $n - history holds the line's start (${w} bytes)"
else echo "not ok $n - history line of ${w:-?} bytes"; fail=1; fi

# --- Gear files.
for g in /dev/zero dir empty.gear model.gear nul.gear; do
    run "gear load $g" 1 -c "gear load $g" -c "show changed"
    has "gear load $g: nothing changed" err "not loaded; nothing changed"
    hasnt "gear load $g: show changed is empty" out "\\*"
done
run "gear load /dev/zero names the limit" 1 -c "gear load /dev/zero"
has "gear /dev/zero: line limit" err "/dev/zero:1: line longer than 1048576 bytes"
run "gear load of a directory" 1 -c "gear load dir"
has "gear DIR: is a directory" err "dir:1: cannot read: Is a directory"
run "gear load of an empty file" 1 -c "gear load empty.gear"
has "empty gear file" err "empty.gear: no 'name = value' line: not a gear file"
run "gear load of model parameters" 1 -c "gear load model.gear"
has "model parameter in a gear file" err "model.gear:3: omega is a model parameter"
run "gear load with a NUL" 1 -c "gear load nul.gear"
has "NUL in a gear file" err "nul.gear:1: invisible character in the line: a NUL byte at column 7"
run "gear load with a BOM" 0 -c "gear load bom.gear" -c "show z1"
has "the BOM gear file applies" out "^\\* z1  *25 "

# --- Numbers.
run "hexadecimal integer" 1 -c "set z1 0x15"
has "hex refused" err "z1: hexadecimal numbers are not accepted, got 0x15"
run "hexadecimal float with a unit" 1 -c "set backlash 0x1p-20"
has "hex float refused" err "backlash: hexadecimal numbers are not accepted"
run "hexadecimal command argument" 1 -c "sweep omega 0x1 0x2 3"
has "hex argument refused" err "omega: hexadecimal numbers are not accepted, got 0x1"
run "hexadecimal ic" 1 -c "ic 0x1 0"
has "hex ic refused" err "ic: x0: hexadecimal numbers are not accepted, got 0x1"
# ic and start state take x0's and v0's range (they took 1e308, which
# then ran to a non-finite state).
run "ic beyond x0's range" 1 -c "ic 1e7 0"
has "... refused with the range" err "ic: x0 must be a number <= 1000000, got 1e7"
run "start state beyond v0's range" 1 -c "start state 0 -1e308"
has "... refused with the range" err "start: state: v0 must be a number >= -1000000, got -1e308"
run "hexadecimal option value" 1 -c "run 2; lyap --until 0x1p-3"
has "hex option refused" err "lyap: --until must be a decimal number"
run "decimal comma" 1 -c "set omega 1,3"
has "comma: a number, not a unit" err "omega: '1,3' is not a number (the decimal point is '.')"
run "two decimal points" 1 -c "set omega 1.3.4"
has "1.3.4: not a number" err "omega: '1.3.4' is not a number"
run "a huge exponent of zero" 1 -c "set E1 0e99999999999999999999"
has "0e99999999999999999999: out of range" err "E1 must be a number >= 1 (GPa)"
run "units after a space" 0 -c "set module 4 mm speed 3000 rpm" -c "show module speed"
has "module 4 mm" out "^\\* module  *4  *mm"
has "speed 3000 rpm" out "^\\* speed  *3000  *rpm"

# --- A run's memory is estimated before it starts.
run "keep 10^6: refused by mem_limit" 1 -c "set keep 1000000; run 2000"
has "the estimate is given" err "run: 2000 periods with keep 1000000 and steps 512 need about [0-9]* MiB, more than mem_limit 2048 MiB"
run "10^8 periods: refused by mem_limit" 1 -c "run 100000000"
run "mem_limit can be lowered" 1 -c "set mem_limit 16 keep 5000; run 10"
has "refused under 16 MiB" err "more than mem_limit 16 MiB"
run "a refused run changes nothing" 1 -c "run 20; set keep 1000000 mem_limit 64" -c "run 10" \
    -c "state"
has "refused with the estimate" err "run: 10 periods with keep 1000000 and steps 512 need about 196 MiB, more than mem_limit 64 MiB; nothing run"
has "the state stays at period 20" out "^period 20, "
# What cannot be estimated is bounded as it grows: the history ring grows
# while impact episodes write more samples a period than its first size
# holds; at mem_limit it stops (a shorter window, a warning), the run goes on.
B="set mesh_stiffness square Fm 0.1 xi 0.15 eps 0.2 omega 1.5 keep 2000"
run "the ring's growth stops at mem_limit" 0 -c "$B mem_limit 80; run 2100"
has "with a warning that names mem_limit" err "warning: run: the time history holds fewer than the last 2000 periods: its samples reached what mem_limit 80 MiB leaves it"
run "with room it grows, silently" 0 -c "$B mem_limit 200; run 2100"
hasnt "no warning" err "warning"

# --- And a sweep's, map's or basins grid's (each point keeps its keep
# Poincare points, and the cache a copy; each of the points computed at a
# time, -j times --lanes of them, its trajectory's logs at their largest):
# found by the command fuzzer, a sweep of 783101 points took seconds to
# allocate before Ctrl-C was seen.  -j 1 --lanes 16 pins the points in
# flight (16), so the figures are the same on every machine.
pin="-j 1 --lanes 16"
run "10^6 sweep points at keep 200: refused by mem_limit" 1 $pin -c "sweep omega 0.5 2.5 1000000"
has "the estimate is given" err "sweep: 1000000 points with keep 200 need about 7754 MiB (each with its Poincare points, and the cache's copy; 64 MiB of it the event logs of the 16 computed at a time), more than mem_limit 2048 MiB; nothing run"
run "a map of 10^6 cells: refused" 1 $pin -c "map omega 0.5 2.5 1000 Fm 0 0.2 1000"
has "... with its estimate" err "map: 1000000 points with keep 200 need about 7754 MiB"
run "basins of 10^6 cells: refused" 1 $pin -c "basins x -2 2 1000 v -2 2 1000"
has "... with its estimate" err "basins: 1000000 points with keep 200 need about 7754 MiB"
run "both directions count twice" 1 $pin -c "set mem_limit 16" -c "sweep omega 0.5 2.5 1100 --both"
has "2200 points" err "sweep: 2200 points with keep 200 need about 81 MiB"
run "... one direction once" 1 $pin -c "set mem_limit 16" -c "sweep omega 0.5 2.5 3000 --up"
has "3000 points" err "sweep: 3000 points with keep 200 need about 87 MiB"
# A few points of a long keep: their logs are the peak (issue 26: this
# sweep was accepted and grew past 1.19 GB in 20 s).
run "2 points of keep 10^6 under mem_limit 64: refused at once" 1 $pin -c "set mem_limit 64" \
    -c "sweep omega 0.5 1 2 --transient 1 --keep 1000000"
has "... with the logs of its 2 points in flight" err "sweep: 2 points with keep 1000000 need about 30276 MiB (each with its Poincare points, and the cache's copy; 30215 MiB of it the event logs of the 2 computed at a time), more than mem_limit 64 MiB"
run "a map of keep 10^5: refused" 1 $pin -c "set mem_limit 64" \
    -c "map omega 0.5 1 4 Fm 0.1 0.2 4 --transient 1 --keep 100000"
has "... with the logs of its 16 cells in flight" err "map: 16 points with keep 100000 need about 24234 MiB"
run "basins of keep 10^5: refused" 1 $pin -c "set mem_limit 64" \
    -c "basins x -1 1 4 v -1 1 4 --transient 1 --keep 100000"
has "... the same" err "basins: 16 points with keep 100000 need about 24234 MiB"
run "fewer points in flight need less: -j 1 --lanes 1" 1 -j 1 --lanes 1 -c "set mem_limit 64" \
    -c "map omega 0.5 1 4 Fm 0.1 0.2 4 --transient 1 --keep 100000"
has "... the logs of 1 point" err "map: 16 points with keep 100000 need about 1560 MiB (each with its Poincare points, and the cache's copy; 1512 MiB of it the event logs of the 1 computed at a time)"
run "sweep transitions of 16 points in flight: refused, the sweep stays" 1 $pin \
    -c "sweep omega 0.5 1 20 --transient 5 --keep 400" -c "set mem_limit 64" \
    -c "sweep transitions" -c "sweep table"
has "... with its estimate" err "sweep transitions: 20 points with keep 400 need about 98 MiB (each with its Poincare points, and the cache's copy; 98 MiB of it the event logs of the 16 computed at a time)"
has "... and the sweep is still there" out "^ *omega  *lambda  *x_min"
run "a refused sweep changes nothing: the last sweep stays" 1 \
    -c "sweep omega 1 2 3 --transient 5 --keep 10" -c "set mem_limit 16" \
    -c "sweep omega 0.5 2.5 1000000" -c "sweep table"
has "the table is the 3-point sweep's" out "^sweep omega 1\\.\\.2, 3 points"

echo "1..$n"
exit $fail
