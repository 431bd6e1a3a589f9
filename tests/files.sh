#!/bin/sh
# files.sh - nothing written is lost or clobbered.  On a full disk (a small
# tmpfs) a failing `plot`, `export`, `save`, `gear save` and `sweep save`
# exit 1 and leave the old file as it was, with no temporary left behind; a
# figure truncated by the disk filling up is refused, not renamed into place.  A device node, a
# FIFO and a symbolic link stay what they are after `export`, `save` and
# `plot` to them (the link's target gets the data); `-` writes to standard
# output.  TAP output.  The full-disk part is skipped when no tmpfs can be
# mounted (not root, and no user namespace to become root in); the plot
# parts when gnuplot with the cairo terminals is missing.
set -u
S="$SPURDYN"
GP=${GNUPLOT:-gnuplot}
have_gp=0
if command -v "$GP" > /dev/null 2>&1 \
   && "$GP" -e 'set terminal pngcairo' > /dev/null 2>&1 < /dev/null; then
    have_gp=1
    GNUPLOT=$GP
    export GNUPLOT
fi
# Without root, a user namespace may still mount a tmpfs: run there.
if [ "$(id -u)" != 0 ] && [ -z "${SD_FILES_NS:-}" ] && command -v unshare > /dev/null 2>&1 \
   && unshare -rm true 2> /dev/null; then
    SD_FILES_NS=1 exec unshare -rm sh "$0" "$@"
fi
tmp=$(mktemp -d) || exit 99
cleanup() {
    [ -n "${mnt:-}" ] && umount "$mnt" 2> /dev/null
    rm -rf "$tmp"
}
trap cleanup EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; return 1; fi; }
skip() { n=$((n + 1)); echo "ok $n - $1 # SKIP $2"; }
# out and err stay outside the small disk: they must not free or take its space.
run() { "$S" -b --no-init -c "$1" > "$tmp/out" 2> "$tmp/err" < /dev/null; rc=$?; }
show_err() { echo "# exit status $rc"; sed "s/^/# /" "$tmp/err" | head -n 5; }
no_tmp() { [ -z "$(ls -a "$1" | grep -e '\.tmp\.' -e '\.sd~')" ]; }

# ---------- A device node, a FIFO, a symbolic link, standard output ----------
run "stiffness --rows 4; export stiffness /dev/null --format csv; save /dev/null"
ok "export and save to /dev/null succeed" "[ $rc = 0 ] && [ ! -s $tmp/err ]" || show_err
ok "/dev/null is still a character device" "[ -c /dev/null ]"
if mknod dev.csv c 1 3 2> /dev/null; then
    run "stiffness --rows 4; export stiffness dev.csv"
    ok "export to a device node of our own succeeds" "[ $rc = 0 ]" || show_err
    ok "the device node survives export" "[ -c dev.csv ] && no_tmp ."
else
    skip "export to a device node of our own" "mknod not permitted"
    skip "the device node survives export" "mknod not permitted"
fi

mkfifo fifo.csv || exit 99
cat fifo.csv > fifo.out &
reader=$!
run "stiffness --rows 4; export stiffness fifo.csv"
wait $reader
ok "export to a FIFO succeeds" "[ $rc = 0 ]" || show_err
ok "the FIFO stays a FIFO and the reader got the table" \
   "[ -p fifo.csv ] && grep -q '^phi,t\[us\]' fifo.out && no_tmp ."

mkdir a b
echo old > b/real.csv
ln -s ../b/real.csv a/link.csv
run "stiffness --rows 4; export stiffness a/link.csv"
ok "export through a symbolic link succeeds" "[ $rc = 0 ]" || show_err
ok "the link stays a link to the same target" \
   "[ -L a/link.csv ] && [ \"\$(readlink a/link.csv)\" = ../b/real.csv ]"
ok "the target holds the table" "grep -q '^phi,t\[us\]' b/real.csv"
ok "no temporary left beside the link or the target" "no_tmp a && no_tmp b"
ln -s nowhere.sd dangling.sd
run "set omega 1.3; save dangling.sd"
ok "save through a dangling link creates its target" \
   "[ $rc = 0 ] && [ -L dangling.sd ] && grep -q '^set omega=1.3' nowhere.sd" || show_err
chmod 640 b/real.csv
run "stiffness --rows 4; export stiffness b/real.csv"
ok "a replaced file keeps its permission bits" "[ \"\$(stat -c %a b/real.csv)\" = 640 ]"
ln -s self.csv self.csv
run "stiffness --rows 4; export stiffness self.csv"
ok "a link to itself is an error" "[ $rc = 1 ] && grep -qi 'too many levels of symbolic links' $tmp/err && [ -L self.csv ]" \
   || show_err
mkdir d.csv
run "stiffness --rows 4; export stiffness d.csv"
ok "a directory is an error" "[ $rc = 1 ] && grep -q 'Is a directory' $tmp/err && [ -d d.csv ]" || show_err

run "stiffness --rows 4; echo before; export stiffness - --format tsv; echo done"
ok "export - writes to standard output, in order" \
   "[ $rc = 0 ] && awk '/^before\$/ { getline; print; exit }' $tmp/out | grep -q '^# spurdyn' && grep -q '^phi	t\[us\]' $tmp/out && tail -n 1 $tmp/out | grep -q '^done\$'" \
   || show_err
run "stiffness --rows 4; export stiffness -"
ok "export - is dat by default" "[ $rc = 0 ] && grep -q '^# phi t\[us\]' $tmp/out" || show_err
run "stiffness --rows 4; export stiffness nowhere"
ok "a name without extension asks for --format" "[ $rc = 1 ] && grep -q -- '--format csv|tsv|dat' $tmp/err && [ ! -e nowhere ]"
run "set omega 1.25; save -"
ok "save - writes the session to standard output" "[ $rc = 0 ] && grep -q '^set omega=1.25\$' $tmp/out"

if [ $have_gp = 1 ]; then
    echo old > b/fig.svg
    ln -s ../b/fig.svg a/fig.svg
    run "stiffness --rows 8; plot stiffness to a/fig.svg"
    ok "plot through a symbolic link: the link stays, the target is the figure" \
       "[ $rc = 0 ] && [ -L a/fig.svg ] && tail -n 2 b/fig.svg | grep -q '</svg>' && no_tmp a && no_tmp b" \
       || show_err
    mkfifo fig.svg
    cat fig.svg > fig.out &
    reader=$!
    run "stiffness --rows 8; plot stiffness to fig.svg"
    wait $reader
    ok "plot to a FIFO: gnuplot writes into it, it stays a FIFO" \
       "[ $rc = 0 ] && [ -p fig.svg ] && grep -q '</svg>' fig.out" || show_err
else
    skip "plot through a symbolic link" "gnuplot with pngcairo not found"
    skip "plot to a FIFO" "gnuplot with pngcairo not found"
fi

# ---------- A full disk ----------
mnt=$tmp/disk
mkdir "$mnt"
if ! mount -t tmpfs -o size=64k tmpfs "$mnt" 2> /dev/null; then
    mnt=
    for t in "plot on a full disk" "export on a full disk" "save on a full disk" \
             "truncated figure" "gear save and sweep save on a full disk"; do
        skip "$t" "cannot mount a tmpfs"
    done
    echo "1..$n"
    exit $fail
fi
cd "$mnt" || exit 99
echo "old figure" > p.svg
echo "old table" > t.csv
echo "old session" > s.sd
echo "old gear" > g.gear
echo "old sweep" > w.sweep
cp p.svg t.csv s.sd g.gear w.sweep "$tmp/"
if [ $have_gp = 1 ]; then
    # 64 KiB, of which the old files take a page each: the SVG of 30
    # periods (more than 64 KiB) cannot fit in what is left.
    run "set keep 30; run 40; plot phase to p.svg"
    ok "a figure truncated by the full disk: exit 1, named incomplete" \
       "[ $rc = 1 ] && grep -q 'incomplete' $tmp/err" || show_err
    ok "truncated figure: the old one is intact, no temporary left" \
       "cmp -s p.svg $tmp/p.svg && no_tmp ."
fi
# Now fill the rest of the disk.
dd if=/dev/zero of=fill bs=4096 count=1000 2> /dev/null
run "set keep 20; run 30; export trajectory t.csv"
ok "export on a full disk: exit 1 with the reason" \
   "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err" || show_err
ok "export on a full disk: old file intact, no temporary" "cmp -s t.csv $tmp/t.csv && no_tmp ."
run "set omega 1.3; run 10; save s.sd"
ok "save on a full disk: exit 1 with the reason" \
   "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err" || show_err
ok "save on a full disk: old file intact, no temporary" "cmp -s s.sd $tmp/s.sd && no_tmp ."
run "gear save g.gear"
ok "gear save on a full disk: exit 1, old file intact" \
   "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err && cmp -s g.gear $tmp/g.gear && no_tmp ." \
   || show_err
run "sweep omega 1 1.2 3 --transient 2 --keep 4; sweep save w.sweep"
ok "sweep save on a full disk: exit 1, old file intact" \
   "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err && cmp -s w.sweep $tmp/w.sweep && no_tmp ." \
   || show_err
if [ $have_gp = 1 ]; then
    run "stiffness --rows 8; plot stiffness to p.svg"
    ok "plot on a full disk: exit 1" "[ $rc = 1 ]" || show_err
    ok "plot on a full disk: old figure intact, no temporary" "cmp -s p.svg $tmp/p.svg && no_tmp ."
    run "stiffness --rows 8; plot stiffness script k.gp"
    ok "plot script on a full disk: exit 1, nothing left" \
       "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err && [ ! -e k.gp ] && no_tmp ." || show_err
    # A script larger than stdio's buffer fails at an earlier write: the
    # reason is still that one (it read "Input/output error").
    run "set keep 30; run 40; plot phase script big.gp"
    ok "a long plot script on a full disk: No space left on device" \
       "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err && [ ! -e big.gp ] && no_tmp ." \
       || show_err
else
    skip "plot on a full disk" "gnuplot with pngcairo not found"
fi
cd "$tmp" || exit 99
echo "1..$n"
exit $fail
