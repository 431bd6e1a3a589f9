#!/bin/sh
# check-docs.sh - every command in the table is documented: in `help`, in
# the man page (as ".B name"), and in README.md; every option its
# declaration puts in the usage line is in the man page and doc/REPL.md.
# TAP output.
set -u
man=${SD_SRCDIR:-.}/man/spurdyn.1.in
readme=${SD_SRCDIR:-.}/README.md
repl=${SD_SRCDIR:-.}/doc/REPL.md
names=$("$SPURDYN" -b --no-init -c "help --names") || { echo "1..0 # cannot run help"; exit 1; }
helpout=$("$SPURDYN" -b --no-init -c help)
n=0; fail=0
for c in $names; do
    n=$((n + 1))
    if printf '%s\n' "$helpout" | grep -q "^  $c "; then echo "ok $n - help lists $c"
    else echo "not ok $n - help does not list $c"; fail=1; fi
    n=$((n + 1))
    if grep -q "^\.B $c\b" "$man"; then echo "ok $n - man page documents $c"
    else echo "not ok $n - man page lacks '.B $c'"; fail=1; fi
    n=$((n + 1))
    if grep -q "\`$c\b" "$readme"; then echo "ok $n - README mentions $c"
    else echo "not ok $n - README does not mention \`$c"; fail=1; fi
    # The options of the generated usage line (help's first line).
    opts=$("$SPURDYN" -b --no-init -c "help $c" | head -n 1 | grep -o -- '--[a-z][a-z-]*' | sort -u)
    for o in $opts; do
        n=$((n + 1))
        roff=$(printf '%s' "$o" | sed 's/-/\\-/g')
        if grep -qF -- "$roff" "$man"; then echo "ok $n - man page documents $c $o"
        else echo "not ok $n - man page lacks $c $o"; fail=1; fi
        n=$((n + 1))
        if grep -qF -- "$o" "$repl"; then echo "ok $n - REPL.md documents $c $o"
        else echo "not ok $n - REPL.md lacks $c $o"; fail=1; fi
    done
done
# The table itself: sorted and unique.
n=$((n + 1))
if [ "$(printf '%s\n' $names | LC_ALL=C sort -u)" = "$(printf '%s\n' $names)" ]; then
    echo "ok $n - command table sorted and unique"
else echo "not ok $n - command table not sorted/unique"; fail=1; fi
echo "1..$n"
exit $fail
