#!/bin/sh
# basins.sh - basins of attraction (issue 14 item 2): at a point of the
# reference model with impacts where a P-1 and a P-3 coexist (Fm 0.1, xi
# 0.15, eps 0.2, omega 2: `sweep omega 0.5 2.5 41 --both` finds up and down
# apart over 1.75..2.1), `basins x -2 2 21 v -2 2 21` reports both with a
# heat map and their fractions, and 300 random initial states integrated in
# full (`basins sample`) agree with them within 3 standard deviations of
# the difference (binomial for the sample, the grid taken as a sample of its
# cells: doc/MODEL.md 7.3); -j 1, -j 2 and two merged shards give
# byte-identical files and exports; save, load, compare; extending the grid
# on the same steps computes only the new cells; the plot script; errors;
# Ctrl-C keeps the finished cells.  Coarse numerics (256 steps, 300 + 100
# periods) keep it to seconds.  TAP output.
set -u
. "$(dirname "$0")/features.sh"
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }

P='set Fm 0.1 xi 0.15 eps 0.2 omega 2 steps 256'
B='basins x -2 2 21 v -2 2 21 --transient 300 --keep 100'

"$S" -b --no-init -j 1 -c "$P; $B; basins save j1.basins; export basins j1.dat; basins sample 300" \
    > o1 2> e1
r=$?
ok "basins runs" "[ $r = 0 ] && [ ! -s e1 ]"
ok "it prints a heat map: a row per v0 value, framed, the x0 range below" \
   "[ \$(grep -c '^ *-\\{0,1\\}[0-9.]* | \\([A-Z] \\)\\{21\\}|\$' o1) = 21 ] && grep -q '^ *2 |' o1 \
    && grep -q '^ *-2 |' o1 && grep -q '^ *+-\\{43\\}+\$' o1 && grep -q ' -2 *2  x0\$' o1"
ok "both coexisting attractors are listed: A P-1 and B P-3" \
   "grep -q '^  A P-1  *0\\.[0-9]* ([0-9]* cells, [0-9]* early)  x ' o1 \
    && grep -q '^  B P-3  *0\\.[0-9]* ([0-9]* cells, [0-9]* early)  x ' o1"
ok "the attractors' cells add up to the 441 cells" \
   "grep -q '^attractors (441 of 441 cells):' o1 \
    && [ \$(sed -n '/^attractors/,/^computed/p' o1 | sed -n 's/.* (\\([0-9]*\\) cells\\{0,1\\}[,)].*/\\1/p' \
         | awk '{ s += \$1 } END { print s }') = 441 ]"
ok "most cells exit early" \
   "grep -q '^computed 441 cells, reused 0 from the cache; [0-9]* of the cells exited early\$' o1 \
    && [ \$(sed -n 's/^computed 441 cells.*; \\([0-9]*\\) of the cells exited early\$/\\1/p' o1) -gt 300 ]"
# Acceptance: the random states' fractions within 3 sd of the grid's.
ok "300 random initial states: P-1 and P-3 within 3 sd of the grid's fractions" \
   "grep -q '^basins sample: 300 random initial states over x0 -2..2, v0 -2..2 (seed 1)' o1 \
    && awk '/^  A P-1 .*sample/ || /^  B P-3 .*sample/ { k++; s = \$NF; sub(/\\(/, \"\", \$(NF-1));
            if (\$(NF-1) + 0 > 3) bad = 1 } END { exit bad || k != 2 }' o1"
ok "export basins writes 441 rows, x0 fastest, the attractor as the tag" \
   "[ \$(grep -vc '^#' j1.dat) = 441 ] && grep -v '^#' j1.dat | awk 'NR == 1 && (\$1 != -2 || \$2 != -2) { exit 1 }
        NR == 22 && (\$1 != -2 || \$2 != -1.8) { exit 1 } END { exit NR != 441 }' \
    && grep -v '^#' j1.dat | grep -q ' A_P-1\$' && grep -v '^#' j1.dat | grep -q ' B_P-3\$'"

# Two threads; two shards as separate processes, merged.
"$S" -b --no-init -j 2 -c "$P; $B; basins save j2.basins; export basins j2.dat" > o2 2> e2
ok "-j 2: the same basins file byte for byte" "[ $? = 0 ] && cmp -s j1.basins j2.basins"
ok "-j 2: the same export" "cmp -s j1.dat j2.dat"
"$S" -b --no-init -j 1 --shard 1/2 -c "$P; $B --out s1.basins" > so1 2> se1 &
p1=$!
"$S" -b --no-init -j 1 --shard 2/2 -c "$P; $B" > so2 2> se2 &
p2=$!
wait $p1; r1=$?
wait $p2; r2=$?
ok "both shards succeed" "[ $r1 = 0 ] && [ $r2 = 0 ] && [ ! -s se1 ] && [ ! -s se2 ]"
s2=$(ls basins-*-2of2.basins 2>/dev/null | head -n 1)
ok "shard 2 writes the default name basins-KEY-2of2.basins" "[ -n '$s2' ] && [ -s '$s2' ]"
c1=$(sed -n 's/^shard 1\/2: \([0-9]*\) of 441 cells.*/\1/p' so1)
c2=$(sed -n 's/^shard 2\/2: \([0-9]*\) of 441 cells.*/\1/p' so2)
ok "the shards split the 441 cells ($c1 + $c2)" \
   "[ \$(( ${c1:-0} + ${c2:-0} )) = 441 ] && [ ${c1:-0} -gt 0 ] && [ ${c2:-0} -gt 0 ]"
"$S" merge -o merged.basins "$s2" s1.basins 2> em
ok "merge joins the basins shards (in any order)" "[ $? = 0 ] && [ ! -s em ]"
ok "the merged file is byte for byte the -j 1 grid" "cmp -s merged.basins j1.basins"
"$S" -b --no-init -c "$P; basins load merged.basins; export basins merged.dat; basins compare j2.basins" \
    > ol 2> el
ok "load and compare: identical bit for bit" \
   "[ $? = 0 ] && grep -q '^loaded merged.basins: 441 of 441 cells\$' ol \
    && grep -q 'identical to the current grid, bit for bit (441 cells)' ol"
ok "the loaded grid exports the same rows" "cmp -s merged.dat j1.dat"
"$S" merge s1.basins s1.basins > /dev/null 2> em
ok "merge refuses a repeated shard" "[ $? = 1 ] && grep -q 'repeats shard 1/2' em"
"$S" merge j1.basins s1.basins > /dev/null 2> em
ok "merge refuses a whole grid" "[ $? = 1 ] && grep -q 'file 1 is a whole basins grid' em"
"$S" -b --no-init --shard 2/2 -c "$P; set xi 0.16; $B --out other.basins" > /dev/null 2>&1
"$S" merge s1.basins other.basins > /dev/null 2> em
ok "merge refuses a shard of another grid" \
   "[ $? = 1 ] && grep -q 'file 2 is another basins grid: .* with other parameters' em"
awk '/^refs / { $3 = "0123456789abcdef" } { print }' j1.basins > edited.basins
"$S" -b --no-init -c "basins load edited.basins" > /dev/null 2> em
ok "load refuses references that do not follow from the cells" \
   "[ $? = 1 ] && grep -q 'do not follow from the coarse cells' em"
awk '/^early / { $2 = 0 } { print }' j1.basins > noearly.basins
"$S" -b --no-init -c "basins load noearly.basins" > /dev/null 2> em
ok "load refuses early-exited cells in a grid without early exit" \
   "[ $? = 1 ] && grep -q 'stopped early where no early exit was possible' em"
# A cell's period is checked against the classifier's range and against
# its own Poincare points (fuzz-basins: a period of 2^31 - 1 over its
# points made the early exit's references ask for 32 GB, and would have
# read past the points).
awk '!done && /^pt / && $4 == 1 { $7 = 2147483647; done = 1 } { print }' j1.basins > bigper.basins
"$S" -b --no-init -c "basins load bigper.basins" > /dev/null 2> em
ok "load refuses a period outside the classifier's range" \
   "[ $? = 1 ] && grep -q 'bad point line: a period outside \[0, 64\]' em"
awk '!done && /^pt / && $4 == 1 { $7 = $(NF - 1) + 1; done = 1 } { print }' j1.basins \
    > fewpc.basins
"$S" -b --no-init -c "basins load fewpc.basins" > /dev/null 2> em
ok "load refuses a period longer than the cell's Poincare points" \
   "[ $? = 1 ] && grep -q 'cell 1 of row 1: period 2 with 1 Poincare points' em"

# Extending the grid on the same step: a column more (x0 to 2.2), no new
# first-pass cell, so only its 21 cells.
"$S" -b --no-init -c "$P; basins load j1.basins; basins x -2 2.2 22 v -2 2 21 --transient 300 \
--keep 100; export basins ext.dat" > ox 2> ex
ok "a column more computes its 21 cells only" \
   "[ $? = 0 ] && grep -q '^computed 21 cells, reused 441 from the cache; ' ox"
grep -v '^#' j1.dat | sort > a.rows
grep -v '^#' ext.dat | sort > b.rows
ok "and the 441 old cells are unchanged" "[ \$(comm -23 a.rows b.rows | wc -l) = 0 ]"

# The plot script: boxes coloured by attractor, the letters in the key (a
# block of boxes per attractor, one row per cell: 441 rows in all).
"$S" -b --no-init -c "basins load j1.basins; plot basins script -" > op 2> ep
rp=$?   # (not $? in the check: the function definition below resets it)
cellrows() { awk '/^\$c[0-9]+ << EOD/ { f = 1; next } /^EOD/ { f = 0 } f && NF' "$1" | wc -l; }
ok "plot basins script: a box per cell, the attractors in the key" \
   "[ $rp = 0 ] && grep -q 'with boxxyerror .*title \"A P-1\"' op && [ \$(cellrows op) = 441 ]"
xbar="x$(printf '\314\204')"
ok "plot basins: the axes typeset (x-bar_0 and its derivative), the parameters in the title" \
   "grep -qF 'set xlabel \"initial displacement {/:Italic $xbar}_0\"' op \
    && grep -qF 'set ylabel \"initial velocity ~{/:Italic $xbar}' op && grep -q '^set title \".*{/:Italic F}_m = ' op"

# The unconverged cells are one "unresolved" class, not an attractor each
# (at omega 2 with a short transient, 109 cells of the grid; before, they
# were two attractors of 24 and 85 cells, whose boxes did not hold each
# other's points).
"$S" -b --no-init -c "set omega 2 steps 256; basins x -2 2 21 v -2 2 21 --transient 200 --keep 30" > ou 2> eu
ok "one unresolved class in basins" \
   "[ $? = 0 ] && [ \$(grep -c '^  [A-Za-z] unresolved ' ou) = 1 ] && grep -q '^  [A-Za-z] unresolved  *[0-9.]* (109 cells' ou"

# Errors change nothing.
"$S" -b --no-init -c "basins v -2 2 21 x -2 2 21" > /dev/null 2> ee
ok "the axes in the wrong order are refused" \
   "[ $? = 1 ] && grep -q \"basins: expected x0 (or x) for the first axis, got 'v'\" ee"
"$S" -b --no-init -c "basins x 2 -2 21 v -2 2 21" > /dev/null 2> ee
# Named, with its values, and no advice of an option basins lacks (--down).
ok "a reversed range is refused" "[ $? = 1 ] && grep -q 'basins: x0: FROM must be below TO, got 2 and -2\$' ee"
"$S" -b --no-init -c "basins; basins sample 10" > /dev/null 2> ee
ok "basins and basins sample without a grid say what to run" \
   "[ $? = 1 ] && [ \$(grep -c 'no basins yet: run' ee) = 2 ]"

# Ctrl-C keeps the finished cells and says how many.
# The signal must reach the grid, not the `set` before it (which builds the
# contact tables: a fraction of a second of CPU, and a Ctrl-C there ends the
# line); the grid takes minutes of CPU, so it is sent after 3 s of CPU.
"$S" -b --no-init -c "$P; basins x -2 2 300 v -2 2 300 --no-early" > ci 2> ce &
pid=$!
wait_cpu $pid 3
kill -INT $pid
wait $pid
r=$?
ok "an interrupted grid fails with the count of kept cells" \
   "[ $r = 1 ] && grep -q 'basins: interrupted: kept [0-9]* of 90000 cells' ce"

echo "1..$n"
exit $fail
