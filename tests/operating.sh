#!/bin/sh
# operating.sh - the operating point end to end (MODEL.md 6.7): under
# mapping operating omega follows the speed, Fm the torque and backlash,
# eps the static TE; `sweep speed` gives point by point the motion classes
# of the equivalent `sweep omega`; a sweep over speed reports the peak
# force in N and the dynamic factor; what follows cannot be set, and a
# state saved under the mapping replays.  TAP output.
set -u
S="$SPURDYN"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 99
n=0; fail=0
ok() { n=$((n + 1)); if eval "$2"; then echo "ok $n - $1"; else echo "not ok $n - $1"; fail=1; fi; }
G='gear load industrial'
O='set mapping operating torque 200 Nm static_te 8 um xi 0.07 steps 128 transient 100 keep 40'

# The relations, as `show` prints them: 3000 rpm on the industrial pair.
"$S" -b --no-init -c "$G; $O speed 3000; show omega Fm eps; show derived" > a 2> ae
om=$(awk '$2 == "omega" {print $3}' a)
wn=$(awk '/^natural frequency w_n/ {print $4}' a)
kav=$(awk '/^mean mesh stiffness k_av/ {print $5}' a)
want=$(awk -v wn="$wn" 'BEGIN {printf "%.6g", 25 * 2 * 3.141592653589793 * 3000 / 60 / wn}')
ok "omega follows the speed: z1 Omega/w_n = $want at 3000 rpm ($om)" \
   "[ ! -s ae ] && [ \"\$(printf '%.6g' $om)\" = \"$want\" ]"
fm=$(awk '$2 == "Fm" {print $3}' a)
want=$(awk -v k="$kav" 'BEGIN {printf "%.6g", 200 / (0.05 * cos(20 * 3.141592653589793 / 180)) / (k * 40e-6)}')
ok "Fm follows the torque: (T/rb)/(k_av D_c) = $want ($fm)" "[ \"\$(printf '%.6g' $fm)\" = \"$want\" ]"
ok "eps follows the static TE: 8 um over 40 um" "grep -q '^\* eps  *0.2 ' a"

# A torque in N m as `show` prints it, two words, and in kN m.
"$S" -b --no-init -c "$G; set torque 200 N m; show torque" -c "set torque 0.2 kN m; show torque" \
    -c "set torque 200 N" > nm 2> nme; rq=$?
ok "set torque 200 N m and 0.2 kN m read as 200 N m; a lone N is no torque unit" \
   "[ \$(grep -c '^\* torque  *200 ' nm) = 2 ] && [ $rq = 1 ] && grep -q \"'N'\" nme"

# What follows cannot be set; without a backlash there is no mapping.
"$S" -b --no-init -c "$G; $O; set omega 1.2" > /dev/null 2> e1; r1=$?
ok "set omega under mapping operating is refused, naming speed" \
   "[ $r1 = 1 ] && grep -q 'set: omega follows from the operating point under mapping operating (set speed instead' e1"
"$S" -b --no-init -c "set mapping operating" > /dev/null 2> e2; r2=$?
ok "mapping operating without a backlash is refused" "[ $r2 = 1 ] && grep -q 'needs a backlash' e2"
"$S" -b --no-init -c "$G; $O speed 5" > /dev/null 2> e3; r3=$?
ok "a speed whose omega is out of range is refused, named" \
   "[ $r3 = 1 ] && grep -q 'set: mapping operating: speed 5 rpm gives omega 0.000587058, outside 0.001..100; nothing changed' e3"

# sweep speed = sweep omega over the omega the speeds mean, point by point:
# the same motion, extremes and peak force to the 5-6 digits printed
# (friction off: with friction on the speed also moves the friction
# coefficient, which the omega sweep keeps).  Up to 4000 rpm: at omega 0.5
# (4250 rpm) a large impacting orbit coexists with the small one, and
# which one a continuation sweep follows there depends on the last bits of
# omega, which the two grids (c n_i and a + i h) do not share.
F='set friction off'
"$S" -b --no-init -c "$G; $O speed 1000; $F; show omega" -c "$G; $O speed 4000; $F; show omega" > ab
o1=$(awk '$2 == "omega" {print $3}' ab | sed -n 1p)
o2=$(awk '$2 == "omega" {print $3}' ab | sed -n 2p)
"$S" -b --no-init -c "$G; $O; $F; sweep speed 1000 4000 13; sweep table" > sp 2> spe
"$S" -b --no-init -c "$G; $F; set backlash 80 um xi 0.07 steps 128 transient 100 keep 40" \
    -c "set Fm $fm eps 0.2; sweep omega $o1 $o2 13; sweep table" > so 2> soe
awk 'NF > 8 && $1 ~ /^[0-9]/ {print $3, $4, $5, $6, $8, $13, $14}' sp > cp
awk 'NF > 8 && $1 ~ /^[0-9]/ {print $3, $4, $5, $6, $8, $9, $10}' so > co
ok "sweep speed 1000 4000 13: the points of sweep omega $o1 $o2 13, one by one" \
   "[ ! -s spe ] && [ ! -s soe ] && [ \$(wc -l < cp) = 13 ] && cmp -s cp co"
ok "the speed sweep's table is in rpm, with F_max in N and Kv" \
   "grep -q '^speed .* F_max  *Kv ' sp && grep -q '^(rpm)' sp"

# The run-up of the example: the dynamic factor near 1 at low speed, the
# separation (impacts) at the top of the range.
"$S" -b --no-init -c "$G; $O; sweep speed 500 6000 23; sweep table" > ru 2> rue
kv0=$(awk '$1 == "500" {print $10}' ru)
ok "Kv at 500 rpm is near 1 (quasi-static: $kv0)" \
   "[ ! -s rue ] && awk -v k=$kv0 'BEGIN {exit !(k > 1 && k < 1.3)}'"
ok "above 5500 rpm the teeth separate and impact" "awk '\$1 == \"6000\"' ru | grep -q 'impact_d'"

# A torque sweep maps each point's Fm: F_max/Kv is the static mesh force
# T/rb_p (rb_p = 0.05 cos 20 deg), to the 4-5 digits printed.
"$S" -b --no-init -c "$G; $O speed 3000; sweep torque 100 300 5; sweep table" > tq 2> tqe
bad=$(awk 'NF > 10 && $1 ~ /^[0-9]/ {f = $1 / (0.05 * cos(20 * 3.141592653589793 / 180));
           r = $9 / $10 / f; if (r < 0.998 || r > 1.002) print $1}' tq)
ok "sweep torque 100 300 5: F_max/Kv is T/rb_p at every point" \
   "[ ! -s tqe ] && [ \$(grep -c '^ *[0-9].* P-' tq) = 5 ] && [ -z \"$bad\" ]"
"$S" -b --no-init -c "$G; $O; sweep torque derived 300 5" > /dev/null 2> tqe2; r4=$?
ok "a sweep of torque takes numbers only" "[ $r4 = 1 ] && grep -q \"sweep: torque takes numbers here, got 'derived'\" tqe2"

# The figure and its numbers: plot kv draws Kv with the separated points
# as their own series; export kv writes them.
"$S" -b --no-init -c "$G; $O; sweep speed 500 6000 23; export kv kv.csv" > ke 2> kee
ok "export kv: speed, Kv, F_max, pmax, omega, Fm, impacts per s, DTE and the contact, 23 rows" \
   "[ ! -s kee ] && grep -q '^speed\[rpm\],Kv,F_max\[N\],pmax,omega,Fm,impacts\[1/s\],DTE_pp\[um\],DTE_rms\[um\],contact\$' kv.csv && [ \$(grep -c 'in mesh\|teeth separate' kv.csv) = 23 ]"
# plot kv to FILE.png with the session SET: the figure written with N curves, a PNG.
plot_kv() {  # NAME SET FILE N
    if ! command -v gnuplot > /dev/null 2>&1; then
        n=$((n + 1)); echo "ok $n - $1 # SKIP gnuplot not installed"; return
    fi
    "$S" -b --no-init -c "$G; $O; $2; sweep speed 500 6000 23; plot kv to $3" > kp 2> kpe
    ok "$1" "[ ! -s kpe ] && grep -q '^wrote $3 (800x600, $4 curves)' kp \
        && [ \"\$(head -c 4 $3 | od -An -c | tr -d ' ')\" = '211PNG' ]"
}
plot_kv "plot kv to kv.png: two series, in mesh and separated" "set torque 200 Nm" kv.png 2
"$S" -b --no-init -c "sweep omega 1 1.2 3 --transient 2 --keep 2; plot kv" > /dev/null 2> kn; r5=$?
ok "plot kv of a dimensionless sweep says what to run" \
   "[ $r5 = 1 ] && grep -q 'no kv result yet: run .sweep. with a backlash under .mapping operating. or .units engineering. first' kn"

# The closed form of the linear case: constant stiffness, impacts and
# friction off, a TE small enough that the teeth never separate
# (e_a = 0.5 um, eps 0.0125 < Fm): x'' + xi x' + x = Fm + eps w^2 cos(w tau)
# in mesh, P = Fm + A sqrt(1 + (xi w)^2) cos(...), A = eps w^2 /
# sqrt((1 - w^2)^2 + (xi w)^2), so Kv = 1 + A sqrt(1 + (xi w)^2)/Fm.
# Through resonance (5000..12000 rpm is omega 0.59..1.41) the sweep's Kv
# is that to 1e-6 (RK4 at 512 steps gives about 1e-9; the transient of 400
# periods leaves e^(-xi/2 tau) below that).
L='set mesh_stiffness constant impacts off friction off xi 0.1 static_te 0.5 um'
"$S" -b --no-init -c "$G; $O; $L transient 400 keep 50 steps 512; sweep speed 5000 12000 15" \
    -c "export kv lin.csv" > li 2> lie
worst=$(awk -F, '!/^#/ && $1+0 > 0 && $10 == "in mesh" {w = $5; fm = $6;
        A = 0.0125 * w * w / sqrt((1 - w * w) ^ 2 + (0.1 * w) ^ 2);
        k = 1 + A * sqrt(1 + (0.1 * w) ^ 2) / fm; d = ($2 - k) / k; if (d < 0) d = -d;
        if (d > m) m = d; n++} END {printf "%d %.3g", n, m}' lin.csv)
ok "linear case: Kv through resonance is the closed form's to 1e-6 (points, worst: $worst)" \
   "[ ! -s lie ] && awk -v w=\"$worst\" 'BEGIN {split(w, a, \" \"); exit !(a[1] == 15 && a[2] < 1e-6)}'"

# The sweep's DTE (export kv: DTE_pp, DTE_rms, each P-1 point's orbit
# integrated again over a period from its end state) is the closed form's:
# 2 A D_c peak to peak and A D_c/sqrt 2 rms, to 1e-4 (step-end samples
# miss a sine's peak by at most 1.9e-5 of its amplitude at 512 steps, and
# the trapezoids' rms errs by O(1/steps^2)).
dworst=$(awk -F, '!/^#/ && $1+0 > 0 && $10 == "in mesh" {w = $5;
        A = 0.0125 * w * w / sqrt((1 - w * w) ^ 2 + (0.1 * w) ^ 2);
        p = 2 * A * 40; r = A * 40 / sqrt(2); d1 = ($8 - p) / p; d2 = ($9 - r) / r;
        if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2; if (d1 > m) m = d1; if (d2 > m) m = d2; n++}
        END {printf "%d %.3g", n, m}' lin.csv)
ok "linear case: the sweep's DTE peak to peak and rms in um are the closed form's to 1e-4 ($dworst)" \
   "awk -v w=\"$dworst\" 'BEGIN {split(w, a, \" \"); exit !(a[1] == 15 && a[2] < 1e-4)}'"

# And run's line in engineering units, over the kept window: in the linear
# case at 8500 rpm the DTE is 2 A D_c peak to peak and A D_c/sqrt 2 rms,
# Kv the closed form's, to 1e-4 (the samples are the step ends: a sine's
# peak is missed by at most 1 - cos(pi/512) = 1.9e-5 of its amplitude).
"$S" -b --no-init -c "$G; $O; $L steps 512 speed 8500 x0 1.18; show omega; run 700" > lr 2> lre
w=$(awk '$2 == "omega" {print $3}' lr)
line=$(grep '^run: at 8500 rpm, 200 N m, the last 40 periods: dynamic transmission error' lr)
got=$(echo "$line" | sed 's/.*error \([^ ]*\) um peak to peak, \([^ ]*\) um rms; peak mesh force \([^ ]*\) N, Kv \([^ ]*\)$/\1 \2 \4/')
ok "run at 8500 rpm: DTE peak to peak and rms in um and Kv, as the closed form ($got)" \
   "[ ! -s lre ] && [ -n \"$line\" ] && echo $w $got | awk '{w = \$1; A = 0.0125 * w * w / sqrt((1 - w * w) ^ 2 + (0.1 * w) ^ 2);
        fm = 200 / (0.05 * cos(20 * 3.141592653589793 / 180)) / 5.812158e8 / 40e-6;
        k = 1 + A * sqrt(1 + (0.1 * w) ^ 2) / fm; e1 = \$2 / (2 * A * 40) - 1; e2 = \$3 / (A * 40 / sqrt(2)) - 1; e3 = \$4 / k - 1;
        exit !(e1 < 1e-4 && e1 > -1e-4 && e2 < 1e-4 && e2 > -1e-4 && e3 < 1e-4 && e3 > -1e-4)}'"

# A map of speed by torque maps every cell, and names its torque range in
# numbers.
"$S" -b --no-init -c "$G; $O; map speed 2000 6000 3 torque 100 300 2" > mp 2> mpe
ok "map speed 2000 6000 3 torque 100 300 2 under the mapping: 6 cells, the range in N m" \
   "[ ! -s mpe ] && grep -q '^map speed 2000..6000 rpm (3) x torque 100..300 Nm (2)' mp && grep -q '^computed 6 cells' mp"
# map show kv bins each cell's K_v = pmax/Fm(T), Fm(T) = (T/rb)/(k_av D_c)
# with rb = 50 mm cos 20 deg: the legend's lowest and highest ends are the
# smallest and largest of the cells' pmax/Fm (export map) to the 4 digits
# printed; a map without the mapping has no K_v, and says so.
"$S" -b --no-init -c "$G; $O; show derived; map speed 2000 6000 3 torque 100 300 2; map show kv; export map mk.csv" \
    -c "set mapping dimensionless; map omega 1 2 2 Fm 0.1 0.2 2 --transient 2 --keep 2; map show kv" > mk 2> mke; rk=$?
kav3=$(awk '/^mean mesh stiffness k_av/ {print $5; exit}' mk)
kvr=$(awk -F, -v k="$kav3" '!/^#/ && $1+0 > 0 {fm = $2 / (0.05 * cos(20 * 3.141592653589793 / 180)) / (k * 40e-6);
      kv = $15 / fm; if (n == 0 || kv < lo) lo = kv; if (n == 0 || kv > hi) hi = kv; n++}
      END {printf "%.4g..", lo; printf "%.4g", hi}' mk.csv)
ok "map show kv: K_v in bins from the cells' pmax/Fm ($kvr); none without the mapping" \
   "grep -q '^cells show kv' mk && grep -q '^  0 K_v ${kvr%%..*}\\.\\.' mk && grep -q '^  7 K_v .*\\.\\.${kvr##*..} (' mk \
    && [ $rk = 1 ] && grep -q 'map show kv: K_v needs a map with a backlash under mapping operating or units engineering' mke"

# map show dte: each cell's DTE peak to peak in um, its orbit integrated
# again from its end as a sweep point's is; a map's row is a sweep, so the
# row at 300 N m gives the very doubles of sweep speed at 300 N m.
"$S" -b --no-init -c "$G; $O; map speed 2000 6000 3 torque 100 300 2; map show dte; export map md.csv" \
    -c "set torque 300; sweep speed 2000 6000 3; export kv sk.csv" > md3 2> md3e
awk -F, '!/^#/ && $2 == 300 {print $1, $17}' md.csv > mdr
awk -F, '!/^[#s]/ {print $1, $8}' sk.csv > skr
ok "map show dte: the row at 300 N m is sweep speed's DTE_pp, double for double" \
   "[ ! -s md3e ] && grep -q '^cells show dte' md3 && grep -q 'pmax,code,DTE_pp\\[um\\],cell\$' md.csv \
    && [ \$(wc -l < mdr) = 3 ] && cmp -s mdr skr"

# static_te and mesh_damping act through the operating point: under the
# mapping they can be swept (each point's own eps or xi), and a sweep's
# first point starts from rest, so the 8 um point of a static_te sweep at
# 4250 rpm is the 4250 rpm point of a speed sweep at 8 um; without the
# mapping the sweep is refused as changing nothing, saying why.
"$S" -b --no-init -c "$G; $O speed 4250; sweep static_te 8 12 2; sweep table" \
    -c "sweep speed 4250 4500 2; sweep table" -c "set mesh_damping 2000 N s/m; sweep mesh_damping 1000 3000 3" \
    -c "set mapping dimensionless; sweep static_te 4 12 3" > sts 2> stse; rs=$?
p1=$(awk '$1 == 8 && NF > 10 {print $8}' sts); p2=$(awk '$1 == 4250 && NF > 10 {print $8}' sts)
ok "sweep static_te under the mapping: its 8 um point is sweep speed's 4250 rpm point ($p1 = $p2); mesh_damping sweeps too" \
   "[ -n \"$p1\" ] && [ \"$p1\" = \"$p2\" ] && grep -q '^sweep mesh_damping 1000..3000 Ns/m' sts \
    && [ $rs = 1 ] && grep -q 'static_te does not change the dynamics (.*under mapping operating it sets the model' stse"
# Nor can a branch be continued in what follows.
"$S" -b --no-init -c "$G; $O speed 3000; run; orbit; continue omega 0.3" > co1 2> co1e; rc1=$?
ok "continue omega under the mapping is refused, naming speed" \
   "[ $rc1 = 1 ] && grep -q 'continue: omega follows from the operating point under mapping operating (speed sets it)' co1e"

# What follows cannot be swept either.
"$S" -b --no-init -c "$G; $O; sweep omega 0.5 1 3" > /dev/null 2> sw1; r6=$?
ok "sweep omega under mapping operating is refused, naming speed" \
   "[ $r6 = 1 ] && grep -q 'omega follows from the operating point under mapping operating: sweep speed instead' sw1"

# A state saved under the mapping replays: the followed values are not
# written, the operating ones are.
"$S" -b --no-init -c "$G; $O speed 2500; run 10; save s.sd; state" > st1 2>&1
"$S" -b --no-init -c "source s.sd; state" > st2 2>&1
ok "save under mapping operating replays the same state" \
   "[ -s st1 ] && [ \"\$(tail -n 1 st1)\" = \"\$(tail -n 1 st2)\" ] && ! grep -q 'omega=' s.sd"

# Boundary impacts in real time: at 6000 rpm the pair bounces once a
# forcing period (P-1 on the drive flank), so the rate is the mesh
# frequency z1 n/60 = 25 x 100 = 2500 per s exactly, in run, impacts, the
# sweep table and export kv; forces in N are the dimensionless peak times
# k_av D_c (kav from show derived, D_c 40 um), to the 6 digits printed.
"$S" -b --no-init -c "$G; $O speed 6000; run; impacts; show derived" \
    -c "sweep speed 5500 6000 3; sweep table; export kv -" > ir 2> ire
fp=$(awk '/^drive: .* largest peak force/ {print $NF}' ir)
kav2=$(awk '/^mean mesh stiffness k_av/ {print $5}' ir)
want=$(awk -v f="$fp" -v k="$kav2" 'BEGIN {printf "%.6g", f * k * 40e-6}')
ok "run and impacts at 6000 rpm: 2500 boundary impacts per s, peak force $want N" \
   "[ ! -s ire ] && grep -q '^run: boundary impacts 2500 per s (drive 2500, back 0), largest impact force $want N' ir \
    && grep -q '^drive in real time: 2500 impacts per s, largest peak force $want N' ir"
ok "sweep table and export kv give impacts per second (2500 at 6000 rpm)" \
   "grep -q '^# speed\[rpm\] Kv F_max\[N\] pmax omega Fm impacts\[1/s\] DTE_pp\[um\] DTE_rms\[um\] contact' ir \
    && grep -q '^6000 .* 2500 [0-9.]* [0-9.]* teeth_separate' ir && grep -q ' imp/s ' ir \
    && awk '\$1 == 6000 && NF > 11 && \$11 == 2500 {f = 1} END {exit !f}' ir"

# Spectra in Hz: the mesh frequency at 6000 rpm is 25 x 100 = 2500 Hz, so
# harmonic h is at 2500 h Hz; amplitudes of x in um are x-bar D_c (40 um).
"$S" -b --no-init -c "$G; $O speed 6000; run; spectrum x; export spectrum sp.csv" > sx 2> sxe
ok "spectrum x under the mapping: mesh harmonics in Hz, amplitudes in um (x-bar 40 um)" \
   "[ ! -s sxe ] && grep -q 'mesh frequency w_h 2500 Hz' sx \
    && grep -q '^largest components:  1 w_h = 2500 Hz (0.8[0-9]*, 33.[0-9]* um)  2 w_h = 5000 Hz' sx \
    && grep -q '^f\[w_h\],amplitude,f\[Hz\],amplitude\[um\]\$' sp.csv \
    && awk -F, '!/^[#f]/ {d = \$3 - 2500 * \$1; e = \$4 - 40 * \$2; if (d < 0) d = -d; if (e < 0) e = -e;
       if (d > 1e-9 * (\$3 + 1) || e > 1e-12 + 1e-12 * \$4) bad = 1; n++} END {exit bad || n < 100}' sp.csv"

# Mesh damping as C in N s/m: xi = C/(c_xi m_e w_n), so that the model's
# term c_xi xi x' is the force C x'; show derived then gives C back (to the
# 7 digits printed), with either convention; xi follows and cannot be set;
# a saved state replays.
"$S" -b --no-init -c "$G; $O; set mesh_damping 2000 N s/m; show derived; show xi; save md.sd" \
    -c "set xi_factor 2; show derived" -c "set xi 0.1" > md 2> mde; rd=$?
me=$(awk '/^equivalent mass m_e/ {print $4; exit}' md)
wn2=$(awk '/^natural frequency w_n/ {print $4; exit}' md)
xi=$(awk '$2 == "xi" {print $3; exit}' md)
want=$(awk -v m="$me" -v w="$wn2" 'BEGIN {printf "%.6g", 2000 / (m * w)}')
ok "mesh_damping 2000 N s/m: xi = C/(m_e w_n) = $want ($xi), C back in show derived" \
   "[ \"\$(printf '%.6g' $xi)\" = \"$want\" ] \
    && [ \$(grep -c '^damping the model applies C = 2.000000e+03 N s/m' md) = 2 ] \
    && grep -q 'xi [0-9.]* from mesh_damping' md"
ok "set xi under mesh_damping is refused, naming mesh_damping" \
   "[ $rd = 1 ] && grep -q 'set: xi follows from the operating point under mapping operating (set mesh_damping instead' mde"
"$S" -b --no-init -c "source md.sd; show xi" > md2 2> md2e
ok "a state saved with mesh_damping replays the same xi" \
   "[ ! -s md2e ] && grep -q 'mesh_damping=2000Ns/m' md.sd && [ \"\$(awk '\$2 == \"xi\" {print \$3}' md2)\" = \"$xi\" ]"

# Onsets: at 200 N m the teeth separate from 5750 rpm and the back flanks
# never touch; at a light 30 N m they separate earlier and reach the back
# side, which export kv tags and plot kv draws as a third series.
"$S" -b --no-init -c "$G; $O; sweep speed 500 6000 23; sweep table" \
    -c "set torque 30 Nm; sweep speed 500 6000 23; sweep table; export kv lt.csv" > on 2> one
ok "sweep table names the onsets: 200 N m separates from 5750 rpm, no back-side contact; 30 N m reaches the back side" \
   "[ ! -s one ] && grep -q '^onsets (up): teeth separate from 5750 rpm, back-side contact from none\$' on \
    && grep '^onsets (up)' on | sed -n 2p | grep -q 'back-side contact from [0-9]* rpm\$' \
    && grep -q ',back-side contact\$' lt.csv"
plot_kv "plot kv at 30 N m: three series (in mesh, separated, back-side contact)" \
    "set torque 30 Nm" lt.png 3

# units engineering: the same results in um, m/s, N and ms without the
# mapping (the reference pair at backlash 80 um): run's lines, the
# trajectory's and Poincare points' engineering columns (x D_c, tau/w_n,
# x' D_c w_n, P k_av D_c, to 1e-6: the 7 digits show derived prints of w_n
# and k_av), the sweep table's columns and the kv
# table; with units dimensionless (the default) none of them.
U='set backlash 80 um steps 128 transient 100 keep 20'
"$S" -b --no-init -c "$U units engineering; show derived; run; export trajectory ue.csv; export poincare up.csv" \
    -c "sweep omega 1 1.5 3; sweep table; export kv uk.csv" > ue 2> uee
"$S" -b --no-init -c "$U; run; export trajectory ud.csv; sweep omega 1 1.5 3; sweep table" > ud 2> ude
wn4=$(awk '/^natural frequency w_n/ {print $4; exit}' ue)
kav4=$(awk '/^mean mesh stiffness k_av/ {print $5; exit}' ue)
bad=$(awk -F, -v w="$wn4" -v k="$kav4" '!/^#/ && $1 + 0 > 0 {
        if (!(r($7, $1 * 1e3 / w) && r($8, $2 * 40) && r($9, $3 * 40e-6 * w) && r($10, $4 * k * 40e-6))) b++; n++}
        function r(a, e) { d = a - e; if (d < 0) d = -d; return d <= 1e-6 * (e < 0 ? -e : e) + 1e-300 }
        END {print (n > 100 ? b + 0 : "few")}' ue.csv)
ok "units engineering: trajectory columns t[ms], dte[um], vel[m/s], F[N] from tau, x, v, force" \
   "[ ! -s uee ] && grep -q '^tau,x,v,force,k,mode,t\\[ms\\],dte\\[um\\],vel\\[m/s\\],F\\[N\\],state\$' ue.csv && [ \"$bad\" = 0 ] \
    && grep -q '^m,x,v,dte\\[um\\],vel\\[m/s\\],mode\$' up.csv"
ok "units engineering: run's line at the speed and torque omega and Fm mean, sweep table and kv" \
   "grep -q '^run: at 2.22489e+06 rpm, 632.376 N m, the last 20 periods: dynamic transmission error' ue \
    && grep -q ' F_max .* Kv .* DTE_pp ' ue && grep -q '^omega,Kv,F_max\\[N\\]' uk.csv"
ok "units dimensionless (the default): none of them" \
   "[ ! -s ude ] && ! grep -q '^run: at ' ud && ! grep -q 'F_max' ud && grep -q '^tau,x,v,force,k,mode,state\$' ud.csv"

# The issue's line without the mapping: sweep speed then moves only the
# friction law (omega and Fm held), and says so; no kv table to draw.
"$S" -b --no-init -c "$G; set torque 200 N m backlash 80 um; sweep speed 500 6000 3 --transient 2 --keep 2" \
    -c "map speed 500 600 2 torque 100 200 2 --transient 2 --keep 2" \
    -c "map speed 500 600 2 omega 1 2 2 --transient 2 --keep 2" \
    -c "set friction off; sweep torque 100 200 2 --transient 2 --keep 2" -c "plot kv script -" > nm1 2> nm1e; r=$?
ok "sweep speed and map speed torque under mapping dimensionless say that only friction moves" \
   "[ $r = 1 ] && grep -q '^note: under mapping dimensionless speed reaches the model only through the friction law (omega 1.2 and Fm 0.5 held)' nm1 \
    && grep -q '^note: under mapping dimensionless speed and torque reach the model only through the friction law (omega 1.2 and Fm 0.5 held)' nm1 \
    && grep -q '^note: under mapping dimensionless speed reaches the model only through the friction law (Fm 0.5 held)' nm1 \
    && grep -q '^note: under mapping dimensionless and friction off torque changes nothing in the model' nm1 \
    && [ \$(grep -c '^note:' nm1) = 4 ] && grep -q 'plot: no kv result yet' nm1e"

# Figures in engineering units (sess_units_eng with a backlash): the
# trajectory figures draw the columns t [ms], dte [um], vel [m/s], F [N],
# and their extras are scaled alike: the backlash line of the phase
# portrait at x = D_c = b/2 = 40 um, the Poincare points on the orbit at
# the Poincare table's dte and vel, the bifurcation diagram's points at
# x D_c; with the paper's units none of this.  Read from the scripts (the
# data blocks are what gnuplot draws).
P="$G; set mapping operating torque 200 Nm static_te 8 um xi 0.07 steps 128 transient 100 keep 5 speed 6000"
"$S" -b --no-init -c "$P; run; plot phase script ph.gp; export poincare pp.csv; plot history script hi.gp" \
    -c "plot history force script hf.gp; plot episode script ep.gp" > pe 2> pee
"$S" -b --no-init -c "$G; set mapping operating torque 200 Nm static_te 8 um xi 0.07 speed 6000 keep 20" \
    -c "run; plot poincare script pc.gp" > /dev/null 2>&1
# The blocks of a script: block K's rows as "x y".
blk() { awk -v k="$2" '/^\$d[0-9]+ << EOD$/ {b++; on = 1; next} /^EOD$/ {on = 0; next}
             on && b == k && NF >= 2 {print $1, $2}' "$1"; }
blk ph.gp 3 > ph3
blk ph.gp 2 > ph2
ok "plot phase in engineering units: x in um, x' in m/s, the backlash line at b/2 = 40 um" \
   "[ ! -s pee ] && grep -q '^set xlabel \"transmission error {/:Italic x} (µm)\"' ph.gp \
    && grep -q '^set ylabel \"velocity {/:Italic x.*} (m/s)\"' ph.gp \
    && [ \"\$(awk '{print \$1}' ph3 | sort -u)\" = 40 ] && grep -q 'title \"backlash {/:Italic b}/2\"' ph.gp"
bad=$(awk -F, 'NR == FNR { if (!/^#/ && $1 + 0 > 0) { x[++n] = $4; v[n] = $5 }; next }
        { m++; if (m > n || d($1, x[m]) > 1e-9 * (1 + (x[m] < 0 ? -x[m] : x[m])) \
                  || d($2, v[m]) > 1e-9 * (1 + (v[m] < 0 ? -v[m] : v[m]))) b++ }
        function d(a, e) { a -= e; return a < 0 ? -a : a }
        END { print (n > 0 && m == n ? b + 0 : "count " m " of " n) }' pp.csv FS=' ' ph2)
ok "plot phase: its Poincare points are the Poincare table's dte and vel ($bad)" "[ \"$bad\" = 0 ]"
ok "plot history in engineering units: time in ms, dte in um; force in N" \
   "grep -q '^set xlabel \"time {/:Italic t} (ms)\"' hi.gp && grep -q '(µm)\"\$' hi.gp \
    && grep -q '^set ylabel \"force {/:Italic F} (.*N)\"' hf.gp"
ok "plot episode in engineering units: contact force in N over t in ms, the instants in ms" \
   "grep -q '^set ylabel \"contact force {/:Italic F} (.*N)\"' ep.gp \
    && grep -q 'impact episode at {/:Italic t} = [0-9.]*–[0-9.]* ms (period [0-9]*)' ep.gp"
# A P-1 orbit's Poincare points (512 steps, 500 periods of transient)
# differ in their last bits only: the figure
# gets a range around them (gnuplot would take the range for an empty one).
ok "plot poincare of a P-1 orbit: in um and m/s, with ranges about its one point" \
   "grep -q '(µm)' pc.gp && grep -q '^set xrange \[' pc.gp && grep -q '^set yrange \[' pc.gp"
"$S" -b --no-init -c "$P; sweep speed 5000 6000 5; plot bifurcation script bf.gp; export bifurcation bf.csv" > be 2> bee
bad=$(awk -F, 'NR == FNR { if (!/^#/ && $1 + 0 > 0) { x[++n] = $2 * 40 }; next }
        { m++; d = $2 - x[m]; if (d < 0) d = -d; if (m > n || d > 1e-9 * (1 + (x[m] < 0 ? -x[m] : x[m]))) b++ }
        END { print (n > 0 && m == n ? b + 0 : "count " m " of " n) }' bf.csv FS=' ' \
        "$(blk bf.gp 1 > bf1; echo bf1)")
ok "plot bifurcation in engineering units: the Poincare x times D_c = 40 um, over the speed ($bad)" \
   "[ ! -s bee ] && grep -q '^set ylabel \"Poincaré {/:Italic x} (µm)\"' bf.gp && [ \"$bad\" = 0 ] \
    && grep -q '^set xlabel \"{/:Italic n}_1 (rpm)\"' bf.gp"
# --branches over a bifurcation diagram in um: the branches (continue, in
# x-bar) scaled by the same D_c as the sweep's points; the branch starts at
# the orbit of the sweep's point at xi 0.07, so at its dte.
"$S" -b --no-init -c "$G; set mapping operating torque 200 Nm static_te 8 um xi 0.07 speed 6000" \
    -c "sweep xi 0.05 0.09 3 --keep 5; run; orbit; continue xi 0.09; plot bifurcation --branches script br.gp" > /dev/null 2>&1
ys=$(blk br.gp 1 | awk '$1 == 0.07 {print $2; exit}'); yb=$(blk br.gp 2 | awk 'NR == 1 && $1 == 0.07 {print $2}')
ok "plot bifurcation --branches in um: the branch at the sweep's point ($yb, $ys um)" \
   "[ -n \"$ys\" ] && [ -n \"$yb\" ] && awk -v a=\"$ys\" -v b=\"$yb\" 'BEGIN { d = a - b; exit !(a > 1 && (d < 0 ? -d : d) < 1e-6 * a) }'"
"$S" -b --no-init -c "set backlash 80 um steps 128 transient 100 keep 5; run; plot phase script pd.gp" > /dev/null 2>&1
ok "the paper's units (units dimensionless, no mapping): the phase portrait in x-bar" \
   "grep -q '^set xlabel \"displacement ' pd.gp && ! grep -q 'µm' pd.gp"
# The text plots alike: phase and poincare in um and m/s, history over ms
# (its x axis ends at the run's last instant, 105 periods of 0.4 ms).
COLUMNS=80 "$S" -b --no-init -c "$P plot_height 10; run; phase; history x --periods 2; history force; poincare" \
    -c "sweep speed 5000 6000 3; bifurcation; bifurcation v" > tp 2> tpe
ok "the text plots in engineering units: phase, poincare, bifurcation in um and m/s, history in ms" \
   "[ ! -s tpe ] && grep -q '^ *x (transmission error, um)\$' tp && grep -q '^ *t (ms)\$' tp \
    && grep -q '^force (N)\$' tp && grep -q '^ *x (um)\$' tp && [ \$(grep -c \"^x' (m/s)\$\" tp) = 2 ] \
    && grep -q ' 42.0\$' tp && grep -q '^x (um) at t = m/f_h\$' tp && grep -q \"^x' (m/s) at t = m/f_h\$\" tp"
if command -v gnuplot > /dev/null 2>&1; then
    "$S" -b --no-init -c "$P; run; plot phase to ph.png; plot episode to ep.png" > pg 2> pge
    ok "plot phase and episode to PNG in engineering units: real PNG files" \
       "[ ! -s pge ] && [ \"\$(head -c 4 ph.png | od -An -c | tr -d ' ')\" = '211PNG' ] \
        && [ \"\$(head -c 4 ep.png | od -An -c | tr -d ' ')\" = '211PNG' ]"
else
    n=$((n + 1)); echo "ok $n - PNG figures in engineering units # SKIP gnuplot not installed"
fi

# A reset the operating point refuses names it, not the gear pair.
"$S" -b --no-init -c "set backlash 40um speed 3000; set mapping operating; reset speed" \
    > /dev/null 2> rse
ok "reset refused by mapping operating: named so (it said 'gear pair refused')" \
   "grep -q 'reset: mapping operating: speed 1000 rpm gives omega' rse && ! grep -q 'gear pair' rse"

echo "1..$n"
exit $fail
