#!/bin/sh
# datadir.sh - where `gear load NAME` looks: $SPURDYN_DATA first; the
# program of the build tree then the source tree's data, then the installed
# data; an installed program (here a copy of the binary outside the build
# tree) its installed data only.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }
# looked PROGRAM: the directories listed by a failed `gear load`, one a line.
looked() {
    "$1" -b --no-init -c "gear load no-such-gear" 2>&1 >/dev/null \
        | sed -n 's/.*(also looked for no-such-gear\.gear in \(.*\))$/\1/p' | tr ',' '\n' \
        | sed 's/^ *//'
}
src=$(cd "$SD_SRCDIR/data" && pwd -P)
canon() { (cd "$1" 2>/dev/null && pwd -P) || echo "$1"; }

looked "$S" > built.dirs
ok "the build tree's program lists two data directories" "[ \$(wc -l < built.dirs) = 2 ]"
first=$(sed -n 1p built.dirs); inst=$(sed -n 2p built.dirs)
ok "... the source tree's data first" "[ '$(canon "${first%/gears}")' = '$src' ]"
ok "... then the installed data (\$pkgdatadir/gears)" "case '$inst' in */spurdyn/gears) true ;; *) false ;; esac"
"$S" -b --no-init -c "gear load reference" > /dev/null 2> e1
ok "the build tree's program loads the source tree's reference gear" "[ $? = 0 ] && [ ! -s e1 ]"

cp "$S" ./spurdyn-copy || exit 99
looked ./spurdyn-copy > copy.dirs
ok "a copy outside the build tree lists only the installed data" \
   "[ \$(wc -l < copy.dirs) = 1 ] && [ '$(sed -n 1p copy.dirs)' = '$inst' ]"
./spurdyn-copy -b --no-init -c "gear load reference" > /dev/null 2> e2
r=$?
if [ -r "$inst/reference.gear" ]; then
    ok "... and loads the installed reference gear" "[ $r = 0 ] && [ ! -s e2 ]"
else
    ok "... and does not fall back to the source tree (nothing installed)" \
       "[ $r = 1 ] && grep -q 'cannot open reference' e2"
fi

mkdir -p d/gears
sed 's/^z1 *=.*/z1 = 31/' "$src/gears/reference.gear" > d/gears/reference.gear
ok "the test gear file differs from the shipped one" "grep -q '^z1 = 31' d/gears/reference.gear"
for p in "$S" ./spurdyn-copy; do
    SPURDYN_DATA=$tmp/d "$p" -b --no-init -c "gear load reference; show z1" > o 2> e3
    r=$?   # (bash sets $? to the basename's status before the check is expanded)
    ok "\$SPURDYN_DATA comes first ($(basename "$p"))" \
       "[ $r = 0 ] && [ ! -s e3 ] && grep -q '^\* z1 *31 ' o"
done
SPURDYN_DATA=$tmp/d looked "$S" > env.dirs
ok "... and is listed first, before the other two" \
   "[ \$(wc -l < env.dirs) = 3 ] && [ '$(sed -n 1p env.dirs 2>/dev/null)' = '$tmp/d/gears' ]"
echo "1..$n"
exit $fail
