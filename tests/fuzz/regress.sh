#!/bin/sh
# regress.sh - the fuzz harnesses without libFuzzer (TAP): every saved
# input under tests/fuzz/regress/NAME (inputs that once crashed, hung or
# were refused, each fixed) and every seed under tests/fuzz/seeds/NAME goes
# through tests/fuzz/regress-NAME, the same LLVMFuzzerTestOneInput the
# fuzzer drives.  A crash, a sanitizer report (in a sanitizer build) or a
# run over 120 s fails.  The sweep and merge seeds are valid files, replayed
# with SPURDYN_FUZZ_STRICT=1: one that does not load or merge fails, which
# checks that the harness's key recomputation still reaches the points.
# The file seeds are then replayed mutated by the field mutator
# (SPURDYN_FUZZ_MUTATE, regress-main.c).
: "${SD_SRCDIR:?}" "${SPURDYN:?}"
bin=$(dirname "$SPURDYN")/../tests/fuzz
src=$SD_SRCDIR/tests/fuzz
n=0
status=0
echo "1..18"
run() {  # NAME DIR STRICT [MUTATIONS]
    n=$((n + 1))
    log=tests/fuzz/regress-$1-$n.out
    mkdir -p tests/fuzz
    if [ "$3" = 1 ]; then strict=1; else strict=; fi
    start=$(date +%s)
    SPURDYN_FUZZ_STRICT=$strict SPURDYN_FUZZ_MUTATE=${4:-} timeout 120 "$bin/regress-$1" "$2" \
        > "$log" 2>&1
    rc=$?
    secs=$(( $(date +%s) - start ))
    count=$(tail -n 1 "$log")
    why=
    if [ -n "${4:-}" ] && [ $rc = 0 ]; then
        # The field mutator keeps a file a file: at least a quarter of the
        # mutated inputs load (libFuzzer's byte mutations, keys broken,
        # load a few per cent).
        inputs=${count%% inputs*}
        loaded=$(echo "$count" | sed -n 's/.*, \([0-9]*\) loaded$/\1/p')
        [ $(( (loaded - inputs) * 4 )) -ge $(( inputs * $4 )) ] \
            || why="; only $((loaded - inputs)) of $((inputs * $4)) mutated inputs loaded"
    fi
    if [ $rc = 0 ] && [ -z "$why" ] \
        && ! grep -q 'runtime error\|ERROR: AddressSanitizer\|ERROR: LeakSanitizer' "$log"
    then
        # A directory with no input (regress/gear holds only .keep) tested
        # nothing: a SKIP, not a pass.
        case $count in
            "0 inputs"*) echo "ok $n - $1: $2${4:+ x $4 mutations} # SKIP no saved inputs" ;;
            *) echo "ok $n - $1: $2${4:+ x $4 mutations} ($count, ${secs} s)" ;;
        esac
        rm -f "$log"
    else
        echo "not ok $n - $1: $2${4:+ x $4 mutations} (exit $rc$why; log $log)"
        grep -B2 -A12 'runtime error\|ERROR:\|SUMMARY\|SPURDYN_FUZZ_STRICT' "$log" | head -n 40 \
            | sed 's/^/# /'
        tail -n 3 "$log" | sed 's/^/# /'
        status=1
    fi
}
for name in cmd gear sweep merge map basins session; do
    if [ -d "$src/regress/$name" ]; then
        run "$name" "$src/regress/$name" 0
    else
        n=$((n + 1))
        echo "ok $n - $name: no saved inputs # SKIP none found yet"
    fi
    strict=0
    case $name in sweep|merge|map|basins) strict=1 ;; esac
    run "$name" "$src/seeds/$name" "$strict"
done
# The field mutator and the key repair, 40 mutations of every seed.
for name in sweep map basins merge; do
    run "$name" "$src/seeds/$name" 0 40
done
exit $status
