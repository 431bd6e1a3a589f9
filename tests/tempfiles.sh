#!/bin/sh
# tempfiles.sh - the temporaries of atomic writes cannot be hijacked and
# leave no litter (issue 26 item 1), and a failed write to a device is
# reported (item 3).  A symbolic link planted at the name the writer used
# to choose (FILE.tmp.PID, predictable: `exec` keeps the shell's PID) is
# never followed by export, save, output or plot; a 255-byte file name is
# written; SIGTERM, SIGHUP and SIGINT during a write leave no temporary
# and no half file; plot, a gnuplot script and export to a device that
# refuses the data (a link to /dev/full) exit 1 with "No space left on
# device".  TAP output; the plot parts are skipped without gnuplot's
# cairo terminals, the /dev/full parts without /dev/full.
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
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; return 1; fi; }
skip() { n=$((n + 1)); echo "ok $n - $1 # SKIP $2"; }
show_err() { echo "# exit status $rc"; sed "s/^/# /" "$tmp/err" | head -n 5; }
# No temporary of ours (the old FILE.tmp.PID or FILE.sd~XXXXXX) in a directory.
no_tmp() { [ -z "$(ls -a "$1" | grep -e '\.tmp\.' -e '\.sd~')" ]; }

# `planted NAME CMDS`: a link NAME.tmp.PID -> victim planted, then spurdyn
# started with that PID runs CMDS; the victim must be untouched.
planted() {
    echo "victim" > victim
    chmod 600 victim
    rm -f "$1"
    sh -c 'ln -s victim "$1.tmp.$$" && exec "$2" -b --no-init -c "$3"' sh "$1" "$S" "$2" \
        > "$tmp/out" 2> "$tmp/err" < /dev/null
    rc=$?
    rm -f "$1".tmp.*
}
victim_ok() { [ "$(cat victim)" = victim ] && [ "$(stat -c %a victim)" = 600 ]; }

planted t.csv "stiffness --rows 4; export stiffness t.csv"
ok "export: a link planted at FILE.tmp.PID is not followed" \
   "[ $rc = 0 ] && victim_ok && [ -f t.csv ] && [ ! -L t.csv ] && grep -q '^phi' t.csv" \
   || show_err
planted s.sd "set omega 1.3; save s.sd"
ok "save: a link planted at FILE.tmp.PID is not followed" \
   "[ $rc = 0 ] && victim_ok && [ ! -L s.sd ] && grep -q '^set omega=1.3' s.sd" || show_err
planted o.txt "output o.txt; echo hello; output"
ok "output: a link planted at FILE.tmp.PID is not followed" \
   "[ $rc = 0 ] && victim_ok && [ ! -L o.txt ] && grep -q hello o.txt" || show_err
planted r.txt "show omega > r.txt"
ok "CMD > FILE: a link planted at FILE.tmp.PID is not followed" \
   "[ $rc = 0 ] && victim_ok && [ ! -L r.txt ] && grep -q omega r.txt" || show_err
if [ $have_gp = 1 ]; then
    planted f.png "stiffness --rows 8; plot stiffness to f.png"
    ok "plot: a link planted at FILE.tmp.PID is not followed" \
       "[ $rc = 0 ] && victim_ok && [ ! -L f.png ] && [ \"\$(head -c 4 f.png | tail -c 3)\" = PNG ]" \
       || show_err
else
    skip "plot: a link planted at FILE.tmp.PID is not followed" "gnuplot with pngcairo not found"
fi
ok "no temporary left by the planted cases" "no_tmp ."

# A new file gets 0666 less the umask, an old one keeps its bits: the
# temporary's own 0600 never shows.
(umask 022; "$S" -b --no-init -c "stiffness --rows 4; export stiffness m.csv") > "$tmp/out" \
    2> "$tmp/err"
rc=$?
ok "a new file gets 0666 less the umask" "[ $rc = 0 ] && [ \"\$(stat -c %a m.csv)\" = 644 ]" || show_err
chmod 640 m.csv
"$S" -b --no-init -c "stiffness --rows 5; export stiffness m.csv" > "$tmp/out" 2> "$tmp/err"
rc=$?
ok "a replaced file keeps its bits" "[ $rc = 0 ] && [ \"\$(stat -c %a m.csv)\" = 640 ]" || show_err

# ---------- Long names ----------
long=$(printf '%0251d' 0).csv      # 255 bytes, NAME_MAX
"$S" -b --no-init -c "stiffness --rows 4; export stiffness $long" > "$tmp/out" 2> "$tmp/err"; rc=$?
ok "a 255-byte file name is written" "[ $rc = 0 ] && [ -s $long ] && no_tmp ." || show_err
long2=$(printf '%0252d' 0).sd
"$S" -b --no-init -c "set omega 1.3; save $long2" > "$tmp/out" 2> "$tmp/err"; rc=$?
ok "save to a 255-byte name" "[ $rc = 0 ] && grep -q '^set omega=1.3' $long2 && no_tmp ." \
   || show_err
if [ $have_gp = 1 ]; then
    long3=$(printf '%0251d' 0).png
    "$S" -b --no-init -c "stiffness --rows 8; plot stiffness to $long3" > "$tmp/out" 2> "$tmp/err"
    rc=$?
    ok "plot to a 255-byte name" "[ $rc = 0 ] && [ -s $long3 ] && no_tmp ." || show_err
else
    skip "plot to a 255-byte name" "gnuplot with pngcairo not found"
fi

# ---------- Signals during a write ----------
# `output FILE` keeps its temporary open while `pause` waits: the signal
# comes then.  The file is never committed, and no temporary stays.
for sig in TERM HUP INT; do
    rm -rf "sig$sig"
    mkdir "sig$sig"
    "$S" -b --no-init -c "output sig$sig/o.txt; echo partial; pause 30; echo more; output" \
        > "$tmp/out" 2> "$tmp/err" < /dev/null &
    pid=$!
    i=0
    while [ $i -lt 100 ] && [ -z "$(ls -a "sig$sig" | grep '\.sd~\|\.tmp\.')" ]; do
        sleep 0.05
        i=$((i + 1))
    done
    had=$(ls -a "sig$sig" | grep -c '\.sd~\|\.tmp\.')
    kill -s "$sig" $pid
    wait $pid
    ok "SIG$sig during a write: the temporary is removed, no half file" \
       "[ $had = 1 ] && no_tmp sig$sig && [ ! -e sig$sig/o.txt ]" \
       || { echo "# temporaries before the signal: $had"; ls -a "sig$sig" | sed 's/^/# /'; }
done

# ---------- A device that refuses the data ----------
if [ -c /dev/full ]; then
    ln -s /dev/full full.csv
    ln -s /dev/full full.gp
    ln -s /dev/full full.png
    "$S" -b --no-init -c "stiffness --rows 4; export stiffness full.csv" > "$tmp/out" 2> "$tmp/err"
    rc=$?
    ok "export to a full device: exit 1, No space left on device" \
       "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err && [ -L full.csv ]" || show_err
    "$S" -b --no-init -c "stiffness --rows 8; plot stiffness script full.gp" > "$tmp/out" \
        2> "$tmp/err"
    rc=$?
    ok "a gnuplot script to a full device: No space left on device (not an I/O error)" \
       "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err" || show_err
    if [ $have_gp = 1 ]; then
        "$S" -b --no-init -c "stiffness --rows 8; plot stiffness to full.png" > "$tmp/out" \
            2> "$tmp/err"
        rc=$?
        ok "plot to a full device: exit 1, No space left on device, nothing said written" \
           "[ $rc = 1 ] && grep -q 'No space left on device' $tmp/err && ! grep -q wrote $tmp/out" \
           || show_err
    else
        skip "plot to a full device" "gnuplot with pngcairo not found"
    fi
else
    for t in "export to a full device" "a gnuplot script to a full device" "plot to a full device"; do
        skip "$t" "no /dev/full"
    done
fi

echo "1..$n"
exit $fail
