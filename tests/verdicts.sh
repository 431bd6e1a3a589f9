#!/bin/sh
# verdicts.sh - verdicts that never claim more than the data (issue 24
# item 4): a run too short to classify says so; `orbit N` reports the
# least period of the orbit it found; a runaway from RK4's step says so and
# names the steps that are stable, and those steps do run; the refinement
# of transitions gives the same lines on one thread and two; lyap --until
# shows its doublings as they end.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }

"$S" -b --no-init -c 'set Fm 0.1 xi 0.15 eps 0.2 omega 1.5; run 5; period' > o 2> e
ok "run 5: 'too few periods', not a motion class" "grep -q '^run: 5 periods .*: too few periods; contact' o"
ok "period after 5 periods: why, and how many more to run" \
   "grep -q '^motion: too few periods (5 < 128, twice the longest period sought: no period up to 2 among them; run 123 more' o"
"$S" -b --no-init -c 'set Fm 0.1 xi 0.15 eps 0.2 omega 1.5 keep 20; run 30; period' > o 2> e
ok "with keep 20, 20 points are enough for a verdict" "grep -q '^motion: [a-z]' o && ! grep -q 'too few' o"

"$S" -b --no-init -c 'set Fm 0.5 omega 1.2 xi 0.05 eps 0.12; run 600; orbit 64' > o 2> e
ok "orbit 64 on a P-1: the orbit found repeats every period, reported as the P-1" \
   "grep -q '^orbit: the orbit found for N = 64 repeats every 1 period: it is a P-1' o && grep -q '^orbit: P-1 (' o && ! grep -q 'P-64' o"
"$S" -b --no-init -c 'set Fm 0.1 xi 0.15 eps 0.2 omega 0.8; run --from-rest; orbit 4' > o 2> e
ok "orbit 4 on a P-2: reported as the P-2" "grep -q '^orbit: P-2 (' o && grep -c '^  point' o | grep -qx 2"

"$S" -b --no-init -c 'set omega 0.001; run 5' > o 2> e
r=$?
need=$(sed -n 's/.*steps >= \([0-9]*\) is stable.*/\1/p' e)
ok "a runaway from RK4's step says so and names the steps (${need:-none})" \
   "[ $r = 1 ] && grep -q 'beyond RK4.s stability limit' e && [ -n \"$need\" ]"
"$S" -b --no-init -c "set omega 0.001 steps ${need:-1}; run 1" > o 2> e
ok "at the steps it names, the same run does not run away" "[ $? = 0 ] && grep -q '^run: 1 periods' o"

"$S" -b --no-init -c 'set Fm 0.1 xi 0.15 eps 0.2 omega 1.5 steps 128; run 300; lyap 50 --until 0.001' > o 2> e
ok "lyap --until shows each doubling as it ends, then the estimate" \
   "[ \$(grep -c '^lyap --until 0.001: [0-9]* periods: lambda1 = .*; doubling\$' o) -ge 1 ] && grep -q '^standard error .* per unit tau' o"

R='set Fm 0.1 xi 0.15 eps 0.2 steps 256; sweep omega 0.8 0.9 11 --transient 200 --keep 50; sweep transitions --refine orbit'
"$S" -b --no-init -j 1 -c "$R" > r1 2>&1
"$S" -b --no-init -j 2 -c "$R" > r2 2>&1
ok "sweep transitions --refine orbit: the same lines on one thread and two" \
   "grep -q 'refined to a bifurcation' r1 && cmp -s r1 r2"
# orbit --check-fd: the central differences of the map beside the
# variational monodromy; on a P-1 with a bounce a period (omega 2) the two
# agree far inside the 1e-4 the message treats as a disagreement.
"$S" -b --no-init -c 'set Fm 0.1 xi 0.15 eps 0.2 omega 2; run 700; orbit 1 --check-fd' > o 2> e
d=$(sed -n 's/^difference: max \([0-9.e+-]*\) (.*/\1/p' o)
ok "orbit --check-fd: variational and differenced monodromy agree (max difference $d)" \
   "grep -q '^monodromy (variational, saltation matrices)' o \
    && grep -q '^monodromy (central differences of the map, step ' o \
    && awk -v d='$d' 'BEGIN { exit !(d != \"\" && d + 0 < 1e-4) }'"
echo "1..$n"
exit $fail
