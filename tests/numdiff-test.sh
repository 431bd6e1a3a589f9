#!/bin/sh
# numdiff-test.sh - the golden comparator itself (tests/numdiff.c, the rule is
# at its top): numbers within the tolerance, words and layout exact.  Each
# case writes an expected and a got file (printf %b escapes) and requires
# numdiff's exit status: 0 agree, 1 differ, 2 usage.  TAP output.
set -u
nd=${NUMDIFF:-$PWD/tests/numdiff}
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
n=0; fail=0

# t WANT RTOL DESCRIPTION EXPECTED GOT
t() {
    n=$((n + 1))
    printf '%b' "$4" > "$tmp/exp"
    printf '%b' "$5" > "$tmp/got"
    msg=$("$nd" -r "$2" -a 0 "$tmp/exp" "$tmp/got")
    rc=$?
    if [ "$rc" = "$1" ]; then echo "ok $n - $3"
    else echo "not ok $n - $3: exit $rc, expected $1${msg:+ ($msg)}"; fail=1; fi
}

# Must agree.
t 0 1e-9 "identical text" "a  b\n  1.5 2\n" "a  b\n  1.5 2\n"
t 0 1e-6 "numbers within rtol" "x 1.5 -2e-3\n" "x 1.5000001 -2.000001e-3\n"
t 0 1e-6 "trailing comma within rtol" "1.5, 2.5,\n" "1.5000001, 2.5000001,\n"
t 0 1e-6 "parenthesised number within rtol" "peak (0.3)\n" "peak (0.30000002)\n"
t 0 1e-6 "trailing semicolon within rtol" "tol 2.1e-5;\n" "tol 2.1000001e-5;\n"
t 0 1e-6 "percent within rtol" "share 12%\n" "share 12.000001%\n"
t 0 1e-6 "key=value within rtol" "contact_index=1.111111\n" "contact_index=1.1111111\n"
t 0 1e-6 "signed value after = within rtol" "x0=-4.5\n" "x0=-4.5000001\n"
t 0 1e-6 "range and tick label" "0.01..0.06, 0.5+***\n" "0.010000001..0.06, 0.50000001+***\n"
t 0 1e-9 "-0 for 0 in a right-aligned column" \
    "  t         x\n  1  0.000000\n  2  0.500000\n" \
    "  t         x\n  1 -0.000000\n  2  0.500000\n"
t 0 1e-6 "%g width change in a right-aligned column" \
    "a        1e-05 z\nb            2 z\n" "a 9.999999e-06 z\nb            2 z\n"
t 0 1e-6 "width change absorbed by the indentation" \
    "      0.1 x\n   0.0025 x\n" "0.1000001 x\n   0.0025 x\n"
t 0 1e-6 "width change in a left-aligned column" \
    "0.1       |\n0.25      |\n" "0.1000001 |\n0.25      |\n"
t 0 1e-6 "width change shifts the rest of a free-text line" \
    "peak 0.1 at t = 3 s\n" "peak 0.1000001 at t = 3 s\n"
t 0 1e-6 "left- then right-aligned columns share one run" \
    "0.1             0.2\n" "0.1000001 0.2000001\n"
t 0 1e-6 "width change in trailing padding" "v 0.1      \n" "v 0.1000001\n"
t 0 1e-9 "no final newline on either side" "a 1" "a 1"

# Must differ.
t 1 1e-6 "number out of tolerance" "x 1.5\n" "x 1.6\n"
t 1 1e-6 "trailing comma number out of tolerance" "1.5, 2.5,\n" "1.5, 2.6,\n"
t 1 1e-6 "parenthesised number out of tolerance" "peak (0.3)\n" "peak (0.4)\n"
t 1 1e-6 "semicolon number out of tolerance" "tol 2.1e-5;\n" "tol 2.2e-5;\n"
t 1 1e-6 "percent out of tolerance" "share 12%\n" "share 13%\n"
t 1 1e-6 "key=value out of tolerance" "omega=1.2\n" "omega=1.3\n"
t 1 1e-6 "punctuation after a number differs" "1.5,\n" "1.5;\n"
t 1 1e-6 "word differs" "method rk4\n" "method rk5\n"
t 1 1e-6 "number glued to a unit is a word" "face=50mm\n" "face=50.00001mm\n"
t 1 1e-9 "column moved by one blank" "a   1\nb   2\n" "a   1\nb  2\n"
t 1 1e-9 "extra blank between words" "peak at t\n" "peak  at t\n"
t 1 1e-9 "indentation changed" "  x 1\n" " x 1\n"
t 1 1e-9 "tab for spaces" "a\t1\n" "a 1\n"
t 1 1e-9 "trailing blanks changed" "a 1\n" "a 1 \n"
t 1 1e-9 "line wrapped elsewhere" "a b\nc\n" "a\nb c\n"
t 1 1e-9 "text plot mark moved" "|  *   |\n" "|   *  |\n"
t 1 1e-9 "extra line" "a\n" "a\n\n"
t 1 1e-9 "missing final newline" "a 1\n" "a 1"
t 1 1e-9 "extra field" "x 1.5\n" "x 1.5 2\n"
t 1 1e-6 "width change absorbed on both sides" "a  1.5  b\n" "a 1.55 b\n"
t 1 1e-6 "blank run changed by other than the width change" \
    "a        1e-05 z\n" "a  9.999999e-06 z\n"
t 1 1e-6 "width change must not close a run" "0.1 |\n" "0.1000001|\n"

# The first difference is reported by line and field.
n=$((n + 1))
printf 'a 1\nb 2, 3\n' > "$tmp/exp"; printf 'a 1\nb 2, 4\n' > "$tmp/got"
msg=$("$nd" -r 1e-6 "$tmp/exp" "$tmp/got")
case $msg in
"line 2, field 3: expected 3, got 4"*) echo "ok $n - difference named by line and field" ;;
*) echo "not ok $n - difference named by line and field: $msg"; fail=1 ;;
esac

# Usage.
t 2 x "bad tolerance" "a\n" "a\n"
n=$((n + 1))
"$nd" "$tmp/exp" > /dev/null
if [ $? = 2 ]; then echo "ok $n - one file is a usage error"
else echo "not ok $n - one file is a usage error"; fail=1; fi
n=$((n + 1))
"$nd" "$tmp/exp" "$tmp/missing" > /dev/null
if [ $? = 2 ]; then echo "ok $n - unreadable file"
else echo "not ok $n - unreadable file"; fail=1; fi

echo "1..$n"
exit $fail
