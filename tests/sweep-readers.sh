#!/bin/sh
# sweep-readers.sh - hostile sweep files for `sweep load` and `spurdyn merge`
# (issue 12), and the chunk index past 2^31.  The inputs are made
# here by mutating a sweep file the program has just saved, so a new format
# version or key hash does not make them stale; each case must end with
# exit 1, the message, without hanging (60 s) and within 100 MiB of
# address space.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
# No test depends on the machine's speed (issue 24 item 1): a hang is
# caught by `timeout 60` (exit 124), about 100 times the slowest case
# (0.5 s); the time each case took is printed, not judged.
if ldd "$S" 2>/dev/null | grep -q 'libasan\|libubsan'; then
    mem=unlimited
else
    mem=102400
fi
n=0; fail=0
run() {  # run DESCRIPTION WANT_RC ARGS...
    desc=$1; want=$2; shift 2
    t0=$(date +%s%N)
    ( ulimit -v "$mem" 2>/dev/null; exec timeout 60 "$@" ) < /dev/null > out 2> err
    rc=$?
    ms=$(( ($(date +%s%N) - t0) / 1000000 ))
    n=$((n + 1))
    if [ "$rc" = "$want" ]; then
        echo "ok $n - $desc (exit $rc, ${ms} ms)"
    else
        echo "not ok $n - $desc: exit $rc (want $want; 124: still running after 60 s), ${ms} ms"
        sed 's/^/# /' err | head -n 3; fail=1
    fi
}
has() {
    n=$((n + 1))
    if grep -q -e "$3" "$2"; then echo "ok $n - $1"
    else echo "not ok $n - $1: no '$3' in $2"; sed 's/^/# /' "$2" | head -n 3; fail=1; fi
}
load() {  # load DESCRIPTION FILE PATTERN: sweep load refuses FILE naming PATTERN
    run "sweep load: $1" 1 "$S" -b --no-init -c "sweep load $2"
    has "sweep load: $1: message" err "$3"
}

"$S" -b --no-init -c "set transient 2 keep 2 steps 16; sweep omega 1.1 1.3 3" \
    -c "sweep save ok.sweep" > /dev/null || exit 99
grep -q '^par impacts ' ok.sweep && grep -q '^points 3$' ok.sweep || exit 99
mut() {  # mut NAME SED_SCRIPT
    sed "$2" ok.sweep > "$1.sweep"
    cmp -s ok.sweep "$1.sweep" && { echo "Bail out! mutation $1 changed nothing"; exit 99; }
}

# A word index that names no word (crashed through params_format; now the
# store is refused and the key no longer matches; the reader should say
# which line and value, via params_check_value).
mut par-mode 's/^par impacts [0-9]* /par impacts 100000 /'
load "par impacts 100000" par-mode.sweep "line [0-9]*: .*impacts.*100000"
mut par-neg 's/^par tip_radius [0-9]* /par tip_radius -1 /'
load "par tip_radius -1" par-neg.sweep "line [0-9]*: .*tip_radius"
# An int parameter beyond int (UB in the cast).
mut par-int 's/^par steps 0 .*/par steps 0 1e300/'
load "par steps 1e300" par-int.sweep "line [0-9]*: .*steps"
# Fields that are not whole tokens (found by fuzz-sweep: sscanf's "%d %lf"
# read "4.9e-324 0.33" as mode 4 and value .9e-324, and ignored what
# followed the number), and a mode or value the writer never puts there.
mut par-split 's/^par nu2 0 /par nu2 4.9406564584124654e-324 /'
load "par nu2 4.9e-324 0.33: no whole mode" par-split.sweep "line [0-9]*: bad parameter line"
mut par-tail 's/^\(par I2 0 [^ ]*\)$/\1par I2 0 2.6e-/'
load "par I2 0 2.6e-07par ...: junk after the value" par-tail.sweep "line [0-9]*: bad parameter line"
mut par-realmode 's/^par lyap_tol 0 /par lyap_tol -1 /'
load "par lyap_tol -1 0.01: a number's mode" par-realmode.sweep "line [0-9]*: a number's mode must be 0"
mut par-enumval 's/^par charset \([0-9]*\) .*/par charset \1 2.2250738585072014e-308/'
load "par charset 0 2.2e-308: a word's value" par-enumval.sweep "line [0-9]*: a word's value must be 0"
# Blanks, signs and bases the writer never puts (%d and %.17g): strtol
# and strtod skip a second blank and read a '+' and hexadecimal.
mut par-blank2 's/^par nu2 0 /par nu2 0  /'
load "par nu2 0  0.3: two blanks" par-blank2.sweep "line [0-9]*: bad parameter line"
mut par-plus 's/^par nu2 0 /par nu2 +0 /'
load "par nu2 +0 0.3: a sign on the mode" par-plus.sweep "line [0-9]*: bad parameter line"
mut par-hex 's/^par nu2 0 .*/par nu2 0 0x1.3333333333333p-2/'
load "par nu2 0 0x1.33p-2: hexadecimal" par-hex.sweep "line [0-9]*: bad parameter line"
mut par-vplus 's/^par nu2 0 /par nu2 0 +/'
load "par nu2 0 +0.3: a sign on the value" par-vplus.sweep "line [0-9]*: bad parameter line"
# The same for the points' lines: junk after a Poincare point's last
# number, a split token in a point line, an extra number in an end state.
mut pc-tail '0,/^pc /s/^\(pc [^ ]* [^ ]*\)$/\1junk/'
load "pc X Vjunk" pc-tail.sweep "line [0-9]*: bad Poincare point"
# (the period, an int, before the residual, a double: the old reader read
# "1.5" as period 1 and residual .5, shifted the rest and met the key
# mismatch last; now the line itself is refused)
mut pt-split '0,/^pt /s/^pt \([0-9]*\) \([0-9]*\) \([0-9]*\) \([0-9]*\) \([0-9]*\) \([0-9]*\) /pt \1 \2 \3 \4 \5 \6.5 /'
load "pt line with a split token" pt-split.sweep "line [0-9]*: bad point line"
mut end-extra '0,/^end /s/^\(end .*\)$/\1 7/'
load "end state with a number too many" end-extra.sweep "line [0-9]*: bad end state"
mut end-split '0,/^end /s/^end \([^ ]*\) \([^ ]*\) \([^ ]*\) \([^ ]*\) \([^ ]*\) \([^ ]*\) \([^ ]*\) /end \1 \2 \3 \4 \5 \6 \7.5 /'
load "end state with a split npulse (int, then doubles)" end-split.sweep "line [0-9]*: bad end state"
mut end-lastint '0,/^end /s/^\(end .*\) \([0-9]*\)$/\1 \2.7/'
load "end state whose last int is 3.7" end-lastint.sweep "line [0-9]*: bad end state"
# A period count past 2^53 (fuzz-sweep: 10^20, read as INT64_MAX, made a
# continued sweep's m + 1 overflow), and a negative one.
mut end-m-huge '0,/^end /s/^end [0-9]* /end 100000000000000000000 /'
load "end state at period 10^20" end-m-huge.sweep "line [0-9]*: bad end state: a period count outside \[0, 2^53\]"
mut end-m-neg '0,/^end /s/^end [0-9]* [0-9]* /end 5 -3 /'
load "end state whose labels' period is -3" end-m-neg.sweep "line [0-9]*: bad end state: a period count outside"
# Counts: the header's points line, the range's N, the protocol's ints.
mut points-huge 's/^points 3$/points 99999999999/'
load "points 99999999999" points-huge.sweep "line [0-9]*: .*points"
mut points-two 's/^points 3$/points 2/'
# (The reason, not "points": the file's name has that word, and every
# message names the file.)
load "points 2 with 3 pt lines" points-two.sweep "line [0-9]*: the header's points count does not match"
mut param-typo 's/^param omega$/param omgea/'
load "an unknown parameter on the param line" param-typo.sweep "line [0-9]*: unknown parameter 'omgea'"
mut dirs-word 's/^dirs up$/dirs sideways/'
load "a direction that is no word of up, down, both" dirs-word.sweep "line [0-9]*: bad direction 'sideways' (up, down or both)"
mut range-5e6 's/^range \([^ ]*\) \([^ ]*\) 3$/range \1 \2 5000000/; s/^dirs up$/dirs both/'
load "5e6 points in both directions (1.5 KB file)" range-5e6.sweep "5000000"
mut range-huge 's/^range \([^ ]*\) \([^ ]*\) 3$/range \1 \2 99999999999/'
load "range N 99999999999" range-huge.sweep "line [0-9]*: .*range"
mut transient-huge 's/^transient 2$/transient 99999999999/'
load "transient 99999999999" transient-huge.sweep "line [0-9]*: .*transient"
mut npc-huge 's/^\(pt 0 0 .*\) 2 \([0-9a-f]*\)$/\1 100000000 \2/'
load "a point declaring 10^8 Poincare points (keep is 2)" npc-huge.sweep "line [0-9]*: "
# Lines: /dev/zero, a directory, a line over 1 MiB, a NUL.
load "/dev/zero" /dev/zero "line longer than 1048576 bytes"
mkdir dir
load "a directory" dir "Is a directory"
{ sed -n '1,/^points/p' ok.sweep; printf 'pt 0 0 '; head -c 1100000 /dev/zero | tr '\0' '1'; echo; } > long.sweep
load "a 1.1 MB line" long.sweep "line longer than 1048576 bytes"
printf '%s\nparam omega\0 garbage\n' "$(head -n 1 ok.sweep)" > nul.sweep
load "a NUL in a header line" nul.sweep "NUL"
# merge reads through the same reader.
run "merge /dev/zero" 1 "$S" merge -o m.sweep /dev/zero /dev/zero
has "merge /dev/zero: message" err "line longer than 1048576 bytes"
run "merge of a bad par line" 1 "$S" merge -o m.sweep par-mode.sweep par-mode.sweep
has "merge: message" err "impacts"

# The chunk index past 2^31: with chunks of one point every point starts
# from rest, as with start fixed; rows must agree (50 of 101 differed).
"$S" -b --no-init -c "set transient 2 keep 2 steps 16" \
    -c "sweep omega 21.474836 21.474837 101 --chunk 1" -c "sweep table" > c1.out 2>&1
"$S" -b --no-init -c "set transient 2 keep 2 steps 16" \
    -c "sweep omega 21.474836 21.474837 101 --start fixed" -c "sweep table" > fx.out 2>&1
grep -v 'start ' c1.out > c1.rows; grep -v 'start ' fx.out > fx.rows
n=$((n + 1))
if [ -s c1.rows ] && cmp -s c1.rows fx.rows; then echo "ok $n - chunk 1 past 2^31 equals start fixed"
else echo "not ok $n - chunk 1 past 2^31: $(diff c1.rows fx.rows | grep -c '^<') rows differ"; fail=1; fi

echo "1..$n"
exit $fail
