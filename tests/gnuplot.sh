#!/bin/sh
# gnuplot.sh - `plot WHAT to FILE` renders real figures through gnuplot:
# PNG signature and pixel size, SVG well formed and holding the plotted
# path, PDF header and page size; the scripts of `plot ... script` run in
# gnuplot; a missing, failing or silent gnuplot gives a clear error and
# leaves no file behind and any old one untouched.  TAP output; skipped
# when gnuplot (with the cairo terminals) is not installed.
set -u
S="$SPURDYN"
GP=${GNUPLOT:-gnuplot}
if ! command -v "$GP" > /dev/null 2>&1 \
   || ! "$GP" -e 'set terminal pngcairo' > /dev/null 2>&1 < /dev/null; then
    echo "1..0 # SKIP gnuplot with pngcairo not found"
    exit 0
fi
GNUPLOT=$GP
export GNUPLOT
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }
# run COMMANDS: spurdyn in batch mode; status in $rc, stderr in err.
# with PROGRAM COMMANDS: the same with GNUPLOT=PROGRAM.
run() { "$S" -b --no-init -c "$1" > out 2> err < /dev/null; rc=$?; }
with() { GNUPLOT=$1 "$S" -b --no-init -c "$2" > out 2> err < /dev/null; rc=$?; }
show_err() { sed 's/^/# /' err | head -n 10; }

# The 8 signature bytes, and width and height from the IHDR chunk (bytes
# 16..23, big-endian).
png_sig() { od -An -tx1 -N8 "$1" | tr -d ' \n'; }
png_size() {
    set -- $(od -An -tu1 -j16 -N8 "$1")
    echo "$(( ($1 << 24) + ($2 << 16) + ($3 << 8) + $4 ))x$(( ($5 << 24) + ($6 << 16) + ($7 << 8) + $8 ))"
}
is_png() { [ -s "$1" ] && [ "$(png_sig "$1")" = 89504e470d0a1a0a ]; }
svg_ok() {
    [ -s "$1" ] || return 1
    if command -v xmllint > /dev/null 2>&1; then xmllint --noout "$1" 2> /dev/null || return 1; fi
    head -c 100 "$1" | grep -q '^<?xml\|^<svg' && tail -n 2 "$1" | grep -q '</svg>' && grep -q '<path' "$1"
}
no_tmp() { [ -z "$(ls | grep '\.tmp\.')" ]; }

# ---- Real figures ----
run "stiffness --rows 40; plot stiffness to k.png; plot stiffness to k640.png --size 640x480"
ok "plot to .png succeeds" "[ $rc = 0 ] && [ ! -s err ]" || show_err
ok "PNG signature" "is_png k.png"
ok "PNG default size 800x600" "[ \"\$(png_size k.png)\" = 800x600 ]"
ok "PNG size follows --size 640x480" "[ \"\$(png_size k640.png)\" = 640x480 ]"

run "stiffness --rows 40; plot stiffness to k.svg --size 500x400"
ok "plot to .svg succeeds" "[ $rc = 0 ] && [ ! -s err ]" || show_err
ok "SVG well formed" "svg_ok k.svg"
ok "SVG size follows --size" "grep -q 'width=\"500\" height=\"400\"' k.svg"
# The first plot's group holds its key text and the curve: a path of many
# points that moves (M) twice more after the key sample, for the jump of
# the stiffness at the single-double switch.
awk '/id="gnuplot_plot_1"/,/id="gnuplot_plot_2"/' k.svg > plot1.svg
ok "SVG holds the k curve and its key" "grep -q '<text>k</text>' plot1.svg"
ok "SVG curve has the data points" "[ \$(tr -s ' \t' '\n\n' < plot1.svg | grep -c '^L[0-9]') -ge 40 ]"
ok "SVG curve breaks at the switch" "[ \$(tr -s ' \t' '\n\n' < plot1.svg | grep -c \"^M[0-9]\\|d='M\") -ge 3 ]"

run "stiffness --rows 10; plot stiffness to k.pdf; plot stiffness to k360.pdf --size 360x252"
ok "plot to .pdf succeeds" "[ $rc = 0 ] && [ ! -s err ]" || show_err
ok "PDF header" "[ \"\$(head -c 5 k.pdf)\" = '%PDF-' ]"
ok "PDF default page 504x360 points" "grep -aq 'MediaBox \[ 0 0 504 360 \]' k.pdf"
ok "PDF page follows --size in points" "grep -aq 'MediaBox \[ 0 0 360 252 \]' k360.pdf"

run "loadshare --law all; plot loadshare to l.png; friction; plot friction to f.svg; \
impact 0.5:4:0.5 --method both; plot impact to i.png; meshforce --speeds 1000,2000,4000; \
plot meshforce to m.png; plot meshforce-events to e.svg"
ok "every result plots" "[ $rc = 0 ] && [ ! -s err ]" || show_err
ok "loadshare, impact, meshforce PNGs" "is_png l.png && is_png i.png && is_png m.png"
ok "friction, meshforce-events SVGs" "svg_ok f.svg && svg_ok e.svg"
run "meshforce; plot meshforce-events to e1.png; impact 2; plot impact to i1.png"
ok "one speed, one velocity: no gnuplot warnings" \
   "[ $rc = 0 ] && [ ! -s err ] && is_png e1.png && is_png i1.png" || show_err

run "run 50; plot phase to p.png; plot history force to f.svg --size 640x400; \
plot poincare to pc.png; plot history to h.pdf"
ok "trajectory figures: phase, history force, poincare, history" \
   "[ $rc = 0 ] && [ ! -s err ] && is_png p.png && svg_ok f.svg && is_png pc.png \
    && [ \"\$(head -c 5 h.pdf)\" = '%PDF-' ]" || show_err
ok "history force is labelled" "grep -q '>force<' f.svg"
run "plot phase to p0.png"
ok "no trajectory yet: names the command" "[ $rc = 1 ] && grep -q 'run \`run\` first' err" || show_err

# ---- Scripts run in gnuplot ----
mkdir sc
run "stiffness --rows 10; plot stiffness to s.png --size 320x240 script sc/s.gp; \
plot stiffness script sc/n.gp"
ok "script form succeeds and starts no gnuplot" "[ $rc = 0 ] && [ ! -e s.png ]" || show_err
ok "script holds its data inline" "grep -q '^\$d1 << EOD' sc/s.gp && grep -q '^EOD' sc/s.gp"
ok "script names no absolute path" "! grep -q \"$tmp\" sc/s.gp sc/n.gp"
(cd sc && "$GP" s.gp > /dev/null 2>&1)
ok "gnuplot runs the script with its terminal" "is_png sc/s.png && [ \"\$(png_size sc/s.png)\" = 320x240 ]"
(cd sc && "$GP" -e "set terminal svg; set output 'n.svg'" n.gp > /dev/null 2>&1)
ok "gnuplot runs the terminal-less script" "svg_ok sc/n.svg"

# ---- Failures keep the old file and leave nothing behind ----
echo old > keep.png
cp keep.png keep.orig
with /nonexistent "stiffness --rows 4; plot stiffness to keep.png"
ok "missing gnuplot: exit 1" "[ $rc = 1 ]"
ok "missing gnuplot: clear error" "grep -q \"cannot run gnuplot '/nonexistent'\" err" || show_err
ok "missing gnuplot: old file untouched" "cmp -s keep.png keep.orig"
with /nonexistent "stiffness --rows 4; plot stiffness to new.png"
ok "missing gnuplot: no new file" "[ ! -e new.png ]"

printf '#!/bin/sh\ncat > /dev/null\necho "fake gnuplot: cannot draw" >&2\nexit 1\n' > fail.sh
chmod +x fail.sh
with "$tmp/fail.sh" "stiffness --rows 4; plot stiffness to keep.png; plot stiffness to new.png"
ok "failing gnuplot: exit 1 with its status and message" \
   "[ $rc = 1 ] && grep -q 'gnuplot failed (exit status 1): fake gnuplot: cannot draw' err" || show_err
ok "failing gnuplot: old file untouched, no new one" "cmp -s keep.png keep.orig && [ ! -e new.png ]"

printf '#!/bin/sh\nexit 3\n' > early.sh
chmod +x early.sh
with "$tmp/early.sh" "stiffness --rows 4000; plot stiffness to keep.png"
ok "gnuplot exiting unread: error, old file untouched" \
   "[ $rc = 1 ] && grep -q 'exit status 3' err && cmp -s keep.png keep.orig" || show_err

printf '#!/bin/sh\ncat > /dev/null\n' > silent.sh
chmod +x silent.sh
with "$tmp/silent.sh" "stiffness --rows 4; plot stiffness to keep.png"
ok "gnuplot writing nothing: error, old file untouched" \
   "[ $rc = 1 ] && grep -q 'gnuplot wrote nothing to keep.png' err && cmp -s keep.png keep.orig" \
   || show_err

# A real gnuplot fed a broken plot command: its own error text is reported.
printf '#!/bin/sh\nsed "s/^plot /plot sin(x /" | exec "%s"\n' "$GP" > broken.sh
chmod +x broken.sh
with "$tmp/broken.sh" "stiffness --rows 4; plot stiffness to keep.png"
ok "gnuplot's error text is reported" \
   "[ $rc = 1 ] && grep -q 'exit status 1' err && grep -q \"')' expected\" err" || show_err
ok "broken plot: old file untouched" "cmp -s keep.png keep.orig"

run "stiffness --rows 4; plot stiffness to k.jpg"
ok "bad extension: error, no file" \
   "[ $rc = 1 ] && grep -q 'use .png, .svg or .pdf' err && [ ! -e k.jpg ]" || show_err
run "stiffness --rows 4; plot stiffness to nodir/k.png"
ok "unwritable directory: error" "[ $rc = 1 ] && grep -q 'cannot write nodir/k.png' err" || show_err
run "plot stiffness to k2.png"
ok "nothing computed: names the command" \
   "[ $rc = 1 ] && grep -q 'run \`stiffness\` first' err && [ ! -e k2.png ]" || show_err
ok "no temporary files left behind" "no_tmp && [ -z \"\$(ls sc | grep '\.tmp\.')\" ]"

# ---- The screen ----
(unset DISPLAY; exec "$S" -b --no-init -c "stiffness --rows 4; plot stiffness") \
    > out 2> err < /dev/null
rc=$?
ok "no display and no file: error saying to give a file" \
   "[ $rc = 1 ] && grep -q 'give \`to FILE.png\`' err" || show_err
printf '#!/bin/sh\necho "$@" > "%s/args"\ncat > "%s/input"\n' "$tmp" "$tmp" > screen.sh
chmod +x screen.sh
DISPLAY=:99 GNUPLOT=$tmp/screen.sh "$S" -b --no-init -c "stiffness --rows 4; plot stiffness" \
    > out 2> err < /dev/null
rc=$?
ok "display: gnuplot runs with -persist" "[ $rc = 0 ] && grep -q -- '-persist' args" || show_err
ok "display: default terminal, no output file" \
   "grep -q '^set termoption noenhanced' input && ! grep -q '^set output' input && grep -q '^plot ' input"

echo "1..$n"
exit $fail
