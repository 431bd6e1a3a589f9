#!/bin/sh
# run-cli.sh - run one end-to-end command script and compare its output.
#   tests/cli/NAME.sd   commands, run as: spurdyn -b ARGS < NAME.sd
#   tests/cli/NAME.exp  expected stdout: numbers compared within RTOL, words,
#                       line breaks and blanks exactly (tests/numdiff.c)
#   tests/cli/NAME.err  expected stderr (exact; optional: else stderr must be empty)
# Header lines in NAME.sd: "# rtol X" (default 1e-9: formatted output only
# rounds), "# atol X", "# exit N" (expected status, default 0),
# "# args ..." (extra options).  Each script runs in a fresh scratch
# directory of the build tree where `data` links to tests/cli/data (the
# fixtures) and `gears` to the shipped data/gears, so scripts may write
# files.  Output: TAP.
set -u
sd=$1
name=$(basename "$sd" .sd)
srcdir=$(cd "$(dirname "$sd")" && pwd)
out=${PWD}/tests/out
mkdir -p "$out"
numdiff=${NUMDIFF:-$PWD/tests/numdiff}

hdr() { sed -n "s/^# $1 //p" "$sd" | head -n 1; }
rtol=$(hdr rtol); rtol=${rtol:-1e-9}
atol=$(hdr atol); atol=${atol:-1e-12}
want_rc=$(hdr exit); want_rc=${want_rc:-0}
args=$(hdr args)

scratch="$out/$name.d"
rm -rf "$scratch" && mkdir -p "$scratch" || exit 99
ln -s "$srcdir/data" "$scratch/data"
ln -s "${SD_DATA:-$srcdir/../../data}/gears" "$scratch/gears"
cd "$scratch" || exit 99
# shellcheck disable=SC2086
"$SPURDYN" -b --no-init $args < "$srcdir/$name.sd" > "$out/$name.out" 2> "$out/$name.stderr"
rc=$?
cd "$srcdir" || exit 99

fail=0
if [ "$rc" = "$want_rc" ]; then echo "ok 1 - $name: exit status $rc"
else echo "not ok 1 - $name: exit status $rc, expected $want_rc"; fail=1; fi

if res=$("$numdiff" -r "$rtol" -a "$atol" "$name.exp" "$out/$name.out"); then
    echo "ok 2 - $name: stdout matches (rtol $rtol)"
else
    echo "not ok 2 - $name: stdout differs: $res"; fail=1
    diff "$name.exp" "$out/$name.out" | head -n 20 | sed 's/^/# /'
fi

if [ -f "$name.err" ]; then experr="$name.err"; else experr=/dev/null; fi
if cmp -s "$experr" "$out/$name.stderr"; then echo "ok 3 - $name: stderr matches"
else
    echo "not ok 3 - $name: stderr differs"; fail=1
    diff "$experr" "$out/$name.stderr" | head -n 20 | sed 's/^/# /'
fi
echo "1..3"
exit $fail
