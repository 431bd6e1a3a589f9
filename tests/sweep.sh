#!/bin/sh
# sweep.sh - sweeps across processes and threads: two shards run as separate
# processes (as a Slurm job array or GNU parallel would run them), merged
# with `spurdyn merge`, equal the unsharded sweep bit for bit; -j 1 and
# -j 2 (and OMP_NUM_THREADS) give identical files and tables; merge refuses
# shards of other sweeps; export, plot script, load, the text diagram, and
# Ctrl-C keeping the finished points.  Built without OpenMP, -j 2 runs one
# thread: the comparisons across thread counts SKIP.  TAP output.
set -u
S="$SPURDYN"
. "$(dirname "$0")/features.sh"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }

P='set Fm 0.1 xi 0.15 eps 0.2 steps 128'
W='sweep omega 0.5 2.5 41 --transient 100 --keep 30'

# Two shards, two processes at once; the second writes its default name.
"$S" -b --no-init --shard 1/2 -c "$P; $W --out s1.sweep" > o1 2> e1 &
p1=$!
"$S" -b --no-init --shard 2/2 -c "$P; $W" > o2 2> e2 &
p2=$!
wait $p1; r1=$?
wait $p2; r2=$?
ok "both shards succeed" "[ $r1 = 0 ] && [ $r2 = 0 ] && [ ! -s e1 ] && [ ! -s e2 ]"
ok "shard 1 says what it wrote" "grep -q '^shard 1/2: [0-9]* of 41 points, written to s1.sweep' o1"
s2=$(ls sweep-omega-*-2of2.sweep 2>/dev/null | head -n 1)
ok "shard 2 writes the default name sweep-PARAM-KEY-2of2.sweep" "[ -n '$s2' ] && [ -s '$s2' ]"
c1=$(sed -n 's/^shard 1\/2: \([0-9]*\) of.*/\1/p' o1)
c2=$(sed -n 's/^shard 2\/2: \([0-9]*\) of.*/\1/p' o2)
ok "the shards split the 41 points ($c1 + $c2)" "[ \$(( ${c1:-0} + ${c2:-0} )) = 41 ]"

"$S" merge -o merged.sweep s1.sweep "$s2" 2> em
ok "merge succeeds" "[ $? = 0 ] && [ -s merged.sweep ] && [ ! -s em ]"
"$S" merge "$s2" s1.sweep > merged2.sweep 2> em
ok "merge to stdout, shards in any order" "[ $? = 0 ] && cmp -s merged.sweep merged2.sweep"
"$S" merge "$s2" s1.sweep > /dev/full 2> em
ok "merge to a full standard output: exit 1, the reason the write or flush gave" \
   "[ $? = 1 ] && grep -q '^spurdyn merge: standard output: .*No space left on device\$' em" \
   || sed 's/^/# /' em

# The unsharded sweep, with one and with two threads.
"$S" -b --no-init -j 1 -c "$P; $W; sweep save j1.sweep; sweep table; sweep compare merged.sweep" \
    > t1 2> e3
r=$?
ok "unsharded sweep equals the merged shards bit for bit (sweep compare)" \
   "[ $r = 0 ] && grep -q 'identical to the current sweep, bit for bit (41 points)' t1"
ok "the merged file is byte for byte the unsharded one" "cmp -s merged.sweep j1.sweep"
"$S" -b --no-init -j 2 -c "$P; $W; sweep save j2.sweep; sweep table" > t2 2> e4
sed '/identical to the current/d' t1 > t1b
if skip_unless openmp "-j 1 and -j 2, OMP_NUM_THREADS 1 and 2: identical files and tables"; then
    ok "-j 1 and -j 2: identical sweep files" "cmp -s j1.sweep j2.sweep"
    ok "-j 1 and -j 2: the printed tables are the same" "cmp -s t1b t2"
    OMP_NUM_THREADS=2 "$S" -b --no-init -c "$P; $W; sweep save omp2.sweep" > /dev/null 2>&1
    OMP_NUM_THREADS=1 "$S" -b --no-init -c "$P; $W; sweep save omp1.sweep" > /dev/null 2>&1
    ok "OMP_NUM_THREADS=1 and 2: identical files" "cmp -s omp1.sweep omp2.sweep && cmp -s omp1.sweep j1.sweep"
else
    # One thread whatever -j says: the -j 2 run must still give the same
    # table (it is read below), so this is checked, not skipped.
    ok "-j 2 without OpenMP: the same table as -j 1" "cmp -s t1b t2"
fi

# Refusals.
"$S" -b --no-init --shard 2/2 -c "set Fm 0.1 xi 0.2 eps 0.2 steps 128; $W --out other.sweep" \
    > /dev/null 2>&1
"$S" merge -o bad.sweep s1.sweep other.sweep 2> em
r=$?
ok "a shard of another sweep is refused (exit 1, names the parameter)" \
   "[ $r = 1 ] && grep -q 'refused: file 2 is another sweep: the same protocol with other parameters (xi 0.15 vs 0.2) (file 2 is other.sweep)' em && [ ! -e bad.sweep ]"
"$S" merge s1.sweep s1.sweep > /dev/null 2> em
ok "a repeated shard is refused" "[ $? = 1 ] && grep -q 'repeats shard 1/2' em"
"$S" merge s1.sweep > /dev/null 2> em
ok "a missing shard is refused" "[ $? = 1 ] && grep -q '1 shard missing: 2/2' em"
"$S" merge > /dev/null 2> em
ok "merge without files is bad usage (exit 2)" "[ $? = 2 ] && grep -q 'no shard files' em"
echo 'not a sweep' > junk.sweep
"$S" merge s1.sweep junk.sweep > /dev/null 2> em
ok "a file that is not a sweep is refused" "[ $? = 1 ] && grep -q 'junk.sweep: not a spurdyn sweep file' em"
"$S" merge --help > mh 2>&1
ok "merge --help" "[ $? = 0 ] && grep -q '^Usage: spurdyn merge' mh"

# Load, export, plot script, the text diagram.
"$S" -b --no-init -c "sweep load merged.sweep; sweep table; export sweep s.csv; export bifurcation b.dat; \
  plot bifurcation script b.gp" > lt 2> e5
r=$?
ok "load, export and plot script succeed" "[ $r = 0 ] && [ ! -s e5 ]"
# plot ... script FILE ends the output with its line: not part of the table.
sed -n '/^sweep omega.*(Fm=/,$p' lt | grep -v '^wrote b.gp (gnuplot script, ' > lt2
sed -n '/^sweep omega.*(Fm=/,$p' t2 > t22
ok "the loaded sweep prints the same table" "cmp -s lt2 t22"
# 41 x 30 Poincare points, and the exponents of the two non-periodic points
# that lie between periodic ones, drawn as points (a line of one value is
# not drawn).
ok "plot script says what it wrote" "[ \"\$(tail -n 1 lt)\" = 'wrote b.gp (gnuplot script, 1 curve, 1232 points)' ]"
ok "export sweep: 41 rows, the swept value first" \
   "[ \$(grep -vc '^#\|^omega' s.csv) = 41 ] && grep -q '^omega,dir,status,period,class,lambda' s.csv"
ok "export bifurcation: 30 Poincare points per point" "[ \$(grep -vc '^#' b.dat) = 1230 ]"
ok "plot bifurcation draws points sized for the density, the exponent beneath" \
   "grep -q '^plot \$d1 using 1:2 with points lt 1 pt 7 ps ' b.gp && grep -q 'bifurcation diagram: omega' b.gp \
    && grep -q '^set multiplot' b.gp"
COLUMNS=80 LC_ALL=C "$S" -b --no-init -c "$P; $W --lyap; bifurcation" > bif 2>&1
ok "bifurcation: a density plot and the exponent strip, 80 columns, ASCII" \
   "grep -q '^bifurcation diagram: Poincare x over omega' bif && grep -q '^top Lyapunov exponent' bif \
    && [ \$(grep -c '^ *+-----' bif) -ge 2 ] && ! LC_ALL=C grep -q '[^ -~]' bif \
    && [ \$(awk '{ if (length > m) m = length } END { print m }' bif) -le 200 ]"

# Ctrl-C keeps the finished points and says how many.
"$S" -b --no-init -c "$P; sweep omega 0.5 2.5 4001 --transient 300 --keep 100" > ci 2> ce &
pid=$!
wait_cpu $pid 2
kill -INT $pid
wait $pid
r=$?
ok "an interrupted sweep fails with the count of kept points" \
   "[ $r = 1 ] && grep -q 'sweep: interrupted: kept [0-9]* of 4001 points' ce"

# --out FILE is checked before the points are computed (it was after
# every point, and the failed command had replaced the current sweep).
"$S" -b --no-init -c "set keep 5 transient 5; sweep omega 1 2 3; \
  sweep omega 1 2 4 --out nodir/x.sweep; sweep table" > oo 2> oe
r=$?
ok "sweep --out to a missing directory: refused before any point, nothing run" \
   "[ $r = 1 ] && grep -q 'sweep: --out: cannot write nodir/x.sweep: No such file or directory; nothing run' oe \
    && [ \$(grep -c '^computed ' oo) = 1 ]"
ok "... and the sweep before it is still the current one" "grep -q '^sweep omega 1..2, 3 points.*(Fm=' oo"
"$S" -b --no-init -c "map omega 1 2 2 Fm 0.1 0.2 2 --transient 3 --keep 3 --out .; \
  basins x -1 1 2 v -1 1 2 --transient 3 --keep 3 --out nodir/b" > /dev/null 2> oe
ok "map and basins --out: refused before any cell" \
   "grep -q 'map: --out: cannot write .: Is a directory; nothing run' oe \
    && grep -q 'basins: --out: cannot write nodir/b: No such file or directory; nothing run' oe"
"$S" -b --no-init --shard=2/2 -c "set keep 5 transient 5; sweep omega 1 2 3; sweep transitions" \
    > so 2> /dev/null
ok "sweep transitions on a shard without points says so (it said the neighbours share all)" \
   "grep -q '^none found: only 0 of the 3 points are computed here (a shard' so"
"$S" -b --no-init -c "run 3; export trajectory t.csv extra" > /dev/null 2> oe
ok "export WHAT FILE WORD: the extra word is named (it blamed WHAT)" \
   "grep -q \"export: unexpected argument 'extra' after 'trajectory t.csv'\" oe"
ok "... leaving no temporary behind" "[ -z \"\$(ls -a | grep -e '\\.sd~')\" ]"

echo "1..$n"
exit $fail
