#!/bin/sh
# valgrind.sh - a representative batch session under valgrind memcheck
# (`make check-valgrind`; not part of `make check`): a gear file, the mesh
# tables, an impact run with its statistics, the period and the exponent,
# text plots, exports, a sweep on two threads (-j 2) with its transitions
# and file, `save` and a replay of the saved session.  It must end with no
# memcheck error and no definite or possible leak (--error-exitcode=1
# --leak-check=full); tests/valgrind.supp holds the few suppressions, each
# with its reason.  TAP output.
set -u
S="$SPURDYN"
[ -n "${VALGRIND:-}" ] || { echo "1..0 # SKIP valgrind not found by configure"; exit 0; }
. "$(dirname "$0")/features.sh"
supp=$SD_SRCDIR/tests/valgrind.supp
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }

# Small numerics (64 steps a period, short runs): memcheck runs some 30
# times slower, and what is checked is memory, not accuracy.  The sweep has
# 4 chunks of 3 points, so -j 2 really runs two threads.
cat > session.sd <<'EOF'
gear load reference
stiffness --both
meshforce --speeds 1000,3000
export meshforce mesh.csv
set Fm 0.1 xi 0.15 eps 0.2 steps 64
run 60
period
lyap
impacts --list
phase
export trajectory traj.csv
export impacts events.dat
plot phase script phase.gp
sweep omega 0.5 2.5 12 --chunk 3 --transient 20 --keep 10
sweep transitions --refine 0
sweep table
sweep save s.sweep
bifurcation
export sweep sweep.csv
save saved.sd
reset
source saved.sd
state
sweep load s.sweep
EOF

"$VALGRIND" --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,possible \
    --suppressions="$supp" --show-error-list=yes --log-file=vg.log \
    "$S" -b --no-init -j 2 session.sd > out 2> err
r=$?
sed 's/^/# /' vg.log | grep -v '^# ==[0-9]*== *$' | tail -n 40
ok "the session under memcheck exits 0" "[ $r = 0 ]"
ok "no command failed (stderr empty)" "[ ! -s err ]"
ok "memcheck: no errors" "grep -q 'ERROR SUMMARY: 0 errors' vg.log"
ok "memcheck: nothing definitely or possibly lost" \
   "grep -q 'definitely lost: 0 bytes' vg.log && grep -q 'possibly lost: 0 bytes' vg.log \
    || grep -q 'All heap blocks were freed' vg.log"
ok "the session did its work: exports, sweep file, saved session" \
   "[ -s mesh.csv ] && [ -s traj.csv ] && [ -s events.dat ] && [ -s phase.gp ] \
    && [ -s sweep.csv ] && [ -s s.sweep ] && grep -q '^run ' saved.sd"
ok "the sweep computed its 12 points" "grep -q 'computed 12 points' out"
# A worker thread exists only if -j 2 ran two threads; the OpenMP runtime's
# pool is then what the libgomp suppression covers.
if skip_unless openmp "-j 2 started an OpenMP worker (the libgomp suppression was used)"; then
    ok "-j 2 started an OpenMP worker (the libgomp suppression was used)" \
       "grep -q 'used_suppression:.*libgomp-pool-thread-tls' vg.log"
fi
echo "1..$n"
exit $fail
