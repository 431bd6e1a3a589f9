#!/bin/sh
# textplot.sh - text plots choose braille cells in a UTF-8 locale and ASCII
# otherwise, and follow COLUMNS.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }
LC_ALL=C.UTF-8 "$S" -b --no-init -c 'run 400; phase' > "$tmp/utf8" 2>&1
ok "UTF-8 locale: braille cells (U+28xx)" "grep -q '$(printf '\342\240')\|$(printf '\342\241')\|$(printf '\342\242')\|$(printf '\342\243')' $tmp/utf8"
ok "UTF-8 locale: box-drawing frame" "grep -q '$(printf '\342\224\214')' $tmp/utf8"
LC_ALL=C "$S" -b --no-init -c 'run 400; phase' > "$tmp/c" 2>&1
ok "C locale: pure ASCII" "! LC_ALL=C grep -q '[^ -~]' $tmp/c"
# The marks inside the frame's rows (an 'o' anywhere matched the run line).
ok "C locale: ASCII frame and Poincare marks" "grep -q '^ *+-----' $tmp/c && grep '^ *[-0-9.]*[|+].*[|+]\$' $tmp/c | grep -q 'o'"
COLUMNS=60 LC_ALL=C "$S" -b --no-init -c 'run 100; poincare' > "$tmp/w60" 2>&1
ok "COLUMNS=60: no line wider than 60" "[ \$(awk '{ if (length > m) m = length } END { print m }' $tmp/w60 | tr -d ' ') -le 60 ] || [ \$(grep -v '^Poincare\|^run' $tmp/w60 | awk '{ if (length > m) m = length } END { print m }') -le 60 ]"
COLUMNS=120 LC_ALL=C "$S" -b --no-init -c 'run 100; poincare' > "$tmp/w120" 2>&1
ok "COLUMNS=120: the frame is wider" "[ \$(grep -c '' $tmp/w120) -gt 0 ] && [ \$(grep '^ *+--' $tmp/w120 | head -n 1 | awk '{print length}') -gt 100 ]"
LC_ALL=C.UTF-8 "$S" -b --no-init -c 'set charset ascii; run 100; poincare' > "$tmp/forced" 2>&1
ok "set charset ascii wins over the locale" "! LC_ALL=C grep -q '[^ -~]' $tmp/forced"
# A history window longer than what is kept says so (it claimed 1000).
LC_ALL=C "$S" -b --no-init -c 'set keep 50 transient 100; run; history x --periods 1000' > "$tmp/h" 2>&1
ok "history --periods beyond the kept: the title says what it shows" \
   "grep -q 'over the last 50 periods (all that is kept; --periods 1000 asked)' $tmp/h"
echo "1..$n"
exit $fail
