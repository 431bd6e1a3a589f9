#!/bin/sh
# long.sh - `make fuzz-long`: fuzz every target to a goal of executions,
# in turns, and keep the record in tests/fuzz/STATUS.md.
#   long.sh BUILD_FUZZ_DIR SRC_FUZZ_DIR NAME...
#
# The goal is $FUZZ_LONG_GOAL executions per target (default 10^7),
# counted over every run: STATUS.md holds each target's total so far, so a
# run that is stopped (or a machine that is rebooted) goes on from there,
# and the working corpus BUILD/corpus/NAME (what run.sh uses) keeps what
# the earlier runs found (merged to a minimal set after a turn that left it
# with more than twice the fuzzer's own corpus: run.sh, FUZZ_MINIMISE).
# Each turn gives one target that is short of the
# goal $FUZZ_LONG_TURN seconds (default 900) through run.sh, then writes
# STATUS.md: the executions so far, the edges and features covered at the
# end of the turn, the corpus, the findings (BUILD/findings/NAME-crash-*,
# -leak-, -timeout-, -oom-, each an open finding until it is fixed and
# moved to SRC/regress/NAME; not libFuzzer's slow-unit-* files), the
# seconds spent and the date.  $FUZZ_LONG_HOURS (default 0: none) ends the
# run after that many hours even if some target is short.  An input is a
# hang after $FUZZ_TIMEOUT seconds of wall time (default 60 here, 10 in
# make fuzz): under nice -n 19 beside a build, 10 s of wall time can pass
# without a slice of the processor (the first run found such a "timeout"
# that takes 0.2 s alone; it is kept in tests/fuzz/regress/basins/).
#
# $FUZZ_LONG_JOBS (default 1) is the number of processes a turn fuzzes its
# target with: above 1, libFuzzer's fork mode (run.sh, FUZZ_FORK), so that
# a machine of many cores can bring the slow targets to the goal (fuzz-
# session runs about 15 inputs a second on one core: 10^7 is 180 hours of
# one core, 6 on 32).  A turn's seconds are then counted as that many
# cores' (wall time times the jobs), so that the hours to the goal stay
# hours of one core; its edges and features are those of the merge that
# follows it (run.sh).  Several long.sh runs with disjoint targets may
# share one STATUS.md: each update of it is made under flock(1).
#
# make fuzz-long starts this in the background with nice -n 19; its log is
# BUILD/fuzz-long.log.  Exit status: 1 if any target has open findings.
set -u
# No pathname expansion: the table's fields are split unquoted (row), and
# a field may be '?'.
set -f
build=$1 src=$2
shift 2
goal=${FUZZ_LONG_GOAL:-10000000}
turn=${FUZZ_LONG_TURN:-900}
hours=${FUZZ_LONG_HOURS:-0}
jobs=${FUZZ_LONG_JOBS:-1}
case $jobs in ''|0|*[!0-9]*) echo "long.sh: FUZZ_LONG_JOBS must be a number of processes, got '$jobs'"; exit 2 ;; esac
status_md=$src/STATUS.md
started=$(date +%s)

# The field N (2: executions, 7: seconds) of NAME's row in STATUS.md, 0 if none.
field() {
    [ -f "$status_md" ] || { echo 0; return; }
    v=$(awk -F'|' -v n="$1" -v f="$2" \
        '{ t = $2; gsub(/[ `]/, "", t); if (t == n) { v = $(f + 1); gsub(/[ ,]/, "", v); print v; exit } }' \
        "$status_md")
    echo "${v:-0}"
}

# The targets STATUS.md has rows for, in its order.
known() {
    [ -f "$status_md" ] || return 0
    sed -n 's/^| \([a-z]*\) | [0-9].*/\1/p' "$status_md"
}

# update under a lock (another long.sh may write STATUS.md too): the
# lock is on STATUS.md's directory, which leaves no lock file behind.
locked_update() {
    if command -v flock > /dev/null 2>&1; then
        ( flock 9 && update "$@" ) 9< "$src"
    else
        update "$@"
    fi
}

# STATUS.md with NAME's row replaced (written beside it and renamed).
update() {  # NAME EXECS COV FT CORPUS FINDINGS SECONDS
    tmp=$status_md.tmp.$$
    seen=
    {
        echo "# Fuzzing status"
        echo
        echo "Written by \`make fuzz-long\` (tests/fuzz/long.sh) after each turn of a"
        echo "target; do not edit by hand. Executions and seconds are totals over every"
        echo "run since the table was started; edges (libFuzzer's \`cov\`) and features"
        echo "(\`ft\`) are those of the working corpus at the end of the target's last"
        echo "turn; findings are the crash, leak, timeout and out-of-memory inputs of"
        echo "that build not yet fixed and moved to tests/fuzz/regress/. Goal: $goal"
        echo "executions per target. Build: $(cat "$build/../../config.log" 2>/dev/null \
            | sed -n -e 's/ --no-create --no-recursion//' -e 's/^  \$ .*configure /configure /p' \
            | head -n 1)"
        echo
        echo "The last column is the machine time the goal still needs at the"
        echo "target's mean rate so far (executions / seconds), in hours of one core."
        echo
        echo "| target | executions | edges | features | corpus | findings | seconds | updated | to goal (h) |"
        echo "|---|---|---|---|---|---|---|---|---|"
        # Every target the table has, then those of this run it lacks: a run
        # of some targets keeps the others' rows (their hours to the goal
        # recomputed, as the goal may have changed).
        for t in $(known) $all; do
            case " $seen " in *" $t "*) continue ;; esac
            seen="$seen $t"
            if [ "$t" = "$1" ]; then
                row "$t" "$2" "$3" "$4" "$5" "$6" "$7" "$(date -u +%Y-%m-%dT%H:%MZ)"
            elif [ -f "$status_md" ] && grep -q "^| $t |" "$status_md"; then
                # shellcheck disable=SC2046
                row $(grep "^| $t |" "$status_md" | head -n 1 \
                      | awk -F'|' '{ for (i = 2; i <= 9; i++) { v = $i; gsub(/ /, "", v); printf "%s ", v } }')
            fi
        done
    } > "$tmp" && mv -f "$tmp" "$status_md"
}

# A row of the table: NAME EXECS COV FT CORPUS FINDINGS SECONDS UPDATED, and
# the hours of one core to the goal at EXECS / SECONDS.
row() {
    togo=$(awk -v e="$2" -v s="$7" -v g="$goal" 'BEGIN {
        if (e >= g) print "0"; else if (e > 0 && s > 0) printf "%.1f", (g - e) / (e / s) / 3600; else print "?" }')
    echo "| $1 | $2 | $3 | $4 | $5 | $6 | $7 | $8 | $togo |"
}

# The open findings of target NAME: its crash, leak, timeout and
# out-of-memory inputs.  libFuzzer also writes slow-unit-* files there (an
# input over 10 s), which a loaded machine produces from any input; they
# are kept for a look but are not findings.
findings() {
    ls "$build/findings" 2>/dev/null | grep -c -E "^$1-(crash|leak|timeout|oom)-"
}

all="$*"
open=0
while :; do
    short=
    for name in $all; do
        [ "$(field "$name" 2)" -lt "$goal" ] && short="$short $name"
    done
    [ -z "$short" ] && break
    for name in $short; do
        if [ "$hours" != 0 ] && [ $(( $(date +%s) - started )) -ge $(( hours * 3600 )) ]; then
            echo "long.sh: $hours h reached; short of the goal:$short"
            exit $open
        fi
        before=$(findings "$name")
        t0=$(date +%s)
        FUZZ_SECONDS=$turn FUZZ_RUNS= FUZZ_TIMEOUT=${FUZZ_TIMEOUT:-60} FUZZ_MINIMISE=1 \
            FUZZ_FORK=$jobs sh "$(dirname "$0")/run.sh" "$build" "$src" "$name"
        secs=$(( ($(date +%s) - t0) * jobs ))
        log=$build/fuzz-$name.log
        last=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
        if [ "$jobs" -gt 1 ]; then
            # Fork mode: the parent's count, the merge's coverage.
            ran=$(echo "$last" | sed -n 's/^#\([0-9]*\):.*/\1/p')
            mo=$(sed -n 's/^MERGE-OUTER: .* with \([0-9]*\) new features added; \([0-9]*\) new coverage edges.*/\2 \1/p' \
                 "$build/fuzz-$name-merge.log" 2>/dev/null | tail -n 1)
            cov=${mo% *} ft=${mo#* }
        else
            ran=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
            cov=$(echo "$last" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')
            ft=$(echo "$last" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')
        fi
        corpus=$(ls "$build/corpus/$name" | wc -l)
        found=$(findings "$name")
        [ "$found" -gt 0 ] && open=1
        execs=$(( $(field "$name" 2) + ${ran:-0} ))
        total=$(( $(field "$name" 7) + secs ))
        locked_update "$name" "$execs" "${cov:-?}" "${ft:-?}" "$corpus" "$found" "$total"
        echo "long.sh: $name: +${ran:-0} executions ($execs of $goal), cov ${cov:-?}," \
            "$((found - before)) new findings"
    done
done
echo "long.sh: every target has $goal executions"
exit $open
