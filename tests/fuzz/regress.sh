#!/bin/sh
# regress.sh - the fuzz harnesses without libFuzzer (TAP): every saved
# input under tests/fuzz/regress/NAME (inputs that once crashed, hung or
# were refused, each fixed) and every seed under tests/fuzz/seeds/NAME goes
# through tests/fuzz/regress-NAME, the same LLVMFuzzerTestOneInput the
# fuzzer drives.  A crash, a sanitizer report (in a sanitizer build) or a
# run over 120 s fails.  The sweep and merge seeds are valid files, replayed
# with SPURDYN_FUZZ_STRICT=1: one that does not load or merge fails, which
# checks that the harness's key recomputation still reaches the points.
: "${SD_SRCDIR:?}" "${SPURDYN:?}"
bin=$(dirname "$SPURDYN")/../tests/fuzz
src=$SD_SRCDIR/tests/fuzz
n=0
status=0
echo "1..8"
run() {  # NAME DIR STRICT
    n=$((n + 1))
    log=tests/fuzz/regress-$1-$n.out
    mkdir -p tests/fuzz
    if [ "$3" = 1 ]; then strict=1; else strict=; fi
    start=$(date +%s)
    SPURDYN_FUZZ_STRICT=$strict timeout 120 "$bin/regress-$1" "$2" > "$log" 2>&1
    rc=$?
    secs=$(( $(date +%s) - start ))
    count=$(tail -n 1 "$log")
    if [ $rc = 0 ] && ! grep -q 'runtime error\|ERROR: AddressSanitizer\|ERROR: LeakSanitizer' "$log"
    then
        echo "ok $n - $1: $2 ($count, ${secs} s)"
        rm -f "$log"
    else
        echo "not ok $n - $1: $2 (exit $rc; log $log)"
        grep -B2 -A12 'runtime error\|ERROR:\|SUMMARY\|SPURDYN_FUZZ_STRICT' "$log" | head -n 40 \
            | sed 's/^/# /'
        tail -n 3 "$log" | sed 's/^/# /'
        status=1
    fi
}
for name in cmd gear sweep merge; do
    run "$name" "$src/regress/$name" 0
    strict=0
    case $name in sweep|merge) strict=1 ;; esac
    run "$name" "$src/seeds/$name" "$strict"
done
exit $status
