#!/bin/sh
# examples.sh - every shipped example in data/examples, and the paper's
# figure file data/paper/figures.sd, runs to the end without an error (in a
# scratch directory; the figure files need gnuplot).
set -u
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
n=0; fail=0
for ex in "${SD_DATA:-data}"/examples/*.sd "${SD_DATA:-data}"/paper/figures.sd; do
    name=$(basename "$ex")
    n=$((n + 1))
    if [ "$name" = figures.sd ] && ! command -v "${GNUPLOT:-gnuplot}" >/dev/null 2>&1; then
        echo "ok $n - $name # SKIP gnuplot not installed"; continue
    fi
    if (cd "$tmp" && "$SPURDYN" -b -e --no-init "$ex" > "$tmp/$name.out" 2> "$tmp/$name.err"); then
        echo "ok $n - $name runs"
    else
        echo "not ok $n - $name fails"; sed 's/^/# /' "$tmp/$name.err" | head -n 10; fail=1
    fi
done
echo "1..$n"
exit $fail
