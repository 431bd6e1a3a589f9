#!/bin/sh
# export.sh - `export WHAT FILE` writes .csv/.tsv/.dat with a header that
# records the version, every parameter, the damping convention and the
# reading of the model switches; bad requests leave existing files
# alone.  TAP output.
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
ok "csv header records the reading (custom: xi_factor differs)" \
   "grep -q '^# reading custom, nearest elastic, differs in: xi_factor 2 (elastic: 1)\$' $tmp/k.csv"
"$S" -b --no-init -c "reading best161; stiffness --rows 4; export stiffness $tmp/b.csv" > /dev/null
ok "csv header names a shipped reading" "grep -q '^# reading best161\$' $tmp/b.csv"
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
# Temporaries are named FILE.sd~XXXXXX (tests/tempfiles.sh); the check
# once looked for "tmp", which no temporary's name holds any more.
ok "no temporary files left behind" "[ -z \"\$(ls -a $tmp | grep -e '\\.sd~' -e '\\.tmp\\.')\" ]"
# A file that exists in a directory where no temporary can be created:
# the error says it is the temporary's (the errno alone, ENOENT from
# /proc, named a missing file that is there).  As root a directory's
# mode does not bind, so the case is /proc's, where nothing can be created.
if [ -f /proc/self/comm ]; then
  "$S" -b --no-init -c "stiffness --rows 2; export stiffness /proc/self/comm --format csv" \
    > /dev/null 2> "$tmp/err"
  rc=$?
  ok "an existing file whose directory takes no temporary: the temporary named" \
     "[ $rc = 1 ] && grep -q 'cannot write /proc/self/comm: cannot create a temporary file in /proc/self: ' $tmp/err"
else
  n=$((n + 1)); echo "ok $n - # SKIP no /proc/self/comm"
fi
if [ "$(id -u)" != 0 ]; then
  mkdir "$tmp/ro" && : > "$tmp/ro/k.csv" && chmod a-w "$tmp/ro"
  "$S" -b --no-init -c "stiffness --rows 2; export stiffness $tmp/ro/k.csv" > /dev/null 2> "$tmp/err"
  rc=$?
  chmod u+w "$tmp/ro"
  ok "a writable file in a read-only directory: the temporary named" \
     "[ $rc = 1 ] && grep -q 'cannot create a temporary file in $tmp/ro: Permission denied' $tmp/err && [ ! -s $tmp/ro/k.csv ]"
else
  n=$((n + 1)); echo "ok $n - # SKIP root: a directory's mode does not bind"
fi
"$S" -b --no-init -c "set keep 20; run 100; export trajectory $tmp/t.csv; export poincare $tmp/p.csv; \
  export poincare $tmp/pall.csv --all; export impacts $tmp/ev.csv" > /dev/null 2> "$tmp/err"
rc=$?
ok "trajectory exports succeed" "[ $rc = 0 ] && [ ! -s $tmp/err ]"
# The kept window is the last `keep` periods, as `poincare` and `period`
# use them: exactly the points m = 81..100, the same rows as the last 20
# of `--all`, which holds every period from m = 1.
ok "poincare export holds the kept points only" "[ \$(grep -vc '^#\|^m' $tmp/p.csv) = 20 ]"
ok "poincare export: periods 81..100" \
   "[ \"\$(grep -v '^#\|^m' $tmp/p.csv | cut -d, -f1 | tr '\n' ' ')\" = \"\$(seq 81 100 | tr '\n' ' ')\" ]"
grep -v '^#\|^m' $tmp/p.csv > $tmp/p.rows
grep -v '^#\|^m' $tmp/pall.csv | tail -n 20 > $tmp/pall.rows
ok "poincare export: the kept rows are the last of --all" "[ -s $tmp/p.rows ] && cmp -s $tmp/p.rows $tmp/pall.rows"
ok "poincare export --all holds every period from m = 1" \
   "[ \$(grep -vc '^#\|^m' $tmp/pall.csv) = 100 ] && [ \$(grep -v '^#\|^m' $tmp/pall.csv | head -n 1 | cut -d, -f1) = 1 ]"
ok "poincare export header names the window" \
   "grep -q 'periods 81..100 (20 of 100 points)' $tmp/p.csv && grep -q 'periods 1..100 (100 of 100 points)' $tmp/pall.csv"
ok "trajectory export header names the window" "grep -q 'trajectory: periods 81..100' $tmp/t.csv"
ok "trajectory export holds the kept history (20 periods of 512 steps or more)" \
   "[ \$(grep -vc '^#\|^tau' $tmp/t.csv) -ge 10240 ]"
ok "trajectory columns" "grep -q '^tau,x,v,force,k,mode,state' $tmp/t.csv"
# (Once 'A && B || C', which the last grep alone decided: the header was
# never checked.)  The event column reads 'impact drive double'.
ok "impact log export" "grep -q '^tau,m,phi,zone,side,v_in,f_peak,duration,v_out,event\$' $tmp/ev.csv && grep -q ',impact drive \(single\|double\)\$' $tmp/ev.csv"
# The named counts (MODEL.md 7.1) in the header of export impacts, the
# same values as the lines of `impacts`.
"$S" -b --no-init -c "set keep 20; run 100; impacts; export impacts $tmp/ev.dat" \
  > "$tmp/imp.txt" 2> "$tmp/err"
rc=$?
ok "impacts and export impacts with counts succeed" "[ $rc = 0 ] && [ ! -s $tmp/err ]"
ok "six '# count NAME drive back' header lines" \
   "[ \$(grep -c '^# count [a-z_]* [-0-9.+]* [-0-9.+]*\$' $tmp/ev.dat) = 6 ]"
for c in episode_startup episode_max periods_startup periods_max entries entries_rate; do
  ok "count $c: header equals the impacts line" \
     "[ \"\$(sed -n 's/^# count $c //p' $tmp/ev.dat)\" = \"\$(awk '\$1 == \"$c\" {print \$(NF-1), \$NF}' $tmp/imp.txt)\" ]"
done
ok "export header: back-side impacts and meshing apart" \
   "grep -q '^# back side: impacts [0-9]*, meshing \\(yes\\|no\\)' $tmp/ev.dat"
ok "dat rows after the count lines keep their field count" \
   "[ \$(grep -v '^#' $tmp/ev.dat | awk '{print NF}' | sort -u | wc -l) = 1 ]"
"$S" -b --no-init -c "export trajectory $tmp/none.csv" > /dev/null 2> "$tmp/err"
rc=$?
ok "no trajectory yet is an error" "[ $rc = 1 ] && [ ! -e $tmp/none.csv ]"
echo "1..$n"
exit $fail
