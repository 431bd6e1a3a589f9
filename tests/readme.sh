#!/bin/sh
# readme.sh - every command block of README.md runs as written (issue 24
# item 2), taken from README.md itself so that the README cannot drift:
#
#   - the tour (a block that starts `$ src/spurdyn`, then `spurdyn> ` lines)
#     runs as one batch session; only the lines whose comment says
#     "refused" may fail, each with its own error, and what the comments
#     promise where it is deterministic holds (figures written, the points
#     a larger sweep computes, the attractors of the basins);
#   - every `$ ` command line (with its `\` continuations) runs in a scratch
#     directory with data/ beside it, `spurdyn` being the program under
#     test; the lines that follow it up to the next `$ ` are its expected
#     output, compared exactly (with the exit status the README states);
#   - blocks that build or install (bootstrap, configure, make) are not
#     run here, since this test is part of what they run; each is named in
#     a SKIP line with the reason, and so is mpirun without MPI.
# TAP output.
set -u
S="$SPURDYN"
SRC=${SD_SRCDIR:-.}
case $SRC in /*) ;; *) SRC=$PWD/$SRC ;; esac
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }
skip() { n=$((n + 1)); echo "ok $n - $1 # SKIP $2"; }

# The blocks: runs of lines indented by 4 after a blank line, numbered;
# blocks.txt holds "BLOCK<TAB>LINE" with the indent removed.
awk 'BEGIN {b = 0; prev = ""}
     /^    / && (prev == "" || inb) {if (!inb) {b++; inb = 1}; print b "\t" substr($0, 5); prev = $0; next}
     {inb = 0; prev = $0}' "$SRC/README.md" > "$tmp/blocks.txt"
nb=$(cut -f1 "$tmp/blocks.txt" | sort -n | tail -1)
mkdir "$tmp/w" && ln -s "$SRC/data" "$tmp/w/data" || exit 99
printf '#!/bin/sh\nexec "%s" "$@"\n' "$S" > "$tmp/spurdyn" && chmod +x "$tmp/spurdyn"
PATH=$tmp:$PATH
export PATH

has_mpi=0
"$S" --version 2>/dev/null | grep -q '+mpi' && command -v mpirun >/dev/null 2>&1 && has_mpi=1

b=1
while [ "$b" -le "$nb" ]; do
    awk -F'\t' -v b="$b" '$1 == b {sub(/^[^\t]*\t/, ""); print}' "$tmp/blocks.txt" > "$tmp/blk"
    first=$(head -n 1 "$tmp/blk")
    case $first in
    '$ src/spurdyn')
        # The tour.
        sed -n 's/^spurdyn> //p' "$tmp/blk" > "$tmp/w/tour.sd"
        # An interactive session, where the shell escapes are allowed.
        (cd "$tmp/w" && "$S" -b --no-init --allow-shell tour.sd > tour.out 2> tour.err)
        rc=$?
        want=$(grep -n 'refused' "$tmp/w/tour.sd" | cut -d: -f1 | tr '\n' ' ')
        got=$(sed -n 's/^tour\.sd:\([0-9]*\): error: .*/\1/p' "$tmp/w/tour.err" | sort -un | tr '\n' ' ')
        ok "the tour (block $b, $(wc -l < "$tmp/w/tour.sd") lines) fails only where it says 'refused' (lines ${want:-none}; got ${got:-none})" \
           "[ \"$got\" = \"$want\" ] && [ $rc = \$( [ -n \"$want\" ] && echo 1 || echo 0) ]"
        [ -s "$tmp/w/tour.err" ] && sed 's/^/# /' "$tmp/w/tour.err"
        for f in $(sed -n 's/.* to \([^ ;]*\.\(png\|svg\)\).*/\1/p' "$tmp/w/tour.sd"); do
            if command -v "${GNUPLOT:-gnuplot}" >/dev/null 2>&1; then
                ok "the tour writes $f and says so" "[ -s \"$tmp/w/$f\" ] && grep -q '^wrote $f (' \"$tmp/w/tour.out\""
            else skip "the tour writes $f" "gnuplot not installed"; fi
        done
        for f in $(sed -n 's/^export [a-z]* \([^ ;#]*\.\(csv\|dat\|tsv\)\).*/\1/p;s/.*; export [a-z]* \([^ ;#]*\.\(csv\|dat\|tsv\)\).*/\1/p' "$tmp/w/tour.sd"); do
            ok "the tour exports $f" "[ -s \"$tmp/w/$f\" ]"
        done
        ok "'sweep omega 0.5 3.0 251' computes only the 50 new points, as the tour says" \
           "grep -q '^computed 50 points, reused 201 from the cache' \"$tmp/w/tour.out\""
        ok "'basins x -2 2 31 v -2 2 31': a P-1 and a P-3 coexist, as the tour says" \
           "awk '/^attractors /{on=1;next} on && /^  [A-Z] /{print \$2}' \"$tmp/w/tour.out\" | sort -u | tr '\n' ' ' | grep -q '^P-1 P-3 \$'"
        ok "'geometry': contact ratio 1.59501, as the tour says" \
           "grep -q '1\\.59501' \"$tmp/w/tour.out\""
        ;;
    '$ '*)
        # Shell command lines, with their expected output.
        awk 'BEGIN {c = 0}
             /^\$ / {c++; cmd = 1; sub(/^\$ /, ""); print c "\tc\t" $0; cont = /\\$/; next}
             cont {print c "\tc\t" $0; cont = /\\$/; next}
             {print c "\to\t" $0}' "$tmp/blk" > "$tmp/cmds"
        nc=$(cut -f1 "$tmp/cmds" | sort -n | tail -1)
        i=1
        while [ "$i" -le "${nc:-0}" ]; do
            awk -F'\t' -v i="$i" '$1 == i && $2 == "c" {sub(/^[^\t]*\t[^\t]*\t/, ""); print}' "$tmp/cmds" > "$tmp/cmd"
            awk -F'\t' -v i="$i" '$1 == i && $2 == "o" {sub(/^[^\t]*\t[^\t]*\t/, ""); print}' "$tmp/cmds" > "$tmp/exp"
            line=$(head -n 1 "$tmp/cmd")
            case $line in
            make*|./bootstrap*|./configure*)
                skip "README block $b: '$line'" "builds or runs the suite this test is part of" ;;
            mpirun*)
                if [ $has_mpi = 1 ]; then
                    # As written, with more ranks than this machine's cores.
                    sed -i 's/^mpirun /mpirun --oversubscribe /' "$tmp/cmd"
                    (cd "$tmp/w" && sh "$tmp/cmd" < /dev/null > out 2>&1)
                    ok "README block $b: '$line' runs" "[ $? = 0 ]"
                else skip "README block $b: '$line'" "built without MPI or no mpirun"; fi ;;
            *)
                (cd "$tmp/w" && sh "$tmp/cmd" < /dev/null > out 2>&1)
                rc=$?
                if [ -s "$tmp/exp" ]; then
                    # Stated output: exactly that; an error line means exit status 1.
                    want=0; grep -q ': error: ' "$tmp/exp" && want=1
                    ok "README block $b: '$line' prints what the README shows (exit $want)" \
                       "[ $rc = $want ] && cmp -s \"$tmp/exp\" \"$tmp/w/out\""
                else
                    ok "README block $b: '$line' runs" "[ $rc = 0 ]"
                fi
                [ $rc = 0 ] || sed 's/^/# /' "$tmp/w/out" | head -n 5 ;;
            esac
            i=$((i + 1))
        done
        ;;
    ./bootstrap*|make*)
        skip "README block $b: '$first'" "builds or runs the suite this test is part of" ;;
    *)
        ok "README block $b is a tour, command lines or a build line ('$first')" "false" ;;
    esac
    b=$((b + 1))
done
echo "1..$n"
exit $fail
