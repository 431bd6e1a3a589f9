#!/bin/sh
# mpi.sh - one batch session over MPI ranks (./configure --with-mpi; issue
# 14 item 3): `mpirun --oversubscribe -np 2` and `-np 3`, one thread a rank,
# and -np 2 with two threads a rank, print the same output and write the
# same sweep, map, basins and export files, byte for byte, as `-j 1` alone; only
# rank 0 prints; a write that fails on rank 0 fails on every rank (with
# -e every rank stops there, none waits for the others); standard input
# is refused with several ranks; Ctrl-C (SIGINT to mpirun, which sends
# SIGTERM to every rank) and a SIGTERM to one rank alone both stop every
# rank at the same command, keeping the finished cells, within mpirun's
# second before SIGKILL.  Skipped without MPI, or without mpirun.  TAP.
set -u
S="$SPURDYN"
. "$(dirname "$0")/features.sh"
need mpi
MPIRUN=${MPIRUN:-$(command -v mpirun 2>/dev/null)}
if [ -z "$MPIRUN" ] || [ ! -x "$MPIRUN" ]; then
    echo "1..0 # SKIP mpirun not found"
    exit 0
fi
# Open MPI refuses root unless told (CI runs as root); shared memory only,
# without the single-copy mechanism that containers often forbid.
if [ "$(id -u)" = 0 ]; then
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    export OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM
fi
OMPI_MCA_btl_vader_single_copy_mechanism=none
export OMPI_MCA_btl_vader_single_copy_mechanism
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }
mpi() { np=$1; shift; timeout 300 "$MPIRUN" --oversubscribe -np "$np" "$S" "$@"; }

# A sweep in both directions (with its transitions) and a map.
cat > job.sd <<'EOF'
set Fm 0.1 xi 0.15 eps 0.2 steps 128
sweep omega 0.5 2.5 41 --both --transient 100 --keep 30 --out sw.sweep
sweep transitions
export sweep sw.dat
map omega 0.8 1.6 9 Fm 0.05 0.15 5 --transient 100 --keep 30 --out m.map
map show impacts
export map m.dat
set omega 2 steps 256 transient 300 keep 100
basins x -2 2 13 v -2 2 13 --out b.basins
export basins b.dat
EOF
FILES="sw.sweep sw.dat m.map m.dat b.basins b.dat"
mkdir j1 && (cd j1 && "$S" -b --no-init -j 1 ../job.sd > out 2> err)
ok "alone, -j 1: the job runs" "[ $? = 0 ] && [ ! -s j1/err ] && [ -s j1/m.map ]"
same() {  # same DIR: its output and files are j1's byte for byte
    cmp -s "$1/out" j1/out || return 1
    for f in $FILES; do cmp -s "$1/$f" "j1/$f" || return 1; done
}
for run in "2 1" "3 1" "2 2"; do
    set -- $run
    d=np$1-j$2
    mkdir "$d"
    (cd "$d" && mpi "$1" -b --no-init -j "$2" ../job.sd > out 2> err)
    r=$?
    ok "mpirun -np $1, $2 thread(s) a rank: succeeds, nothing on stderr" "[ $r = 0 ] && [ ! -s $d/err ]"
    ok "mpirun -np $1, $2 thread(s) a rank: output and files byte for byte those of -j 1" \
       "same $d"
done
ok "only rank 0 prints: one summary line each of the map and the basins" \
   "[ \$(grep -c '^computed [0-9]* cells, reused' np3-j1/out) = 2 ]"

# A failed write on rank 0 fails on every rank: with -e all stop there.
printf '%s\n' 'map omega 0.8 1.2 3 Fm 0.05 0.1 2 --transient 20 --keep 10' \
    'map save no/such/dir/x.map' 'echo after' > wfail.sd
mpi 2 -b --no-init -e wfail.sd > wo 2> we
r=$?
ok "a write failing on rank 0 fails the command on every rank, -e stops them all" \
   "[ $r != 0 ] && [ $r != 124 ] && grep -q 'wfail.sd:2: error: map: cannot write no/such/dir/x.map' we \
    && [ \$(grep -c 'cannot write' we) = 1 ] && ! grep -q after wo"
printf '%s\n' 'map omega 0.8 1.2 3 Fm 0.05 0.1 2 --transient 20 --keep 10' \
    'export map no/such/dir/x.dat' 'map save ok.map' > wgo.sd
mpi 2 -b --no-init wgo.sd > wo 2> we
r=$?
ok "without -e every rank goes on after it, together" \
   "[ $r != 0 ] && [ $r != 124 ] && [ -s ok.map ] && [ \$(grep -c 'error' we) = 1 ]"

# Standard input reaches rank 0 only: refused with several ranks.
mpi 2 -b --no-init < job.sd > io 2> ie
r=$?
ok "commands on standard input are refused with 2 ranks" \
   "[ $r != 0 ] && [ $r != 124 ] && grep -q 'with 2 MPI ranks the commands come from script files' ie"

# Ctrl-C: SIGINT to mpirun, which sends SIGTERM to the ranks and SIGKILL a
# second later; every rank stops in time, rank 0 says what was kept.
printf '%s\n' 'map omega 0.5 2.5 100 Fm 0 0.2 50' 'echo after' > big.sd
waitfile() {  # waitfile FILE: until FILE holds something (at most 60 s)
    k=0
    while [ ! -s "$1" ] && [ $k -lt 600 ]; do sleep 0.1; k=$((k + 1)); done
}
"$MPIRUN" --oversubscribe -np 2 "$S" -b --no-init -j 1 -c 'echo started' big.sd > co 2> ce &
mp=$!
waitfile co
sleep 2
kill -INT $mp
wait $mp
r=$?
ok "Ctrl-C at mpirun: every rank stops, rank 0 reports the kept cells once" \
   "[ $r != 0 ] && [ \$(grep -c 'map: interrupted: kept [0-9]* of 5000 cells, [0-9]* of them computed now' ce) = 1 ]"
ok "no rank was killed, and the script stopped at that command" \
   "! grep -q -i 'signal\\|killed' ce && ! grep -q after co"

# SIGTERM to one rank alone (as a scheduler may send): it tells the other.
"$MPIRUN" --oversubscribe -np 2 "$S" -b --no-init -j 1 -c 'echo started' big.sd > to 2> te &
mp=$!
waitfile to
sleep 2
kids=$(ps -o pid= --ppid $mp 2>/dev/null | tr -d ' ')
one=$(echo "$kids" | tail -n 1)
[ -n "$one" ] && kill -TERM "$one"
wait $mp
r=$?
ok "SIGTERM to one rank: both stop at the map, the finished cells reported" \
   "[ -n '$one' ] && [ $r != 0 ] && grep -q 'map: interrupted: kept [0-9]* of 5000 cells' te \
    && ! grep -q after to"

# The shell escape and the timer (issue 24 item 6) run and print once, on
# rank 0, every rank going on with the outcome; without --allow-shell
# every rank refuses the escape.
mpi 2 -b --no-init -j 1 --allow-shell -c '!echo ran >> shell.log' -c 'timer on' \
    -c 'run 5' -c 'run 5' > so 2> se
r=$?
ok "MPI: !CMD runs once over 2 ranks" "[ $r = 0 ] && [ \$(grep -c '^ran\$' shell.log) = 1 ]"
ok "MPI: timer prints once a command (rank 0)" "[ \$(grep -c '^time: real ' se) = 2 ]"
mpi 2 -b --no-init -j 1 -c '!echo ran >> refused.log' > /dev/null 2> re
r=$?
ok "MPI: without --allow-shell the escape is refused, on every rank, nothing run" \
   "[ $r != 0 ] && [ ! -e refused.log ] \
    && [ \$(grep -c 'system: refused outside the interactive prompt' re) = 1 ]"

echo "1..$n"
exit $fail
