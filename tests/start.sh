#!/bin/sh
# start.sh - start protocols end to end (MODEL.md 7.5): `start noimpact` is
# the no-impact model's end state; a sweep, a map with --start noimpact
# give every point the run `start noimpact` gives, byte-identical with
# lanes and threads; `save` replays a start; bad starts are refused and
# change nothing.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }
P='set Fm 0.1 xi 0.15 eps 0.2 steps 128 omega 1.3'

# `start noimpact 100` = 100 periods with impacts off from rest, then that
# state at tau 0 under the impact model.
"$S" -b --no-init -c "$P; start noimpact 100; state" > a 2> ae
"$S" -b --no-init -c "$P; set impacts off; run 100 --from-rest; state" > b 2> be
xa=$(awk '/^period 0, tau 0:/ {print $6, $8}' a | tr -d ,)
xb=$(awk '/^period 100,/ {print $6, $8}' b | tr -d ,)
ok "start noimpact: the no-impact model's state after 100 periods ($xb)" \
   "[ -n \"$xa\" ] && [ \"$xa\" = \"$xb\" ] && [ ! -s ae ]"
ok "start noimpact prints what it did" "grep -q \"^start: noimpact: x .* after 100 periods from rest\$\" a"

# A sweep point with --start noimpact is that start and its run: the
# point's x_max (6 digits) is the largest x of the run's kept Poincare
# points.
W='--start noimpact --transient 100 --keep 40'
"$S" -b --no-init -c "$P; sweep omega 1.2 1.4 3 $W; sweep table" > sw 2> swe
"$S" -b --no-init -c "$P; set keep 40; start noimpact 100; run 140; export poincare h.dat" > r 2> re
xs=$(awk '$1 == "1.3" {print $4; exit}' sw)
xr=$(awk '!/^#/ {if (n++ == 0 || $2 > m) m = $2} END {printf "%.6g\n", m}' h.dat)
ok "sweep --start noimpact: the point at omega 1.3 is the run from \`start noimpact\` (x_max $xr)" \
   "[ -n \"$xs\" ] && [ \"$xs\" = \"$xr\" ]"
ok "the sweep names its start policy" "grep -q 'start noimpact, transient 100' sw"

# Byte-identical with lanes and threads, sweeps and maps.
M='map omega 1.1 1.5 5 Fm 0.05 0.15 3 --start noimpact --transient 60 --keep 20'
for opt in "--lanes 0 -j 1" "--lanes 5 -j 2"; do
    tag=$(echo "$opt" | tr -d ' -')
    "$S" -b --no-init $opt -c "$P; sweep omega 0.8 1.6 9 $W --both; sweep save $tag.sweep; $M; map save $tag.map" \
        > "$tag.out" 2>&1
done
ok "--start noimpact: the sweep file is the same with --lanes 5 -j 2" \
   "[ -s lanes0j1.sweep ] && cmp -s lanes0j1.sweep lanes5j2.sweep"
ok "--start noimpact: the map file is the same with --lanes 5 -j 2" \
   "[ -s lanes0j1.map ] && cmp -s lanes0j1.map lanes5j2.map"
ok "a sweep file keeps its start policy" \
   "\"$S\" -b --no-init -c 'sweep load lanes0j1.sweep' | grep -q 'start noimpact'"
ok "--both with --start noimpact computes each point once" \
   "grep -q 'every point starts from the no-impact attractor' lanes0j1.out"

# save replays a start.
"$S" -b --no-init -c "$P; start ramp omega 1.1 2 30; run 20; save s.sd; state" > c 2>&1
"$S" -b --no-init s.sd > d 2>&1
"$S" -b --no-init -c 'source s.sd; state' > d2 2>&1
ok "save writes the start, and the file reproduces the state" \
   "grep -q '^start ramp omega 1.1 2 30\$' s.sd && [ \"\$(grep '^period 20' c)\" = \"\$(grep '^period 20' d2)\" ] && grep -q '^period 20' c"

# Bad starts are refused and leave the trajectory where it was.
for bad in "start" "start bogus" "start noimpact 0" "start state 1" "start ramp z1 21" \
           "start ramp omega 0" "start ramp Fm 0.1 0" "start ramp omega 1 2 3 4" "start rest 5"; do
    "$S" -b --no-init -c "$P; run 3; $bad; state" > o 2> e
    st=$(grep '^period' o)
    ok "'$bad' is refused with a message and changes nothing" \
       "[ -s e ] && grep -q 'start' e && [ \"\$(echo \"$st\" | cut -d, -f1)\" = 'period 3' ]"
done
"$S" -b --no-init -c "$P; sweep omega 1 2 3 --start bogus" > o 2> e
ok "sweep --start bogus is refused" "grep -q 'start' e && [ ! -s o ]"
echo "1..$n"
exit $fail
