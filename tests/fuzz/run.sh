#!/bin/sh
# run.sh - `make fuzz`: run libFuzzer harnesses one after the other.
#   run.sh BUILD_FUZZ_DIR SRC_FUZZ_DIR NAME...
# Each tests/fuzz/fuzz-NAME runs in one process on the working corpus
# BUILD/corpus/NAME (created from SRC/seeds/NAME; new inputs the fuzzer
# keeps stay there), with SRC/NAME.dict, for $FUZZ_SECONDS seconds or, when
# $FUZZ_RUNS is set, for that many executions if they end sooner.  Crashes, leaks, timeouts and
# out-of-memory inputs go to BUILD/findings/NAME-*; copy one to
# SRC/regress/NAME/ once it is fixed, so that make check replays it.
# Exit status: 1 if any target found something.  The last stats line of
# each target (execs, exec/s, cov, ft) is echoed as "fuzz NAME: ...".
#
# With $FUZZ_MINIMISE set (make fuzz-long sets it), a run that ended well
# and left the corpus directory with more than twice the files of the
# fuzzer's own corpus is followed by a merge (-merge=1) of that directory
# into a fresh one, which then takes its place: libFuzzer writes every
# smaller input with the features of one it loaded (a REDUCE) as a new
# file and keeps the old one, and with the field mutator of the file
# harnesses that is most of what it writes (fuzz-map: about 1900 a minute,
# a 600 s turn taking the directory from 878 files to 19413, 355 MB, which
# the next turn reads and runs again; merged, 785 files, 8 MB, every
# feature kept).  The merge's executions are not counted (its log is
# BUILD/fuzz-NAME-merge.log); a merge that fails leaves the directory as
# it was.
#
# With $FUZZ_FORK set to N > 1 (make fuzz-long's FUZZ_LONG_JOBS), the
# target runs in libFuzzer's fork mode: N processes fuzz the one corpus at
# once, the parent merging what they find into it.  That mode prints no
# final stats: the executions are the parent's last "#N:" line (the jobs
# still running when the time is up are not counted), and its "cov" is
# another measure than a single process's, so every fork run that ended
# well is followed by the merge above, whose MERGE-OUTER line gives the
# edges and features of the whole corpus in the usual measure.
set -u
build=$1 src=$2
shift 2
secs=${FUZZ_SECONDS:-60}
# A hang: no input takes a second on an idle machine; long.sh, niced beside
# other work, allows more (FUZZ_TIMEOUT=60), as a starved process can wait
# that long for the processor.
tmo=${FUZZ_TIMEOUT:-10}
runs=${FUZZ_RUNS:-}
fork=${FUZZ_FORK:-1}
case $fork in ''|*[!0-9]*) echo "run.sh: FUZZ_FORK must be a number of processes, got '$fork'"; exit 2 ;; esac
forkopt=
[ "$fork" -gt 1 ] && forkopt="-fork=$fork"
status=0
mkdir -p "$build/findings"
for name in "$@"; do
    prog=$build/fuzz-$name
    [ -x "$prog" ] || { echo "run.sh: no $prog"; exit 2; }
    corpus=$build/corpus/$name
    mkdir -p "$corpus"
    if [ -d "$src/seeds/$name" ]; then cp -n "$src/seeds/$name"/* "$corpus"/ 2>/dev/null; fi
    if [ -d "$src/regress/$name" ]; then cp -n "$src/regress/$name"/* "$corpus"/ 2>/dev/null; fi
    limit="-max_total_time=$secs${runs:+ -runs=$runs}"
    dict=
    [ -f "$src/$name.dict" ] && dict="-dict=$src/$name.dict"
    case $name in merge|map|basins) dict="-dict=$src/grid.dict" ;; esac
    # Sweep files are about 3 KB, maps and basins grids up to 30 KB, merges
    # of several shards longer.
    case $name in
        sweep) maxlen=32768 ;;
        map|basins|merge) maxlen=65536 ;;
        *) maxlen=4096 ;;
    esac
    log=$build/fuzz-$name.log
    # -timeout: the command harness stops a command after 100 ms (or
    # $FUZZ_CMD_BUDGET_MS, which it reads itself); 10 s is a hang.
    # -close_fd_mask=3: the program's own output and errors are not wanted.
    echo "fuzz $name: $prog $limit (log $log)"
    "$prog" $limit $forkopt -timeout="$tmo" -rss_limit_mb=2048 -max_len="$maxlen" \
        -close_fd_mask=3 -print_final_stats=1 $dict \
        -artifact_prefix="$build/findings/$name-" "$corpus" > "$log" 2>&1
    rc=$?
    last=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
    echo "fuzz $name: exit $rc: $last"
    grep -E '^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb)' "$log" \
        | sed "s/^/fuzz $name: /"
    if [ $rc != 0 ]; then
        status=1
        grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -n 20
    elif [ -n "${FUZZ_MINIMISE:-}" ]; then
        mem=$(echo "$last" | sed -n 's/.* corp: \([0-9]*\)\/.*/\1/p')
        files=$(ls "$corpus" | wc -l)
        if [ "$fork" -gt 1 ] || { [ -n "$mem" ] && [ "$files" -gt $((2 * mem)) ]; }; then
            new=$corpus.min.$$
            rm -f "$build/fuzz-$name-merge.log"
            rm -rf "$new" && mkdir -p "$new"
            if "$prog" -merge=1 -timeout="$tmo" -rss_limit_mb=2048 -max_len="$maxlen" \
                   -close_fd_mask=3 "$new" "$corpus" > "$build/fuzz-$name-merge.log" 2>&1 \
               && [ -n "$(ls "$new")" ] \
               && mv "$corpus" "$corpus.old.$$" && mv "$new" "$corpus"; then
                rm -rf "$corpus.old.$$"
                echo "fuzz $name: corpus merged from $files files to $(ls "$corpus" | wc -l)"
                sed -n "s/^MERGE-OUTER: \(.* new coverage edges\)/fuzz $name: \1/p" \
                    "$build/fuzz-$name-merge.log"
            else
                [ -d "$corpus" ] || mv "$corpus.old.$$" "$corpus"
                rm -rf "$new"
                echo "fuzz $name: corpus not merged (log $build/fuzz-$name-merge.log)"
            fi
        fi
    fi
done
exit $status
