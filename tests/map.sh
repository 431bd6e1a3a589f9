#!/bin/sh
# map.sh - two-parameter maps (issue 14 item 1): the acceptance run
# `map omega 0.8 1.6 9 Fm 0.05 0.15 5` prints a heat map with a legend and
# `export map` writes its 45 rows; -j 1, -j 2 and two shards run as
# separate processes and joined by `spurdyn merge` give byte-identical map
# files and exports; extending N1 on the same step computes only the new
# cells; a map's cells are the points of the sweep of P1 at each P2 value
# (a sweep after the map computes nothing); every `map show` view; load,
# compare, plot script; merge refusals; Ctrl-C keeps the finished cells.
# Built without OpenMP, -j 2 runs one thread and the thread comparison
# still runs (the same single-threaded result).  TAP output.
set -u
S="$SPURDYN"
. "$(dirname "$0")/features.sh"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }

M='map omega 0.8 1.6 9 Fm 0.05 0.15 5'

# The acceptance map at the default parameters, one thread.
"$S" -b --no-init -j 1 -c "$M; map save j1.map; export map j1.dat" > o1 2> e1
r=$?
ok "the map runs" "[ $r = 0 ] && [ ! -s e1 ]"
ok "it prints a heat map: a row per Fm value, framed, with the omega range below" \
   "[ \$(grep -c '^ *[0-9.]* | \\([^ ] \\)\\{9\\}|\$' o1) = 5 ] && grep -q '^ *0.15 |' o1 \
    && grep -q '^ *0.05 |' o1 && grep -q '^ *+-\\{19\\}+\$' o1 && grep -q '0.8 *1.6  omega\$' o1"
ok "and a legend that counts all 45 cells" \
   "grep -q '^legend (45 of 45 cells):' o1 \
    && [ \$(sed -n '/^legend/,/^computed/p' o1 | sed -n 's/.*(\\([0-9]*\\))\$/\\1/p' \
         | awk '{ s += \$1 } END { print s }') = 45 ]"
ok "no colour codes when the output is not a terminal" "! LC_ALL=C grep -q '[^ -~]' o1"
ok "it computed every cell" "grep -q '^computed 45 cells, reused 0 from the cache' o1"
ok "export map writes 45 rows" "[ \$(grep -vc '^#' j1.dat) = 45 ]"
ok "each row is omega, Fm and the cell's numbers, omega fastest" \
   "grep -v '^#' j1.dat | awk 'NR == 1 && (\$1 != 0.8 || \$2 != 0.05) { exit 1 }
        NR == 10 && (\$1 != 0.8 || \$2 != 0.075) { exit 1 } END { exit NR != 45 }'"

# Two threads; two shards as separate processes at once, merged.
"$S" -b --no-init -j 2 -c "$M; map save j2.map; export map j2.dat" > o2 2> e2
ok "-j 2: the same map file byte for byte" "[ $? = 0 ] && cmp -s j1.map j2.map"
ok "-j 2: the same export" "cmp -s j1.dat j2.dat"
"$S" -b --no-init -j 1 --shard 1/2 -c "$M --out s1.map" > so1 2> se1 &
p1=$!
"$S" -b --no-init -j 1 --shard 2/2 -c "$M" > so2 2> se2 &
p2=$!
wait $p1; r1=$?
wait $p2; r2=$?
ok "both shards succeed" "[ $r1 = 0 ] && [ $r2 = 0 ] && [ ! -s se1 ] && [ ! -s se2 ]"
s2=$(ls map-omega-Fm-*-2of2.map 2>/dev/null | head -n 1)
ok "shard 2 writes the default name map-P1-P2-KEY-2of2.map" "[ -n '$s2' ] && [ -s '$s2' ]"
c1=$(sed -n 's/^shard 1\/2: \([0-9]*\) of 45 cells.*/\1/p' so1)
c2=$(sed -n 's/^shard 2\/2: \([0-9]*\) of 45 cells.*/\1/p' so2)
ok "the shards split the 45 cells ($c1 + $c2)" \
   "[ \$(( ${c1:-0} + ${c2:-0} )) = 45 ] && [ ${c1:-0} -gt 0 ] && [ ${c2:-0} -gt 0 ]"
ok "a shard's heat map leaves the other shard's cells blank" \
   "grep -q 'blank: not computed, another shard' so1"
"$S" merge -o merged.map "$s2" s1.map 2> em
ok "merge joins the map shards (in any order)" "[ $? = 0 ] && [ ! -s em ]"
"$S" merge "$s2" s1.map > /dev/full 2> em
ok "merge to a full standard output: exit 1, the reason the write or flush gave" \
   "[ $? = 1 ] && grep -q '^spurdyn merge: standard output: .*No space left on device\$' em" \
   || sed 's/^/# /' em
ok "the merged file is byte for byte the -j 1 map" "cmp -s merged.map j1.map"
"$S" -b --no-init -c "map load merged.map; export map merged.dat; map compare j2.map" > ol 2> el
ok "load and compare: identical bit for bit" \
   "[ $? = 0 ] && grep -q '^loaded merged.map: 45 of 45 cells\$' ol \
    && grep -q 'identical to the current map, bit for bit (45 cells)' ol"
ok "the loaded map exports the same rows" "cmp -s merged.dat j1.dat"

# Merge refusals.
"$S" merge s1.map s1.map > /dev/null 2> em
ok "merge refuses a repeated shard" "[ $? = 1 ] && grep -q 'repeats shard 1/2' em"
"$S" merge s1.map > /dev/null 2> em
ok "merge refuses a missing shard, naming it" \
   "[ $? = 1 ] && grep -q '1 shard missing: 2/2' em && ! grep -q 'first' em"
"$S" merge j1.map s1.map > /dev/null 2> em
ok "merge refuses a whole map" "[ $? = 1 ] && grep -q 'file 1 is a whole map' em"
"$S" -b --no-init --shard 2/2 -c "set xi 0.1; $M --out other.map" > /dev/null 2>&1
"$S" merge s1.map other.map > /dev/null 2> em
ok "merge refuses a shard of another map" "[ $? = 1 ] && grep -q 'file 2 is another map' em"
awk '/^key / && ++k == 3 { $2 = "0123456789abcdef" } { print }' j1.map > edited.map
"$S" -b --no-init -c "map load edited.map" > /dev/null 2> em
ok "load refuses an edited row, naming it" \
   "[ $? = 1 ] && grep -q 'map load: edited.map: row 2: the sweep key 0123456789abcdef does not match' em"

head -c 3000 j1.map > cut.map
"$S" -b --no-init -c "map load cut.map" > /dev/null 2> em
ok "load refuses a truncated file, naming the row" "[ $? = 1 ] && grep -q 'map load: cut.map: row 1: line' em"
(sed -n '1,4p' j1.map; echo "range2 0.05 0.15 400000"; echo "shard 0 0"; echo "rows 400000"
 sed -n '8,$p' j1.map) > many.map
"$S" -b --no-init -c "map load many.map" > /dev/null 2> em
ok "a header promising 400000 rows fails at the first missing one" \
   "[ $? = 1 ] && grep -q 'map load: many.map: row 6: not a spurdyn sweep file' em"
# The header's lines come in any order, each once: a rows line before
# range2 is checked against it when the header is complete (it read 0 rows
# and crashed, found by fuzz-map), a repeated line is refused.
(sed -n '1,2p' j1.map; echo "rows 0"; sed -n '3,6p' j1.map; sed -n '8,$p' j1.map) > zero.map
"$S" -b --no-init -c "map load zero.map" > /dev/null 2> em
ok "load refuses a map of 0 rows before it reads one" \
   "[ $? = 1 ] && grep -q \"map load: zero.map: line 3: bad map header line 'rows 0'\" em"
(sed -n '1,2p' j1.map; echo "rows 2"; sed -n '3,6p' j1.map; sed -n '8,$p' j1.map) > early.map
"$S" -b --no-init -c "map load early.map" > /dev/null 2> em
ok "load refuses a rows line that is not range2's, whatever its place" \
   "[ $? = 1 ] && grep -q \"map load: early.map: line 7: the header's rows (2) are not range2's 5\" em"
(sed -n '1,3p' j1.map; sed -n '3,$p' j1.map) > twice.map
"$S" -b --no-init -c "map load twice.map" > /dev/null 2> em
ok "load refuses a repeated header line" \
   "[ $? = 1 ] && grep -q \"map load: twice.map: line 4: bad map header line 'key \" em"

# Extending N1 on the same step: only the new cells (2 columns x 5 rows).
"$S" -b --no-init -c "map load j1.map; map omega 0.8 1.8 11 Fm 0.05 0.15 5; export map ext.dat" \
    > ox 2> ex
ok "extending N1 from 9 to 11 computes the 10 new cells only" \
   "[ $? = 0 ] && grep -q '^computed 10 cells, reused 45 from the cache' ox"
grep -v '^#' j1.dat | sort > a.rows
grep -v '^#' ext.dat | sort > b.rows
ok "and the 45 old cells are unchanged" "[ \$(comm -23 a.rows b.rows | wc -l) = 0 ]"
"$S" -b --no-init -c "map load j1.map; map omega 0.8 1.6 9 Fm 0.05 0.175 6" > ox 2> ex
ok "extending N2 computes the new row only" \
   "[ $? = 0 ] && grep -q '^computed 9 cells, reused 45 from the cache' ox"

# A map's row is a sweep: after the map, the sweep of omega at Fm 0.1
# with the same protocol finds every point in the cache.
"$S" -b --no-init -c "map load j1.map; set Fm 0.1; sweep omega 0.8 1.6 9" > os 2> es
ok "the sweep of a map's row computes nothing" \
   "[ $? = 0 ] && grep -q '^computed 0 points, reused 9 from the cache' os"

# Every view; each cell keeps one symbol; plot script.
"$S" -b --no-init -c "map load j1.map; map show lyap; map show impacts; map show force; \
map show contacts; map show motion; map show sizes" > ov 2> ev
r=$?
ok "the five views print" "[ \$(grep -c '^cells show ' ov) = 6 ] && grep -q '^cells show force' ov"
ok "an unknown view is refused" "[ $r = 1 ] && grep -q \"map show: unknown word 'sizes' (choose motion\" ev"
ok "impacts: the legend names the sides" "grep -q '^  [-dkb] .*impacts' ov"
ok "force: eight bins at most, 0 the lowest" \
   "[ \$(grep -c '^  [0-7] peak force ' ov) -le 8 ] && grep -q '^  0 peak force ' ov"
"$S" -b --no-init -c "map load j1.map; map show contacts; plot map script -" > op 2> ep
rp=$?   # (not $? in the check: the function definition below resets it)
cellrows() { awk '/^\$c[0-9]+ << EOD/ { f = 1; next } /^EOD/ { f = 0 } f && NF' "$1" | wc -l; }
ok "plot map script: a box per cell coloured by class, the classes in the key" \
   "[ $rp = 0 ] && grep -q 'with boxxyerror .* fc rgb \"#[0-9A-Fa-f]*\" .*title \"' op \
    && grep -q '^set key outside' op && [ \$(cellrows op) = 45 ]"
GP=${GNUPLOT:-gnuplot}
if command -v "$GP" > /dev/null 2>&1 && "$GP" -e 'set terminal pngcairo' < /dev/null > /dev/null 2>&1; then
    "$S" -b --no-init -c "map load j1.map; plot map to m.png; plot map to m.svg" > /dev/null 2> ep
    ok "plot map to FILE.png and .svg" "[ $? = 0 ] && [ -s m.png ] && [ -s m.svg ] && [ ! -s ep ]"
    # gnuplot's svg terminal cannot measure text and sizes a key's line as
    # 1.5 em against pngcairo's 1.14: a key laid out by pngcairo's sizes
    # was too tall for the SVG, gnuplot split it into columns too wide for
    # the canvas and refused the figure (900x400 and 1200x500 did).
    "$S" -b --no-init -c "map load j1.map; plot map to w1.svg --size 900x400; \
plot map to w2.svg --size 1200x500; plot map to w3.svg --size 400x300; plot map to w4.svg --size 700x350; \
plot map to w1.png --size 900x400; plot map to w2.png --size 1200x500" > /dev/null 2> ep
    ok "plot map to SVG and PNG, wide and small: the key fits, no refused figure" \
       "[ $? = 0 ] && [ -s w1.svg ] && [ -s w2.svg ] && [ -s w3.svg ] && [ -s w4.svg ] && [ -s w1.png ] && [ ! -s ep ]" \
        || sed 's/^/# /' ep
else
    n=$((n + 1)); echo "ok $n - plot map to FILE.png and .svg # SKIP gnuplot with pngcairo not found"
    n=$((n + 1)); echo "ok $n - plot map to SVG and PNG, wide and small # SKIP gnuplot with pngcairo not found"
fi

# Colour on a terminal (util-linux script(1) gives one), none with NO_COLOR.
if script -qc true /dev/null < /dev/null > /dev/null 2>&1; then
    esc=$(printf '\033')
    TERM=xterm-256color script -qc "\"$S\" --no-init -c 'map load j1.map'" /dev/null \
        < /dev/null > tty.out 2>&1
    ok "on a terminal the cells have coloured backgrounds" "grep -q \"\${esc}\\[48;5;\" tty.out"
    NO_COLOR=1 TERM=xterm-256color script -qc "\"$S\" --no-init -c 'map load j1.map'" \
        /dev/null < /dev/null > tty2.out 2>&1
    ok "NO_COLOR: letters only" "grep -q '^ *0.15 |' tty2.out && ! grep -q \"\${esc}\\[48\" tty2.out"
else
    n=$((n + 1)); echo "ok $n - the heat map in colour on a terminal # SKIP no script(1)"
    n=$((n + 1)); echo "ok $n - NO_COLOR: letters only # SKIP no script(1)"
fi

# Errors change nothing.
"$S" -b --no-init -c "map omega 0.8 1.6 9 omega 0.05 0.15 5" > /dev/null 2> ee
ok "the same parameter twice is refused" "[ $? = 1 ] && grep -q 'the two parameters must differ' ee"
"$S" -b --no-init -c "map omega 0.8 1.6 9 Fm 0.15 0.05 5" > /dev/null 2> ee
ok "a reversed P2 range is refused, naming P2" \
   "[ $? = 1 ] && grep -q 'map: Fm (the second parameter): FROM must be below TO' ee"
"$S" -b --no-init -c "map omega 1 2 3 impacts 0 1 2" > /dev/null 2> ee
ok "a P2 that is no number is named so (it read 'FROM must be below TO, got 0 and 0')" \
   "[ $? = 1 ] && grep -q 'map: impacts (the second parameter) is not a number' ee"
"$S" -b --no-init -c "map omega 1.6 0.8 9 Fm 0.05 0.15 5" > /dev/null 2> ee
ok "a reversed P1 range is refused, naming P1 and its values" \
   "[ $? = 1 ] && grep -q 'map: omega: FROM must be below TO, got 1.6 and 0.8\$' ee"
sed 's/^param2 .*/param2 foo/' j1.map > p2.map
"$S" -b --no-init -c "map load p2.map" > /dev/null 2> ee
ok "a map file's unknown param2 names its line" \
   "[ $? = 1 ] && grep -q \"map load: p2.map: line [0-9]*: unknown parameter 'foo'\" ee"
"$S" -b --no-init -c "map show motion" > /dev/null 2> ee
ok "map show without a map says what to run" "[ $? = 1 ] && grep -q 'no map yet' ee"

# The locus of continue2 over a map in its two parameters (issue 21 item 5):
# the stand-in's P-1 doubles at omega 0.6891; its locus in Fm drawn over a
# small map in (omega, Fm), in the script, the PNG and the terminal view.
loc="set Fm 0.1 xi 0.15 eps 0.2 mesh_stiffness square omega 0.686; run 300 --from-rest; \
orbit 1; continue omega 0.692; continue2 pd Fm 0.101 --max 4; \
map omega 0.686 0.692 7 Fm 0.1 0.101 3 --transient 50 --keep 20"
"$S" -b --no-init -c "$loc; plot map --loci script -" > ol 2> el
ok "plot map --loci: the locus as a line over the cells, with its key" \
   "[ $? = 0 ] && grep -q '^\$d1 << EOD' ol && grep -q 'd1 using 1:2 with lines lw 2.5' ol \
    && grep -q 'PD, P-1 (locus 1)' ol && [ \$(sed -n '/^\$d1 << EOD/,/^EOD/p' ol | wc -l) = 6 ]"
ok "the terminal map marks the locus's cells and names it" \
   "grep -q '^ *0.1 |.*\*' ol && grep -q '^  \* locus 1: the period doubling of the P-1' ol"
if command -v "$GP" > /dev/null 2>&1 && "$GP" -e 'set terminal pngcairo' < /dev/null > /dev/null 2>&1; then
    "$S" -b --no-init -c "$loc; plot map --loci to l.png" > olp 2> elp
    ok "plot map --loci to FILE.png" \
       "[ $? = 0 ] && [ -s l.png ] && grep -q '^wrote l.png (.*1 curve' olp && [ ! -s elp ]"
else
    n=$((n + 1)); echo "ok $n - plot map --loci to FILE.png # SKIP gnuplot with pngcairo not found"
fi
"$S" -b --no-init -c "$loc; sweep omega 0.686 0.692 4 --transient 50 --keep 20; \
plot bifurcation --branches script -" > ob 2> eb
ok "plot bifurcation --branches: a line where the locus crosses the sweep's Fm" \
   "[ $? = 0 ] && grep -q 'loci of continue2' ob"
"$S" -b --no-init -c "map load j1.map; plot map --loci script -" > /dev/null 2> el2
ok "plot map --loci without a locus in the map's parameters says what to run" \
   "[ $? = 1 ] && grep -q 'plot: --loci: no locus in (omega, Fm) yet: .continue2' el2"
"$S" -b --no-init -c "continue2 pd Fm 0.2" > /dev/null 2> el3
ok "continue2 without a located bifurcation says what to run" \
   "[ $? = 1 ] && grep -q 'continue2: no period doubling located on any branch yet' el3"
"$S" -b --no-init -c "continue2 hopf Fm 0.2" > /dev/null 2> el4
ok "continue2 of an unknown kind is refused" \
   "[ $? = 1 ] && grep -q \"continue2: follows pd, fold or grazing (got 'hopf')\" el4"

# Ctrl-C keeps the finished cells and says how many.
"$S" -b --no-init -c "map omega 0.5 2.5 200 Fm 0 0.2 100" > ci 2> ce &
pid=$!
wait_cpu $pid 2
kill -INT $pid
wait $pid
r=$?
ok "an interrupted map fails with the count of kept cells" \
   "[ $r = 1 ] && grep -q 'map: interrupted: kept [0-9]* of 20000 cells' ce"

echo "1..$n"
exit $fail
