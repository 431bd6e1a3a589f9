#!/bin/sh
# export.sh - `export WHAT FILE` writes .csv/.tsv/.dat with a header that
# records the version, every parameter and the damping convention; bad
# requests leave existing files alone.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }

"$S" -b --no-init -c "set xi_factor 2; stiffness --rows 10; export stiffness $tmp/k.csv; \
  export stiffness $tmp/k.tsv; export stiffness $tmp/k.dat; impact 1:4:1 --method both; \
  export impact $tmp/i.csv; meshforce --speeds 1000,2000; export meshforce $tmp/m.csv; \
  export meshforce-events $tmp/e.csv; loadshare; export loadshare $tmp/l.csv; \
  friction; export friction $tmp/f.csv" > /dev/null 2> "$tmp/err"
rc=$?
ok "exports succeed" "[ $rc = 0 ] && [ ! -s $tmp/err ]"
ok "csv header names the program" "head -n 1 $tmp/k.csv | grep -q '^# spurdyn [0-9]'"
ok "csv header records the damping convention" "grep -q '^# damping convention: .*c_xi = 2' $tmp/k.csv"
ok "csv header records every parameter" \
   "grep -q ' z1=21' $tmp/k.csv && grep -q ' xi_factor=2' $tmp/k.csv && grep -q 'charset=auto' $tmp/k.csv"
ok "csv column header with units" "grep -q '^phi,t\[us\],s1\[mm\],s2\[mm\],k1\[N/m\]' $tmp/k.csv"
rows=$(grep -vc '^#\|^phi' $tmp/k.csv)
ok "csv has the 14 table rows (10 grid + switch and pitch rows)" "[ $rows = 14 ]"
ok "csv rows have 8 fields" "[ \$(grep -v '^#\|^phi' $tmp/k.csv | awk -F, '{print NF}' | sort -u) = 8 ]"
ok "tsv is tab separated" "grep -v '^#' $tmp/k.tsv | head -n 2 | tail -n 1 | grep -q '	'"
ok "dat header is a comment" "grep -q '^# phi t\[us\]' $tmp/k.dat"
ok "dat rows keep their field count" "[ \$(grep -v '^#' $tmp/k.dat | awk '{print NF}' | sort -u) = 8 ]"
ok "full precision in files" "grep -q ',411442113\.38[0-9]' $tmp/k.csv"
ok "impact export has the velocities" "[ \$(grep -vc '^#\|^v' $tmp/i.csv) = 4 ]"
ok "meshforce phases: 8 rows per speed" "[ \$(grep -vc '^#\|^speed' $tmp/m.csv) = 16 ]"
ok "meshforce events: 4 per speed" "[ \$(grep -vc '^#\|^speed' $tmp/e.csv) = 8 ]"
ok "loadshare and friction exported" "[ -s $tmp/l.csv ] && [ -s $tmp/f.csv ]"

cp $tmp/k.csv $tmp/keep.csv
"$S" -b --no-init -c "export nosuch $tmp/k.csv" > /dev/null 2> "$tmp/err"
rc=$?
ok "unknown result is an error" "[ $rc = 1 ] && grep -q \"no 'nosuch' result\" $tmp/err"
ok "a failed export leaves the old file" "cmp -s $tmp/k.csv $tmp/keep.csv"
"$S" -b --no-init -c "stiffness --rows 2; export stiffness $tmp/k.xyz" > /dev/null 2> "$tmp/err"
rc=$?
ok "unknown extension is an error" "[ $rc = 1 ] && grep -q 'use .csv, .tsv or .dat' $tmp/err && [ ! -e $tmp/k.xyz ]"
"$S" -b --no-init -c "stiffness --rows 2; export stiffness $tmp/nodir/k.csv" > /dev/null 2> "$tmp/err"
rc=$?
ok "unwritable path is an error" "[ $rc = 1 ] && grep -q 'cannot write' $tmp/err"
ok "no temporary files left behind" "[ -z \"\$(ls $tmp | grep tmp)\" ]"
echo "1..$n"
exit $fail
