#!/bin/sh
# reproduce.sh - the paper's with-impact findings under each reading of the
# model: runs the command files of data/paper, reads what the program
# printed, judges each finding by the rule stated next to it, and writes
# the report (doc/REPRODUCTION.md) or a TAP regression for one reading.
#
#   reproduce.sh [-o FILE.md] [READING...]   report (stdout without -o);
#                                            default: every shipped reading
#   reproduce.sh --tap READING EXPECT       TAP: the quick findings (Table 9
#                                            and section 4.4) of READING
#                                            against the file EXPECT, which
#                                            lists "FINDING match|miss"
#
# Environment: SPURDYN (the program, default src/spurdyn), SD_DATA (the
# data directory, default data).  Nothing here knows a result: every value
# comes from the program's output for the reading under test.
set -u
SPURDYN=${SPURDYN:-src/spurdyn}
DATA=${SD_DATA:-data}
case $SPURDYN in /*) ;; *) SPURDYN=$PWD/$SPURDYN ;; esac
case $DATA in /*) ;; *) DATA=$PWD/$DATA ;; esac
PAPER=$DATA/paper
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT

# ---- running and reading the program's output ----

# run SETUP FILE PROTO: run data/paper/FILE after the commands SETUP (a
# reading, and for an S1 column `set impacts full`) in a fresh directory
# $tmp/w (its exports land there); stdout in $tmp/w/out.  PROTO is the
# start protocol: "rest" runs the file as it declares itself, "noimpact"
# runs it with every `start rest` replaced by `start noimpact` and every
# sweep's `--start continue` by `--start noimpact`.  Fails when the
# program does.
run() {
    rm -rf "$tmp/w" && mkdir "$tmp/w" || return 1
    if [ "$3" = rest ]; then cp "$PAPER/$2" "$tmp/w/$2"
    else sed -e "s/^start rest\$/start $3/" -e "s/--start continue/--start $3/" \
             "$PAPER/$2" > "$tmp/w/$2"
    fi || return 1
    (cd "$tmp/w" && "$SPURDYN" -b -e --no-init -c "$1" "$2" \
        > out 2> err) || { sed 's/^/# /' "$tmp/w/err" >&2; return 1; }
}
# motion N: the motion type of the N-th `period` in the output.
motion() { awk -v n="$1" '/^motion: /{if (++k == n) {print $2; exit}}' "$tmp/w/out"; }
# amp FILE: half the peak-to-peak displacement of an exported history.
amp() {
    awk '!/^#/ {if (n++ == 0 || $2 > hi) hi = $2; if (n == 1 || $2 < lo) lo = $2}
         END {if (n) printf "%.6g\n", (hi - lo)/2}' "$tmp/w/$1"
}
# visited FILE MODE: 1 when the exported history has a sample in MODE.
visited() { awk -v m="$2" '!/^#/ && $7 == m {f = 1; exit} END {print f + 0}' "$tmp/w/$1"; }
# count N NAME: drive-side value of the count NAME in the N-th `impacts`
# block ("  NAME ... DRIVE BACK"), with its '+' when still open at the end
# (awk's numeric comparisons read "500+" as 500; an exact count never
# matches an open one).
count() {
    awk -v n="$1" -v c="$2" '/^impacts (off|boundary|full)/ {k++}
        k == n && $1 == c {print $(NF - 1); exit}' "$tmp/w/out"
}
# at_start N / in_window N: the reading's count ($C) at start-up (its
# _startup variant where it has one) or over the kept window (_max).
at_start() { v=$(count "$1" "${C}_startup"); [ -n "$v" ] || v=$(count "$1" "$C"); echo "$v"; }
in_window() { v=$(count "$1" "${C}_max"); [ -n "$v" ] || v=$(count "$1" "$C"); echo "$v"; }
# transient: periods to steady state of the first `transient`, or "-".
transient() {
    awk '/^transient: / {if ($2 ~ /^[0-9]+$/) print $2; else print "-"; exit}' "$tmp/w/out"
}
# moves: the changes listed by `sweep transitions` (the rows between its
# header and the "N transitions" line) as "VALUE FROM TO REGION_CHANGED
# TO_REGION" lines, FROM and TO being motion types.  A chain of motion
# changes through states that are only slow convergence next to a
# bifurcation (converging, quasi-periodic, unresolved) within less than one
# grid step is one change A -> B at the chain's middle: near a period
# doubling a multiplier approaches -1 and the points converge too slowly
# for the window on both sides of it.
moves() {
    awk '
        function slow(t) { return t == "converging" || t == "quasi-periodic" || t == "unresolved" }
        function flush() { if (cn) { print (c0 + c1) / 2, cf, ct, creg, crr; cn = 0 } }
        /^transitions of / {on = 1; if (match($0, /step [0-9.e+-]+/)) h = substr($0, RSTART + 5, RLENGTH - 5) + 0; next}
        on && /^[0-9]+ transitions/ {on = 0}
        on && $1 ~ /^[0-9.]+$/ {
            for (i = 1; i <= NF; i++) if ($i == "->") break
            v = $1; f = $4; t = $(i + 1); reg = ($3 ~ /region/) ? 1 : 0; rr = $(i + 3)
            if (cn && f == ct && slow(f) && v - c0 < h) {   # the chain goes on
                c1 = v; ct = t; creg = creg || reg; crr = rr
                if (!slow(t)) flush()
                next
            }
            flush()
            if (slow(t) && !slow(f)) {c0 = c1 = v; cf = f; ct = t; creg = reg; crr = rr; cn = 1; next}
            print v, f, t, reg, rr
        }
        END {flush()}' "$tmp/w/out"
}
# crit FROM TO first|last: omega of the first (last) motion change FROM ->
# TO of `moves`.
crit() {
    moves | awk -v a="$1" -v b="$2" -v w="$3" '
        $2 == a && $3 == b {v = $1; if (w == "first") {print v; found = 1; exit}}
        END {if (!found && v != "") print v}'
}
# near KIND A B REF: the value nearest REF among the changes of `moves` of
# KIND: "motion" (from motion A to motion B), "region" (any change of the
# impact region), "toregion" (a region change into exactly region A).
near() {
    moves | awk -v k="$1" -v a="$2" -v b="$3" -v r="$4" '
        {
            ok = (k == "motion" && $2 == a && $3 == b) || (k == "region" && $4 == 1) ||
                 (k == "toregion" && $4 == 1 && $5 == a)
            d = $1 - r; if (d < 0) d = -d
            if (ok && (best == "" || d < bd)) {best = $1; bd = d}
        }
        END {if (best != "") print best}'
}
# sequence N: the motion types of the N-th `sweep table` of the output in
# grid order, runs of one type folded ("P-1 P-2 P-4 chaos ..."); a
# quasi-periodic, converging or unresolved label at a single grid point (slow
# convergence next to a bifurcation) is left out before folding.
sequence() {
    awk -v n="$1" '$1 == "omega" && $2 == "lambda" {k++; next}
        k == n && $1 ~ /^[0-9.]+$/ && NF >= 9 {
            if ($9 == t[r]) c[r]++; else {r++; t[r] = $9; c[r] = 1}
        }
        k == n && NF == 0 {k++}
        END {
            for (i = 1; i <= r; i++) {
                if (c[i] == 1 && (t[i] == "quasi-periodic" || t[i] == "unresolved" || t[i] == "converging")) continue
                if (t[i] != last) {printf "%s%s", sep, t[i]; sep = " "; last = t[i]}
            }
            print ""
        }' "$tmp/w/out"
}
# The count a reading takes for the paper's "consecutive boundary impacts"
# (`reading show`, line "count: NAME"); episode when it names none.
reading_count() {
    c=$("$SPURDYN" -b --no-init -c "reading show $1" 2>/dev/null | sed -n 's/^ *count: *\([a-z_]*\).*/\1/p')
    echo "${c:-episode}"
}

# ---- judging ----
# Each judge prints "match|miss VALUE" for one finding.
# within X REF FACTOR: 1 when REF/FACTOR <= X <= REF*FACTOR; a count still
# open ("N+") is a lower bound, not a value, and is never within.
within() {
    awk -v x="$1" -v r="$2" -v f="$3" 'BEGIN {print (x ~ /^[0-9.eE+-]*[0-9]$/ && x + 0 >= r / f && x + 0 <= r * f) ? 1 : 0}'
}
verdict() { if [ "$1" = 1 ]; then echo "match $2"; else echo "miss $2"; fi; }

# Findings, in report order: id|statement|command file.
FINDINGS='t9.1.motion|Table 9 (0.5, 1.2, 0.05, 0.12): period-1|table9-case1.sd
t9.1.remark|  amplitude slightly larger than without impacts (ratio in (1, 1.25])|table9-case1.sd
t9.2.motion|Table 9 (0.08, 1.2, 0.5, 0.12): period-2|table9-case2.sd
t9.2.remark|  three consecutive boundary impacts; disengagement and boundary impacts occur|table9-case2.sd
t9.3.motion|Table 9 (0.005, 1.2, 0.3, 0.12): chaos|table9-case3.sd
t9.3.remark|  without back-side contact (no back-side meshing in the window)|table9-case3.sd
t9.4.motion|Table 9 (0.005, 1.2, 0.9, 0.9): period-3|table9-case4.sd
t9.4.remark|  smaller amplitude than without impacts|table9-case4.sd
s44.transient|4.4: steady state after 221 meshing cycles (within x1.5)|s44-startup.sd
s44.count|4.4: 21 consecutive boundary impacts at start-up (within x1.5)|s44-startup.sd
s44.more|4.4: markedly more at xi = 0.02 (at least 1.5 times)|s44-startup.sd
s47.falls|4.7: the count falls with xi (0.055 vs 0.7) by at least 3x|s47-damping.sd
s47.values|4.7: 19, 13, 10, 3, 2 at xi 0.055 ... 0.7 (four of five within x1.5)|s47-damping.sd
t10.p1p2|Table 10: P-1 -> P-2 at omega 1.024 (within 5 %)|table10-omega.sd
t10.p2p1|Table 10: final P-2 -> P-1 at omega 1.686 (within 5 %)|table10-omega.sd
t10.r0612|Table 10: 0.612 boundary-impact region changes (a region change within 5 %)|table10-omega.sd
t10.r0703|Table 10: 0.703 impacts move from the double- to the single-tooth region (within 5 %)|table10-omega.sd
t10.r1041|Table 10: 1.041 impact region changes (within 5 %)|table10-omega.sd
t10.r121|Table 10: 1.21 boundary impacts only in the single-tooth region (within 5 %)|table10-omega.sd
t10.p2p4|Table 10: 1.242 P-2 -> P-4 (within 5 %)|table10-omega.sd
t10.p4p8|Table 10: 1.281 P-4 -> P-8 (within 5 %)|table10-omega.sd
t10.p8ch|Table 10: 1.285 P-8 -> chaos (within 5 %)|table10-omega.sd
t10.chp6|Table 10: 1.313 chaos -> P-6 (within 5 %)|table10-omega.sd
t10.p6p12|Table 10: 1.33 P-6 -> P-12 (within 5 %)|table10-omega.sd
t10.p12ch|Table 10: 1.333 P-12 -> chaos (within 5 %)|table10-omega.sd
t10.chp2|Table 10: 1.661 chaos -> P-2 (within 5 %)|table10-omega.sd
t10.noimpact|Table 10 without impacts: P-1 -> P-2 -> P-4 -> chaos -> reverse doubling -> P-1 (starts P-1 P-2 P-4, chaos, ends P-2 P-1)|table10-omega.sd
t9.noimpact|Table 9 without impacts: P-1, P-2, chaos with back-side contact, P-3|table9-case1.sd'

# judge_file READING SETUP PROTO FILE: judge every finding of FILE; prints
# "ID verdict value" lines.  The no-impact column is gathered from the four
# case files.
judge_file() {
    r=$1; f=$4
    run "$2" "$f" "$3" || { grep "|$f\$" <<EOF | cut -d'|' -f1 | sed 's/$/ miss (error)/'
$FINDINGS
EOF
        return; }
    C=$(reading_count "$r")
    case $f in
    table9-case*)
        c=${f#table9-case}; c=${c%.sd}
        m1=$(motion 1); m0=$(motion 2)
        case $c in 1) want=P-1 ;; 2) want=P-2 ;; 3) want=chaos ;; 4) want=P-3 ;; esac
        [ "$m1" = "$want" ]; echo "t9.$c.motion $(verdict $((1 - $?)) "$m1")"
        a1=$(amp with-impacts.dat); a0=$(amp no-impacts.dat)
        ratio=$(awk -v a="$a1" -v b="$a0" 'BEGIN {printf "%.4f", a / b}')
        case $c in
        1) ok=$(awk -v q="$ratio" 'BEGIN {print (q > 1.0005 && q <= 1.25) ? 1 : 0}')
           echo "t9.1.remark $(verdict "$ok" "amplitude ratio $ratio")" ;;
        2) n=$(in_window 1)
           gap=$(visited with-impacts.dat gap); imp=$(visited with-impacts.dat impact_d)
           ok=$([ "$n" = 3 ] && [ "$gap" = 1 ] && [ "$imp" = 1 ] && echo 1 || echo 0)
           echo "t9.2.remark $(verdict "$ok" "count ${n:--} ($C), gap $gap, impacts $imp")" ;;
        3) bm=$(visited with-impacts.dat mesh_k); bi=$(visited with-impacts.dat impact_k)
           echo "t9.3.remark $(verdict $((1 - bm)) "back meshing $bm, back impacts $bi")" ;;
        4) ok=$(awk -v q="$ratio" 'BEGIN {print (q < 0.9995) ? 1 : 0}')
           echo "t9.4.remark $(verdict "$ok" "amplitude ratio $ratio")" ;;
        esac
        # The no-impact column: case 3 must also mesh on the back side.
        bm0=$(visited no-impacts.dat mesh_k); [ "$c" = 3 ] || bm0=0
        echo "noimp.$c $m0 $bm0"
        ;;
    s44-startup.sd)
        t=$(transient)
        echo "s44.transient $(verdict "$(within "$t" 221 1.5)" "$t")"
        n1=$(at_start 1); n2=$(at_start 2)
        echo "s44.count $(verdict "$(within "$n1" 21 1.5)" "${n1:--} ($C)")"
        ok=$(awk -v a="$n1" -v b="$n2" 'BEGIN {print (a != "" && b != "" && b + 0 >= 1.5 * a && b + 0 > a) ? 1 : 0}')
        echo "s44.more $(verdict "$ok" "${n2:--} at 0.02")"
        ;;
    s47-damping.sd)
        vals=""; hits=0; i=1
        for ref in 19 13 10 3 2; do
            n=$(at_start $i); vals="$vals ${n:--}"
            [ "$(within "$n" $ref 1.5)" = 1 ] && hits=$((hits + 1))
            eval "n$i=\${n:-}"; i=$((i + 1))
        done
        ok=$(awk -v a="$n1" -v b="$n5" 'BEGIN {print (a != "" && b != "" && a + 0 >= 3 * b && a + 0 > 0) ? 1 : 0}')
        echo "s47.falls $(verdict "$ok" "${n1:--} -> ${n5:--} ($C)")"
        echo "s47.values $(verdict $([ $hits -ge 4 ] && echo 1 || echo 0) "$(echo $vals | tr ' ' '/'), $hits of 5")"
        ;;
    table10-omega.sd)
        a=$(crit P-1 P-2 first); b=$(crit P-2 P-1 last)
        echo "t10.p1p2 $(verdict "$(within "${a:--}" 1.024 1.05)" "${a:--}")"
        echo "t10.p2p1 $(verdict "$(within "${b:--}" 1.686 1.05)" "${b:--}")"
        # The other critical values: the nearest change of the same kind.
        for spec in "r0612 region - - 0.612" "r0703 toregion drive-single - 0.703" \
                    "r1041 region - - 1.041" "r121 toregion drive-single - 1.21" \
                    "p2p4 motion P-2 P-4 1.242" "p4p8 motion P-4 P-8 1.281" \
                    "p8ch motion P-8 chaos 1.285" "chp6 motion chaos P-6 1.313" \
                    "p6p12 motion P-6 P-12 1.33" "p12ch motion P-12 chaos 1.333" \
                    "chp2 motion chaos P-2 1.661"; do
            set -- $spec
            v=$(near "$2" "$3" "$4" "$5")
            echo "t10.$1 $(verdict "$(within "${v:--}" "$5" 1.05)" "nearest ${v:--}")"
        done
        # Without impacts: period doubling to chaos and back to P-1.
        q=$(sequence 2)
        ok=$(echo "$q" | awk '{s = " " $0 " "; print (s ~ /^ P-1 P-2 P-4 .*chaos.* P-2 P-1 $/) ? 1 : 0}')
        echo "t10.noimpact $(verdict "$ok" "$(echo "$q" | cut -c1-90)")"
        ;;
    esac
}

# judge COLUMN SETUP PROTO [FILES]: every finding of the column (a reading,
# or READING+S1) into $tmp/res.COLUMN.PROTO.
judge() {
    col=$1; setup=$2; proto=$3; shift 3
    r=${col%+S1}
    out=$tmp/res.$col.$proto; : > "$out"
    for f in "$@"; do judge_file "$r" "$setup" "$proto" "$f" >> "$out"; done
    # The no-impact column of Table 9 from the four case files.
    if grep -q '^noimp\.' "$out"; then
        set -- $(awk '/^noimp\./ {printf "%s%s ", $2, ($3 ? "+back" : "")}' "$out")
        ok=$([ "$*" = "P-1 P-2 chaos+back P-3" ] && echo 1 || echo 0)
        echo "t9.noimpact $(verdict "$ok" "$(echo "$*" | tr ' ' '/')")" >> "$out"
    fi
}

ALL_FILES='table9-case1.sd table9-case2.sd table9-case3.sd table9-case4.sd s44-startup.sd s47-damping.sd table10-omega.sd'

if [ "${1:-}" = --tap ]; then
    r=$2; expect=$3
    judge "$r" "reading $r" rest table9-case1.sd table9-case2.sd table9-case3.sd table9-case4.sd s44-startup.sd
    n=0
    while read -r id want; do
        case $id in ''|'#'*) continue ;; esac
        n=$((n + 1))
        got=$(awk -v i="$id" '$1 == i {print; exit}' "$tmp/res.$r.rest")
        v=$(echo "$got" | cut -d' ' -f2); val=$(echo "$got" | cut -d' ' -f3-)
        if [ "$want" = match ]; then
            [ "$v" = match ] && echo "ok $n - $r $id: $val" || echo "not ok $n - $r $id: no longer reproduced: $val"
        else
            # A known miss: TODO, so that a reading change that fixes it shows up.
            [ "$v" = match ] && echo "ok $n - $r $id: now reproduced ($val) # TODO known miss; update $expect" \
                             || echo "not ok $n - $r $id: $val # TODO known miss"
        fi
    done < "$expect"
    echo "1..$n"
    exit 0
fi

outfile=""
if [ "${1:-}" = -o ]; then outfile=$2; shift 2; fi
if [ $# -eq 0 ]; then
    set -- $("$SPURDYN" -b --no-init -c 'reading list' | awk '{sub(/^\*/, ""); print $1}')
fi
readings="$*"
# The S1 columns: every reading with a contact law, with the switching
# impacts in the equation of motion (`impacts full`, MODEL.md 6.4).
s1cols=""
for r in $readings; do [ "$r" = noimpact ] || s1cols="$s1cols $r+S1"; done
setup_of() { case $1 in *+S1) echo "reading ${1%+S1}; set impacts full" ;; *) echo "reading $1" ;; esac; }
# (The loop's variable is cols_at: judge_file's own variables are global.)
for cols_at in $readings $s1cols; do
    judge "$cols_at" "$(setup_of "$cols_at")" rest $ALL_FILES
    judge "$cols_at" "$(setup_of "$cols_at")" noimpact $ALL_FILES
done

# protocol ID: the start protocol of a finding's first line.
protocol() { case $1 in t10.*) echo "continuation in omega" ;; *) echo "rest" ;; esac; }
# cell COLUMN PROTO ID: one cell of the table.
cell() {
    got=$(awk -v i="$3" '$1 == i {print; exit}' "$tmp/res.$1.$2")
    v=$(echo "$got" | cut -d' ' -f2); val=$(echo "$got" | cut -d' ' -f3- | sed 's/|/\\|/g')
    if [ "$v" = match ]; then printf ' **yes** %s |' "$val"; else printf ' no: %s |' "${val:--}"; fi
}
# t10_score TITLE REGEX OF COLUMNS...: Table 10's matches among the findings
# whose id matches REGEX, a line per protocol.
t10_score() {
    title=$1; re=$2; of=$3; shift 3
    for pr in rest noimpact; do
        case $pr in rest) what="continuation" ;; *) what="noimpact" ;; esac
        printf '| %s | | %s |' "$title" "$what"
        for c in "$@"; do printf ' %s/%s |' "$(grep -E "$re" "$tmp/res.$c.$pr" | grep -c ' match ')" "$of"; done
        echo
    done
}
# table COLUMNS...: the findings, a line per protocol, and the scores.
table() {
    printf '| finding | file | start |'; for c in "$@"; do printf ' %s |' "$c"; done; echo
    printf '|---|---|---|'; for c in "$@"; do printf '%s' '---|'; done; echo
    echo "$FINDINGS" | while IFS='|' read -r id text file; do
        printf '| %s | %s | %s |' "$text" "$file" "$(protocol "$id")"
        for c in "$@"; do cell "$c" rest "$id"; done
        echo
        printf '|   (the same, from the no-impact attractor) | | noimpact |'
        for c in "$@"; do cell "$c" noimpact "$id"; done
        echo
    done
    for pr in rest noimpact; do
        case $pr in rest) what="from rest (the declared protocol)" ;;
                    *) what="from the no-impact attractor" ;; esac
        printf '| **score** %s, of the 13 findings of Table 9, 4.4, 4.7 | | %s |' "$what" "$pr"
        for c in "$@"; do
            n=$(grep -E '^(t9\.[1-4]|s44|s47)\.' "$tmp/res.$c.$pr" | grep -c ' match ')
            printf ' **%s/13** |' "$n"
        done
        echo
    done
    t10_score "Table 10 (P-1 -> P-2, final P-2 -> P-1)" '^t10\.(p1p2|p2p1) ' 2 "$@"
    t10_score "Table 10, all thirteen critical values" '^t10\.(p|r|c)' 13 "$@"
}
# coexist COLUMNS...: the Table 9 cases whose motion differs between the
# two starts: two attractors at one point (a label that is no attractor,
# unresolved or converging, proves nothing and is left out).  Under the
# first column (the default reading) the basins of the point follow.
coexist() {
    first=$1
    for c in "$@"; do
        for k in 1 2 3 4; do
            a=$(awk -v i="t9.$k.motion" '$1 == i {print $3; exit}' "$tmp/res.$c.rest")
            b=$(awk -v i="t9.$k.motion" '$1 == i {print $3; exit}' "$tmp/res.$c.noimpact")
            case "$a $b" in *unresolved*|*converging*|" "*|*" ") continue ;; esac
            [ "$a" != "$b" ] || continue
            echo "- Table 9 case $k under \`$c\`: $a from rest, $b from the no-impact attractor."
            [ "$c" = "$first" ] && basins_of "$c" "table9-case$k.sd"
        done
    done
}
# basins_of COLUMN FILE: the attractors of a 21 x 21 grid of starts
# (x0, v0) in [-2, 2]^2 at FILE's point, as an indented list.
basins_of() {
    pt=$(grep -m 1 '^set Fm' "$PAPER/$2")
    cmd="$(setup_of "$1"); $pt; basins x -2 2 21 v -2 2 21 --transient 300 --keep 100"
    echo "  \`basins x -2 2 21 v -2 2 21 --transient 300 --keep 100\` there:"
    "$SPURDYN" -b -e --no-init -c "$cmd" 2>/dev/null |
        awk '/^attractors / {on = 1; next} on && /^  / {sub(/^ +/, ""); sub(/ +from x0.*/, ""); print "  - " $0}'
}

report() {
    cat <<EOF
# Reproducing the paper's with-impact findings

Generated by \`make reproduce\` (tests/reproduce.sh) from the command files
in data/paper, one run per reading and start protocol: do not edit by hand.
Each row is a finding of the paper as stated there; each cell is what
spurdyn gives under that reading (\`reading NAME\`, doc/MODEL.md "Readings of
the impact model"), marked **yes** where it reproduces the finding by the
rule in the row.  To see a cell: \`spurdyn -b -c 'reading NAME'
data/paper/FILE\`.  Counts of consecutive impacts use the count each
reading names (doc/MODEL.md §7, "Counts of consecutive boundary impacts"; a
'+' marks a run still open at the end, which never ended); the score counts
the thirteen findings of Table 9 and sections 4.4 and 4.7.  Which reading is
the default and why, and what was tried for the findings no reading
reaches: doc/MODEL.md §6.6.  Some verdicts depend on the integrator's
last digits: a change of the located event times below 1e-13 (a fix to
the event locator's first guess) changed 64 rows of this report and one
**yes**.  Those were the runs that end in a long chaotic transient or in
one of several coexisting attractors: Table 9 cases 3 and 4, the counts of
4.4 and 4.7 from the no-impact attractor, and most of Table 10's critical
values.  Read those rows as fragile: their verdicts say which attractor
one run reached, not what the model does.

**Start protocol** (doc/MODEL.md §7.5, column "start").  The paper never
states its initial conditions; the only start it describes is the start-up
of §4.4, gears at rest whose teeth then reach the drive-side boundary.
Every command file therefore declares \`start rest\` before each run, for
every finding alike, and the score is taken under it.  The second line of
each run-based finding starts the same runs from the attractor of the
no-impact model at the same parameters (\`start noimpact\`: the no-impact
model's state after \`transient\` periods from rest); the harness makes it
by replacing each \`start rest\` with \`start noimpact\`.  Table 10 is a
sweep drawn by continuation in omega (\`--start continue\`, each point from
the previous one's end state, as a bifurcation diagram is drawn); its second
line starts every point from the no-impact attractor there (\`--start
noimpact\`).

**Steady state** (§4.4's "steady state after N meshing cycles") is
\`transient\`'s physical criterion: the first period from which every
Poincaré point lies within 2 % of the attractor's extent (its peak-to-peak
x and x' over the last \`keep\` periods), the settling band of control
engineering, independent of \`period_tol\` (doc/MODEL.md §7.5).

## Readings

EOF
    table $readings
    cat <<EOF

## The readings with switching impacts in the equation of motion (S1)

Each reading with a contact law, with \`set impacts full\` after it: the S1
pulses of doc/MODEL.md §6.4 act on the pairs at every switching event.  **S1
as built is not energetically coherent** (doc/MODEL.md §6.6, "The S1 pulses
are not coherent": from rest, in a mesh that supplies no energy, one
switching instant adds 0.0384 and the teeth end up rattling), so no reading
uses it; it is scored here to show what it changes.  To see a cell:
\`spurdyn -b -c 'reading NAME; set impacts full' data/paper/FILE\`.

EOF
    table $s1cols
    echo
    echo "## Coexisting attractors"
    echo
    echo "Where the two starts end in different motions at a Table 9 point, two"
    echo "attractors coexist there (\`basins\` maps which starts reach which):"
    echo
    c=$(coexist $readings $s1cols)
    if [ -n "$c" ]; then echo "$c"; else echo "- none: both starts reach the same motion everywhere."; fi
}
# The paper's figure types, drawn once under the first reading (the
# defaults) into $FIGDIR when gnuplot is there; the report lists them.
figures() {
    d=${FIGDIR:-paper-figures}
    command -v "${GNUPLOT:-gnuplot}" >/dev/null 2>&1 || { echo "(gnuplot not found: no figures)"; return; }
    mkdir -p "$d" && (cd "$d" && "$SPURDYN" -b -e --no-init "$PAPER/figures.sd" > /dev/null 2>&1) \
        || { echo "(data/paper/figures.sd failed)"; return; }
    echo
    echo "## Figures"
    echo
    echo "The paper's figure types that spurdyn draws, from data/paper/figures.sd under"
    echo "the default reading (\`make reproduce\` writes them to $(basename "$d")/ in the build tree;"
    echo "they are not kept in the repository):"
    echo
    for f in "$d"/*.png; do [ -f "$f" ] && echo "- \`$(basename "$f")\`"; done
}
if [ -n "$outfile" ]; then
    { report; figures; } > "$outfile.tmp" && mv "$outfile.tmp" "$outfile"
else
    report
fi
