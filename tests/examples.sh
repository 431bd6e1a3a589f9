#!/bin/sh
# examples.sh - every shipped example in data/examples, and the paper's
# figure file data/paper/figures.sd, runs to the end without an error (in a
# scratch directory; the figure files, figures.sd and fig-*.sd, need
# gnuplot).
set -u
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
n=0; fail=0
for ex in "${SD_DATA:-data}"/examples/*.sd "${SD_DATA:-data}"/paper/figures.sd; do
    name=$(basename "$ex")
    n=$((n + 1))
    case $name in figures.sd|fig-*.sd) needs_gp=1 ;; *) needs_gp=0 ;; esac
    if [ $needs_gp = 1 ] && ! command -v "${GNUPLOT:-gnuplot}" >/dev/null 2>&1; then
        echo "ok $n - $name # SKIP gnuplot not installed"; continue
    fi
    if (cd "$tmp" && "$SPURDYN" -b -e --no-init "$ex" > "$tmp/$name.out" 2> "$tmp/$name.err"); then
        echo "ok $n - $name runs"
    else
        echo "not ok $n - $name fails"; sed 's/^/# /' "$tmp/$name.err" | head -n 10; fail=1
    fi
    # A figure file writes every figure it names, and says so.
    case $name in fig-*.sd)
        for png in $(sed -n 's/^plot .* to \([^ ]*\.png\).*/\1/p' "$ex"); do
            n=$((n + 1))
            if [ -s "$tmp/$png" ] && grep -q "^wrote $png (" "$tmp/$name.out"; then
                echo "ok $n - $name writes $png"
            else echo "not ok $n - $name does not write $png"; fail=1; fi
        done ;;
    esac
done
echo "1..$n"
exit $fail
