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
# No temporary of ours in DIR (default .): FILE.sd~XXXXXX, or the old FILE.tmp.PID.
no_tmp() { [ -z "$(ls -a "${1:-.}" | grep -e '\.sd~' -e '\.tmp\.')" ]; }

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
ok "SVG holds the k curve and its key (italic k)" "grep -q 'font-style=\"italic\" >k</tspan>' plot1.svg"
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
fbar="F$(printf '\314\204')"
ok "history force is labelled (force F-bar)" "grep -q '>force </tspan>' f.svg && grep -qF 'italic\" >$fbar<' f.svg"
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

# ---- The house style and every figure type (issue 13) ----
# Every figure type to PNG and SVG, from one session: the mesh tables, the
# trajectory figures over the kept window, one impact episode (the start-up
# kept with keep 20), and a bifurcation diagram with its exponent panel.
FIGS="stiffness loadshare friction impact meshforce meshforce-events phase poincare history episode bifurcation"
figs_cmd() {
    printf '%s' "stiffness --both; loadshare --law all; friction; impact 1:4:0.5 --method both; \
meshforce --speeds 1000,2000,4000; set Fm 0.5 omega 1.2 xi 0.05 eps 0.12 keep 20; run 20; \
sweep omega 0.5 2.5 41 --up --transient 20 --keep 5"
    for w in $FIGS; do
        v=""; [ "$w" = history ] && v=" force"
        printf '; plot %s%s to fig-%s.png --size 400x300; plot %s%s to fig-%s.svg; plot %s%s to fig-%s.png script fig-%s.gp' \
            "$w" "$v" "$w" "$w" "$v" "$w" "$w" "$v" "$w" "$w"
    done
}
run "$(figs_cmd)"
ok "every figure type renders to PNG and SVG" "[ $rc = 0 ] && [ ! -s err ]" || show_err
for w in $FIGS; do
    ok "$w: PNG and SVG" "is_png fig-$w.png && svg_ok fig-$w.svg"
done
ok "the success line: file, size, what was drawn" \
   "grep -q '^wrote fig-stiffness.png (400x300, 4 curves)$' out \
    && grep -q '^wrote fig-poincare.png (400x300, 20 points)$' out \
    && grep -q '^wrote fig-phase.svg (800x600, 2 curves, 20 points)$' out \
    && grep -q '^wrote fig-stiffness.gp (gnuplot script for fig-stiffness.png, 4 curves)$' out" \
   || sed 's/^/# /' out | grep wrote | head -n 5

# Enhanced text with the paper's symbols, in the scripts (UTF-8 bytes).
xbar="x$(printf '\314\204')"; dot=$(printf '\313\231')
omega=$(printf '\317\211'); tau=$(printf '\317\204'); phi=$(printf '\317\206')
lambda=$(printf '\316\273'); micro=$(printf '\302\265')
nu=$(printf '\316\275'); eta=$(printf '\316\267'); le=$(printf '\342\211\244'); pm=$(printf '\302\261')
has() { grep -qF -- "$2" "fig-$1.gp"; }
# paper style at 800 pixels: 8/240.9 of the width is 26.6 pixels, 20 points
# of pngcairo (4/3 pixel a point); lines 0.5/240.9 of it, 1.66 pixels.
ok "enhanced terminal, the house font and palette" \
   "grep -q '^set terminal pngcairo size 800,600 enhanced font \"DejaVu Sans,20\" linewidth 1.66$' fig-phase.gp \
    && grep -q '^set linetype 2 lc rgb \"#0072B2\"' fig-phase.gp && ! grep -q noenhanced fig-phase.gp"
ok "phase: x-bar and its derivative (dot over the bar), backlash, Poincare points" \
   "has phase 'set xlabel \"displacement {/:Italic $xbar}\"' \
    && has phase 'set ylabel \"velocity ~{/:Italic $xbar}{.45$dot}\"' \
    && has phase 'title \"backlash' && has phase 'title \"Poincar'"
ok "history force: F-bar over tau, switching impacts as impulses" \
   "has history 'set ylabel \"force {/:Italic $fbar}\"' && has history 'set xlabel \"time {/:Italic $tau}\"' \
    && has history 'with impulses' && has history '{/:Italic f}_{sw}'"
ok "stiffness: phi, k with a power of ten and N/m (no 1e+09 ticks)" \
   "has stiffness '{/:Italic $phi}' && has stiffness 'mesh stiffness {/:Italic k} (10^{9} N/m)' \
    && has stiffness 'using 1:(\$2/1e+09)'"
ok "impact: micro-seconds as the sign" "has impact '($micro''s)'"
ok "compact parameter key: symbols, no run metadata in the title" \
   "has phase 'set title \"{/:Italic F}_m = 0.5, {/:Italic $omega} = 1.2' && ! grep '^set title' fig-phase.gp | grep -q 'trajectory:'"
ok "parameters typeset as show names them (hub_ratio as r_int/r_f, no code identifier)" \
   "has stiffness '{/:Italic r}_{int}/{/:Italic r}_f = 0.5' && ! grep '^set title' fig-stiffness.gp | grep -q hub"
ok "friction: the lubricant as show names it (nu_0, composite RMS roughness S)" \
   "has friction '{/:Italic $nu}_0 = 30 cP' && has friction '{/:Italic S} = 0.4' \
    && ! grep '^set title' fig-friction.gp | grep -q 'R}_a\\|$eta'"
ok "meshforce-events: coinciding curves drawn once, the key naming both" \
   "has meshforce-events 'title \"meshing-in, meshing-out\"' \
    && has meshforce-events 'title \"double-to-single, single-to-double\"' \
    && [ \$(grep -c '^\\\$d[0-9]* << EOD' fig-meshforce-events.gp) = 2 ]"
ok "phase: only the backlash line the orbit comes near (D, not -D, from rest at x 0)" \
   "has phase 'title \"backlash {/:Italic' && ! has phase 'backlash $pm' \
    && has phase 'set offsets graph 0.02'"
ok "one-entry keys left out, keys inside" \
   "grep -q '^unset key' fig-poincare.gp && grep -q '^set key top' fig-loadshare.gp && ! grep -q 'key below' fig-loadshare.gp"

# The bifurcation diagram: the exponent panel beneath on the same x axis,
# and a point size for the density (41, 201 and 2001 parameter values on
# 800 pixels: 3.9, 3.2 and 0.32 pixels apart, 201 on 400 pixels 1.6; 0.6
# of that, between 1.2 and 2.4 pixels, over 6 pixels a unit of ps).
ok "bifurcation: two panels sharing x (multiplot, one xrange, equal margins)" \
   "has bifurcation 'set multiplot' && has bifurcation 'unset multiplot' \
    && [ \$(grep -c '^plot ' fig-bifurcation.gp) = 2 ] && grep -q '^set xrange \[0.5:2.5\]' fig-bifurcation.gp \
    && [ \$(grep -c '^set lmargin' fig-bifurcation.gp) = 1 ] && has bifurcation '{/:Italic $lambda}_1' \
    && has bifurcation 'set xlabel \"{/:Italic $omega}\"' \
    && has bifurcation 'set ylabel \"{/:Italic $lambda}_1 (1/{/:Italic $tau})\"'"
psof() { sed -n 's/^plot \$d1 using 1:2 with points lt 1 pt 7 ps \([0-9.]*\) .*/\1/p' "$1" | head -n 1; }
run "set Fm 0.1 xi 0.15 eps 0.2; sweep omega 0.5 2.5 201 --up --transient 5 --keep 2; \
plot bifurcation to b201.png script b201.gp; plot bifurcation to b.png --size 400x300 script b201n.gp; sweep omega 0.5 2.5 2001 --up --transient 2 --keep 2; \
plot bifurcation to b2001.png script b2001.gp"
ok "bifurcation scripts for 201 and 2001 values" "[ $rc = 0 ] && [ -s b201.gp ] && [ -s b2001.gp ]" || show_err
ok "bifurcation: 201 values, points 1.9 pixels (ps 0.318)" "[ \"\$(psof b201.gp)\" = 0.318 ]" || echo "# ps $(psof b201.gp)"
ok "bifurcation: 2001 values, the smallest point (ps 0.2)" "[ \"\$(psof b2001.gp)\" = 0.2 ]" || echo "# ps $(psof b2001.gp)"
ok "bifurcation: 201 values on half the width, the smallest point (ps 0.2)" \
   "[ \"\$(psof b201n.gp)\" = 0.2 ]" || echo "# ps $(psof b201n.gp)"

# Without --lyap a sweep has exponents only at its non-periodic points: at
# 0.686 .. 0.692 (7 values) one, 1.06e-3 at 0.689 between P-1s.  The panel
# draws it as a point (a line through one value draws nothing), on a range
# from 0 (gnuplot cannot scale to one value: "empty y range"), in units of
# 10^-3 so that its tick labels leave the axis label room.
run "set Fm 0.1 xi 0.15 eps 0.2 mesh_stiffness square; sweep omega 0.686 0.692 7; \
plot bifurcation to b7.png; plot bifurcation to b7.png script b7.gp; plot bifurcation to b7.svg"
ok "bifurcation, one exponent: rendered without gnuplot's warnings" \
   "[ $rc = 0 ] && is_png b7.png && ! grep -q 'empty' err && [ ! -s err ]" || show_err
ok "bifurcation, one exponent: drawn as a point, range from 0, in 10^-3" \
   "grep -q '^set ylabel \"{/:Italic $lambda}_1 (10^{-3}/{/:Italic $tau})\"' b7.gp \
    && grep -q '^set yrange \[-0.1588[0-9]*:1.2176[0-9]*\]' b7.gp \
    && grep -q 'using 1:(\$2/1e-03) with points lt 1 pt 7 ps 0.6 title \"\"' b7.gp"
# Both directions: each has one exponent, so the key's entries are the
# points' (a line of one value draws nothing, and its key sample would be
# a line that is nowhere in the panel).
run "set Fm 0.1 xi 0.15 eps 0.2 mesh_stiffness square; sweep omega 0.686 0.692 7 --both; \
plot bifurcation to b8.png script b8.gp"
ok "bifurcation, one exponent a direction: the key names the points" \
   "[ $rc = 0 ] && grep -q 'with points lt 1 pt 7 ps 0.6 title \"up\"' b8.gp \
    && grep -q 'with points lt 2 pt 7 ps 0.6 title \"down\"' b8.gp \
    && grep -q 'with lines lt 1 lw 1.25 title \"\"' b8.gp" || show_err
# gnuplot's svg terminal leaves out text that falls off the canvas: the
# two panels' margins must hold svg.trm's wider characters and taller lines
# (with pngcairo's, the x label and the exponent's label were missing).
ok "bifurcation in SVG: the x label and the exponent's label are drawn" \
   "svg_ok b7.svg && grep -q '>$omega<' b7.svg && grep -q '>$lambda<' b7.svg"

# The window of histories: the kept periods by default, --periods N the
# last N, --from M --periods N those; the title says which, and the data
# block runs over exactly those periods (T = 2 pi/1.2 = 5.235988; to 1/100
# of a period: the kept ring begins one step, 1/512 period, after the
# boundary, when that boundary's sample ended the period before).
run "set omega 1.2 keep 20; run 30; plot history x script h.gp; plot history x --periods 3 script h3.gp; \
plot history x --from 15 --periods 2 script h15.gp; plot phase --from 29 script p29.gp"
ok "history windows: scripts written" "[ $rc = 0 ] && [ ! -s err ]" || show_err
span() { awk '/^\$d1 << EOD/ { f = 1; next } /^EOD/ { f = 0 } f && NF { if (!n++) a = $1; b = $1 } END { printf "%.2f %.2f", a / (2 * 3.14159265358979 / 1.2), b / (2 * 3.14159265358979 / 1.2) }' "$1"; }
ok "history: the kept window, periods 11-30" "[ \"\$(span h.gp)\" = '10.00 30.00' ] && grep -q 'periods 11–30' h.gp" || echo "# $(span h.gp)"
ok "history --periods 3: periods 28-30" "[ \"\$(span h3.gp)\" = '27.00 30.00' ] && grep -q 'periods 28–30' h3.gp" || echo "# $(span h3.gp)"
ok "history --from 15 --periods 2: periods 15-16" "[ \"\$(span h15.gp)\" = '14.00 16.00' ] && grep -q 'periods 15–16' h15.gp" || echo "# $(span h15.gp)"
rows() { awk -v b="\$$2 << EOD" '$0 == b { f = 1; next } /^EOD/ { f = 0 } f && NF' "$1" | wc -l; }
run "set omega 1.2 keep 20; run 30; plot history x --from 29 script h29.gp"
ok "phase --from 29: the samples of periods 29-30 and their two Poincare points" \
   "[ \$(rows p29.gp d1) -gt 1000 ] && [ \$(rows p29.gp d1) = \$(rows h29.gp d1) ] && [ \$(rows p29.gp d2) = 2 ]"
run "set keep 20; run 30; plot history x --from 2 script -"
ok "a window outside the kept history is refused, naming what is kept" \
   "[ $rc = 1 ] && grep -q 'periods 2..30 are not in the kept history, which holds periods 11..30' err" || show_err
run "stiffness; plot stiffness --periods 3 script -"
ok "--periods is for trajectory figures" "[ $rc = 1 ] && grep -q 'choose periods of a trajectory' err" || show_err

# --title, --font and figure_style.
run "stiffness; plot stiffness to a.png --title \"Fig. 3: {/:Italic k}\" script a.gp; \
plot stiffness to b.png --font Times,9 script b.gp; set figure_style screen; plot stiffness to c.png script c.gp; \
plot stiffness to d.png --title \"\" script d.gp"
ok "--title replaces the key" "[ $rc = 0 ] && grep -q '^set title \"Fig. 3: {/:Italic k}\"' a.gp" || show_err
ok "--font sets family and size" "grep -q 'enhanced font \"Times,9\" linewidth 1.66' b.gp"
ok "figure_style screen: fixed text size, thin lines" "grep -q 'enhanced font \"DejaVu Sans,11\" linewidth 1$' c.gp"
ok "--title \"\": no title" "[ -s d.gp ] && ! grep -q '^set title' d.gp"
run "stiffness; plot stiffness to a.png --font Times,200"
ok "a bad --font is refused" "[ $rc = 1 ] && grep -q 'points, 4 to 100' err && [ ! -e a.png ]" || show_err

# Not mostly blank: the share of inked pixels inside the frame (tests/
# pngink.py, standard-library Python).  A frame with no data must read as
# blank, or the check could not fail.
if command -v python3 > /dev/null 2>&1 && python3 -c 'import zlib' 2> /dev/null; then
    ink() { python3 "${SD_SRCDIR:-.}/tests/pngink.py" "$1" 2> /dev/null || echo -1; }
    "$GP" -e "set terminal pngcairo size 400,300; set output 'blank.png'; set xrange [0:1]; set yrange [0:1]; plot NaN notitle" > /dev/null 2>&1
    ok "pngink: an empty frame is blank" "[ \"\$(ink blank.png)\" = 0.00000 ]"
    for w in $FIGS; do
        v=$(ink "fig-$w.png")
        ok "$w: the plot area is inked (share $v > 0.003)" "awk -v v=$v 'BEGIN { exit !(v > 0.003) }'"
    done

    # ---- Maps, basins and branches (issue 24 item 3), at 800x600 in the
    # paper style and in the screen style ----
    extent_ok() { python3 "${SD_SRCDIR:-.}/tests/pngink.py" --extent "$1" 2> /dev/null \
                  | awk '{ exit !($1 > 0.3 && $2 > 0.3) }'; }
    colour() { python3 "${SD_SRCDIR:-.}/tests/pngink.py" --colour "$1" "$2" 2> /dev/null || echo -1; }
    MAP="set Fm 0.1 xi 0.15 eps 0.2 steps 128; map omega 0.8 1.6 9 Fm 0.05 0.15 5 --transient 100 --keep 30"
    run "$MAP; plot map to m.png script m.gp; plot map to m.png; map show lyap; plot map to ml.png script ml.gp; \
plot map to ml.png; plot map to mn.png --size 400x300 script mn.gp; plot map to mn.png --size 400x300; \
set figure_style screen; plot map to mls.png"
    ok "map: motion and lyap figures, paper and screen, no gnuplot warning" "[ $rc = 0 ] && [ ! -s err ]" || show_err
    for f in m ml mn mls; do
        ok "map $f.png: the cells fill a frame, not a strip ($(python3 "${SD_SRCDIR:-.}/tests/pngink.py" --extent $f.png))" "extent_ok $f.png"
    done
    ok "map: the parameters in the title, not the map's two (omega, Fm)" \
       "grep -q '^set title \".*= 0.15' ml.gp && ! grep '^set title' ml.gp | grep -q 'F}_m =\|$omega} ='"
    # The classes of the map's own legend (the first block `map` printed)
    # against the figure's key: the same entries, in the order of the
    # period (P-n by n, then quasi-periodic, chaos, converging, unresolved).
    awk '/^legend \(/ { n++; next } n == 1 && /^  [^ ] / { sub(/^  [^ ] /, ""); sub(/ \([0-9]+\)$/, ""); print; next }
         n == 1 { exit }' out > legend.txt
    grep -v '^set title' m.gp | grep -o 'title "[^"]*"' | sed 's/^title "//; s/"$//' > key.txt
    ranked() { awk '/^P-[0-9]+$/ { r = substr($0, 3) + 0 } $0 == "quasi-periodic" { r = 1e6 }
                    $0 == "chaos" { r = 2e6 } $0 == "converging" { r = 3e6 } $0 == "unresolved" { r = 4e6 }
                    { if (NR > 1 && r <= last) bad = 1; last = r } END { exit bad || NR < 3 }' "$1"; }
    ok "map: the key outside the frame, one entry per class of the map in the order of the period ($(tr '\n' ',' < key.txt))" \
       "grep -q '^set key outside' m.gp && cmp -s legend.txt key.txt && ranked key.txt"
    ok "lyap map: the exponent's classes typeset (lambda_1, the relation as a sign)" \
       "grep -qF 'title \"|{/:Italic $lambda}_1| $le 0.01\"' ml.gp && ! grep -q 'title \"[^\"]*lambda' ml.gp"
    ok "narrow map: x ticks 0.2 apart or more, no labels run together" \
       "awk '/^set xtics [0-9.]+\$/ { ok = \$3 >= 0.2 } END { exit !ok }' mn.gp"
    run "set omega 2 steps 256; basins x -2 2 21 v -2 2 21 --transient 200 --keep 30; plot basins to b.png script b.gp; \
plot basins to b.png; set figure_style screen; plot basins to bs.png"
    ok "basins: paper and screen figures, no gnuplot warning" "[ $rc = 0 ] && [ ! -s err ]" || show_err
    ok "basins b.png: the cells fill a frame" "extent_ok b.png"
    ok "basins bs.png: the cells fill a frame" "extent_ok bs.png"
    ok "basins: the unconverged cells are one unresolved class" \
       "[ \$(grep -c '^  [A-Za-z] unresolved ' out) = 1 ] && [ \$(grep -o 'title \"[A-Za-z] unresolved\"' b.gp | wc -l) = 1 ]"
    # This grid has 16 attractors: 12 colours, then symbols in light cells.
    ok "basins: more than 12 classes, no colour twice, symbols past the twelfth" \
       "[ \$(grep -c '^\$c[0-9]* << EOD' b.gp) -gt 12 ] \
        && [ -z \"\$(grep -o 'fc rgb \"#[0-9A-Fa-f]*\"' b.gp | grep -v f4f4f4 | sort | uniq -d)\" ] \
        && [ \$(grep -o 'fc rgb \"#[0-9A-Fa-f]*\"' b.gp | grep -vc f4f4f4) = 12 ] \
        && grep -q 'with labels center' b.gp"
    BR="set Fm 0.1 xi 0.15 eps 0.2 steps 256; sweep omega 0.8 1.6 41 --transient 200 --keep 50"
    run "$BR; plot bifurcation --branches to nob.png"
    ok "--branches with no branch is refused, saying how to make one" \
       "[ $rc = 1 ] && grep -q 'no branch of \`continue\` in omega yet: \`set omega X; run; orbit\`.*\`continue omega TO\`' err \
        && [ ! -e nob.png ]" || show_err
    run "$BR; set omega 0.8; run 600 --from-rest; orbit; continue omega 1.6; plot bifurcation to plain.png; \
plot bifurcation --branches to br.png script br.gp; plot bifurcation --branches to br.png; \
plot bifurcation --branches --xrange 0.8:1.0 --yrange 0:2.5 to brz.png script brz.gp; \
plot bifurcation --branches --xrange 0.8:1.0 --yrange 0:2.5 to brz.png; set figure_style screen; \
plot bifurcation --branches to brs.png"
    ok "branches: figures at paper and screen style, zoomed, no gnuplot warning" "[ $rc = 0 ] && [ ! -s err ]" || show_err
    vb=$(colour 0072B2 br.png); vs=$(colour 0072B2 brs.png); vp=$(colour 0072B2 plain.png)
    ok "branches: the branch colour is present (share $vb, $vs > 0.0005; none without: $vp)" \
       "awk -v a=$vb -v b=$vs -v c=$vp 'BEGIN { exit !(a > 0.0005 && b > 0.0005 && c >= 0 && c < 0.0001) }'"
    ok "branches: thick coloured lines over the grey sweep, the key outside, y not stretched" \
       "grep -q '^plot \$d1 using 1:2 with points lc rgb \"#a8a8a8\"' br.gp && grep -q 'with lines lt 2 lw 3.5 dt 1' br.gp \
        && grep -q '^set key at screen' br.gp && ! grep -q '^set yrange \[\*:' br.gp"
    ok "--xrange and --yrange zoom the diagram" \
       "grep -q '^set xrange \[0.8:1\]' brz.gp && grep -q '^set yrange \[0:2.5\]' brz.gp \
        && [ \$(grep -c '^set xrange' brz.gp) = 1 ]"
else
    n=$((n + 1)); echo "ok $n - PNG ink # SKIP python3 with zlib not found"
fi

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

# gnuplot's warnings of a broken figure fail the command, and nothing is
# written: text too large for the canvas collapses the plot (issue 24).
run "stiffness --rows 20; plot stiffness to keep.png --size 200x150 --font ,60"
ok "canvas too small: the command fails with gnuplot's warning" \
   "[ $rc = 1 ] && grep -q 'gnuplot drew a broken figure, keep.png not written' err \
    && grep -q 'Terminal canvas area too small' err && ! grep -q '^wrote' out" || show_err
ok "canvas too small: old file untouched" "cmp -s keep.png keep.orig"
run "stiffness --rows 20; plot stiffness to tiny.png --size 200x150 --font ,60"
ok "canvas too small: no new file" "[ $rc = 1 ] && [ ! -e tiny.png ] && no_tmp" || show_err

# A FIFO gets the figure only when it is complete and sound (it is copied
# in afterwards): a broken one is not written, and the reader gets end of
# file instead of waiting.
if mkfifo fifo.png 2> /dev/null; then
    cat fifo.png > fifo.got &
    run "stiffness --rows 20; plot stiffness to fifo.png --size 200x150 --font ,60"
    wait
    ok "canvas too small into a FIFO: fails, nothing written, the reader sees end of file" \
       "[ $rc = 1 ] && grep -q 'gnuplot drew a broken figure, fifo.png not written' err \
        && [ -e fifo.got ] && [ ! -s fifo.got ]" || show_err
    rm -f fifo.png fifo.got
else
    n=$((n + 1)); echo "ok $n - broken figure into a FIFO # SKIP mkfifo failed"
fi

# gnuplot's warning of a plot with no valid points is a broken figure too
# (a wrapper adds the warning gnuplot gives for a block of undefined values
# to a real gnuplot's run).
printf '#!/bin/sh\n"%s" "$@"; s=$?\necho "\\"/dev/stdin\\" line 9: warning: Skipping data file with no valid points" >&2\nexit $s\n' "$GP" > undef.sh
chmod +x undef.sh
with "$tmp/undef.sh" "run 20; plot phase to undef.png"
ok "no valid points: the command fails with gnuplot's warning, no file" \
   "[ $rc = 1 ] && grep -q 'gnuplot drew a broken figure, undef.png not written' err \
    && grep -q 'Skipping data file with no valid points' err && [ ! -e undef.png ] && no_tmp" || show_err
run "run 20; plot phase to empty.png --xrange 5:6"
ok "a zoom holding none of the data is refused, saying where the data are" \
   "[ $rc = 1 ] && grep -q \"plot: --xrange holds none of the figure's data (x over 3\\.5[0-9e-]*\\.\\.2\\.37\" err \
    && [ ! -e empty.png ]" || show_err
run "stiffness --rows 40; plot stiffness --yrange 6.6:6.9 script zs.gp"
ok "--yrange is in the axis's units (10^8 N/m for stiffness)" \
   "[ $rc = 0 ] && grep -q '^set yrange \[6.6:6.9\]' zs.gp && grep -q 'using 1:(\$2/1e+08)' zs.gp" || show_err

run "stiffness --rows 4; plot stiffness --xrange 2:1 script -"
ok "--xrange B below A is refused" "[ $rc = 1 ] && grep -q 'plot: --xrange 2:1: A must be less than B' err" || show_err
run "stiffness --rows 4; plot stiffness --yrange 0.5 script -"
ok "--yrange without A:B is refused" "[ $rc = 1 ] && grep -q \"plot: --yrange is A:B, two numbers (e.g. --yrange 0.8:1.2), got '0.5'\" err" || show_err
run "meshforce; plot meshforce --xrange 0:1 script -"
ok "--xrange is refused on bars" "[ $rc = 1 ] && grep -q 'meshforce draws bars of categories' err" || show_err

run "stiffness --rows 4; plot stiffness to k.jpg"
ok "bad extension: error, no file" \
   "[ $rc = 1 ] && grep -q 'use .png, .svg or .pdf' err && [ ! -e k.jpg ]" || show_err
run "stiffness --rows 4; plot stiffness to nodir/k.png"
ok "unwritable directory: error" "[ $rc = 1 ] && grep -q 'cannot write nodir/k.png' err" || show_err
run "plot stiffness to k2.png"
ok "nothing computed: names the command" \
   "[ $rc = 1 ] && grep -q 'run \`stiffness\` first' err && [ ! -e k2.png ]" || show_err
ok "no temporary files left behind" "no_tmp && no_tmp sc"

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
   "grep -q '^set termoption enhanced' input && ! grep -q '^set output' input && grep -q '^plot ' input"

echo "1..$n"
exit $fail
