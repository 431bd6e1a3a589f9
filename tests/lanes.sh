#!/bin/sh
# lanes.sh - the points of a run in lock-step (issue 22): a sweep (with
# impacts, both ways, exponents), a map and basins with early exits write
# byte-identical files at --lanes 0 (one point at a time), 1, 2, 8 and an
# odd 5, and with -j 1 and -j 2 (and `basins sample` gives the same
# counts), and so does a sweep whose points fail; `spurdyn --version` names the vector code
# and its width; a bad --lanes is refused.  Built without OpenMP, -j 2 runs
# one thread and the comparisons still run.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }

P='set Fm 0.1 xi 0.15 eps 0.2 steps 128'
W='sweep omega 0.5 2.5 41 --both --lyap --transient 100 --keep 30'
M='map omega 0.8 1.6 9 Fm 0.05 0.15 3 --transient 100 --keep 30'
B='basins x -2 2 9 v -2 2 7 --transient 200 --keep 30'

run() {   # run TAG OPTIONS...: the three studies into TAG.*
    tag=$1; shift
    C="$P; $W; sweep save $tag.sweep; $M; map save $tag.map; set omega 2 steps 256; $B"
    "$S" -b --no-init "$@" -c "$C; basins save $tag.basins; basins sample 40 3" > "$tag.out" \
        2> "$tag.err"
}
run l0 -j 1 --lanes 0
r=$?
ok "one point at a time: the three studies run" "[ $r = 0 ] && [ ! -s l0.err ]"
for opt in "-j 1 --lanes 1" "-j 1 --lanes 2" "-j 1 --lanes 8" "-j 1 --lanes 5" \
           "-j 2 --lanes 8" "-j 2 --lanes 5" "-j 2"; do
    tag=$(echo "$opt" | tr -d ' -')
    run "$tag" $opt
    ok "$opt: the sweep file is byte-identical" "[ -s $tag.sweep ] && cmp -s l0.sweep $tag.sweep"
    ok "$opt: the map file is byte-identical" "[ -s $tag.map ] && cmp -s l0.map $tag.map"
    ok "$opt: the basins file is byte-identical" "[ -s $tag.basins ] && cmp -s l0.basins $tag.basins"
    ok "$opt: basins sample labels the same states alike" \
       "grep ' sample ' l0.out > s0 && grep ' sample ' $tag.out > s1 && [ -s s0 ] && cmp -s s0 s1"
done
# Points that fail (a runaway at omega near 0 with few steps) fail alike.
F='set Fm 0.1 xi 0.15 eps 0.2 steps 64; sweep omega 0.001 0.05 9 --start fixed --transient 20 --keep 10'
"$S" -b --no-init --lanes 0 -c "$F; sweep save f0.sweep" > /dev/null 2>&1
"$S" -b --no-init --lanes 3 -j 2 -c "$F; sweep save f3.sweep" > f3.out 2>&1
ok "failing points: the same file with lanes, and some points did fail" \
   "[ -s f0.sweep ] && cmp -s f0.sweep f3.sweep && grep -q 'failed [1-9]' f3.out"
ok "the basins' cells exited early (the lanes' early path ran)" \
   "grep -Eq 'of the cells exited early\$' l0.out && ! grep -q ' 0 of the cells exited early' l0.out"
"$S" --version > v 2>&1
ok "--version names the vector code and its width" \
   "grep -Eq '^Lanes: (avx512f|avx2|sse2|generic) vector code, [248] doubles a vector; [0-9]+ points per thread by default\$' v"
"$S" -b --no-init --lanes -1 -c 'show omega' > o 2> e
r=$?
ok "--lanes -1 is refused with exit status 2" "[ $r = 2 ] && grep -q 'lanes must be an integer in \\[0, 1024\\]' e"
"$S" -b --no-init --lanes 2000 -c 'show omega' > o 2> e
r=$?
ok "--lanes 2000 is refused" "[ $r = 2 ] && [ ! -s o ]"
echo "1..$n"
exit $fail
