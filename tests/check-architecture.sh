#!/bin/sh
# check-architecture.sh - doc/ARCHITECTURE.md held to the code (issue 25
# item 8): every source file of src/core and src/ui is named on the page
# and every file the page's tree names exists; the core includes only its
# own headers and has no writable globals (objdump of libspurdyn.a); the
# session calls only leaves of src/ui and no two files of src/ui call
# each other, directly or around a circle (nm of the UI library); OpenMP and
# MPI appear only in the files the page lists for them; no error message
# is parsed after it is made; no test point is a constant pass.  TAP.
set -u
src=${SD_SRCDIR:-.}
doc="$src/doc/ARCHITECTURE.md"
n=0; fail=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
flunk() { n=$((n + 1)); echo "not ok $n - $1"; fail=1; }
skipt() { n=$((n + 1)); echo "ok $n - $1 # SKIP $2"; }
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT

# The page's text with the tree's names as written: "name.[ch]" for both,
# "-step.c" after "integrate" for integrate-step.c, "cmd-<name>.c" for
# the command files.
named() {
    f=$1; b=${f%.*}; ext=${f##*.}
    grep -qF -- "$f" "$doc" && return 0
    grep -qF -- "$b.[ch]" "$doc" && return 0
    case $f in
        cmd-*.c) grep -qF 'cmd-<name>.c' "$doc" && return 0 ;;
        *-*) grep -qF -- "-${f#*-}" "$doc" && grep -qF -- "${f%%-*}" "$doc" && return 0 ;;
    esac
    return 1
}
for dir in core ui; do
    : > "$tmp/missing"
    for p in "$src"/src/$dir/*.c "$src"/src/$dir/*.h; do
        [ -e "$p" ] || continue
        f=$(basename "$p")
        named "$f" || echo "$f" >> "$tmp/missing"
    done
    if [ -s "$tmp/missing" ]; then
        flunk "every file of src/$dir is named in ARCHITECTURE.md"
        sed 's/^/# not named: /' "$tmp/missing"
    else
        pass "every file of src/$dir is named in ARCHITECTURE.md"
    fi
done

# The tree block's src/core and src/ui names exist: "name.[ch]" both,
# "name.c" or "name.h" itself (names written as suffixes or patterns
# are the command files' and the integrator's, checked above).
sed -n '/^## The tree as built/,/^data\//p' "$doc" > "$tmp/tree"
grep -oE -- '-?[A-Za-z0-9_]+(-[A-Za-z0-9_]+)*\.(\[ch\]|c|h)' "$tmp/tree" | grep -v '^-' \
    | sort -u > "$tmp/names"
: > "$tmp/absent"
while read -r w; do
    case $w in
        *.\[ch\]) set -- "${w%.\[ch\]}.c" "${w%.\[ch\]}.h" ;;
        *) set -- "$w" ;;
    esac
    for f in "$@"; do
        [ -e "$src/src/core/$f" ] || [ -e "$src/src/ui/$f" ] || echo "$f" >> "$tmp/absent"
    done
done < "$tmp/names"
if [ -s "$tmp/absent" ]; then
    flunk "every source file the tree names exists"
    sed 's/^/# no such file: /' "$tmp/absent"
else
    pass "every source file the tree names exists ($(wc -l < "$tmp/names") names)"
fi

# The core includes its own headers (and config.h) only.
: > "$tmp/inc"
for p in "$src"/src/core/*.c "$src"/src/core/*.h; do
    sed -n 's/^[ \t]*#[ \t]*include[ \t]*"\([^"]*\)".*/\1/p' "$p" | while read -r h; do
        [ "$h" = config.h ] || [ -e "$src/src/core/$h" ] || echo "$(basename "$p"): $h"
    done >> "$tmp/inc"
done
if [ -s "$tmp/inc" ]; then
    flunk "the core includes only its own headers"
    sed 's/^/# /' "$tmp/inc"
else
    pass "the core includes only its own headers"
fi

# No writable globals in the core: no object in .data, .bss, thread-local
# or common storage (static tables of pointers are .data.rel.ro, written
# once by the loader; OpenMP's lock of a named critical section is the
# runtime's, not state of ours).
lib=src/core/libspurdyn.a
if ! command -v objdump > /dev/null 2>&1 || [ ! -f "$lib" ]; then
    skipt "the core has no writable globals" "no objdump or no $lib here"
elif objdump -t "$lib" 2> /dev/null | grep -qE '__(asan|ubsan|gcov|sancov|tsan|msan)'; then
    skipt "the core has no writable globals" "an instrumented build adds data of its own"
else
    objdump -t "$lib" 2> /dev/null \
        | awk '{ for (i = 2; i < NF; i++)
                   if ($i ~ /^(\.data|\.bss|\.tdata|\.tbss|\*COM\*)$/ && $NF != $i \
                       && $NF !~ /^\.gomp_critical/) { print $NF; break } }' \
        | sort -u > "$tmp/globals"
    if [ -s "$tmp/globals" ]; then
        flunk "the core has no writable globals"
        sed 's/^/# writable: /' "$tmp/globals"
    else
        pass "the core has no writable globals (objdump of $lib)"
    fi
fi

# The session calls only leaves of src/ui: no file whose functions
# session.c calls calls a function of the session back (nm of the UI
# library's members: what session.o needs, who defines it, what those need).
uilib=src/ui/libspurdyn-ui.a
if ! command -v nm > /dev/null 2>&1 || [ ! -f "$uilib" ]; then
    skipt "the session calls only leaves of src/ui" "no nm or no $uilib here"
else
    nm -A "$uilib" 2> /dev/null | awk '
        { split($1, a, ":"); m = a[2]; sub(/^libspurdyn_ui_a-/, "", m) }
        NF == 3 && $2 ~ /^[TDRB]$/ { def[$3] = m }
        NF >= 2 && $(NF-1) == "U" { use[m] = use[m] " " $NF }
        END {
            split(use["session.o"], need, " ")
            for (k in need) {
                o = def[need[k]]
                if (o == "" || o == "session.o" || seen[o]++) continue
                split(use[o], back, " ")
                for (j in back)
                    if (def[back[j]] == "session.o")
                        print o " calls " back[j]
            }
        }' > "$tmp/back"
    if [ -s "$tmp/back" ]; then
        flunk "the session calls only leaves of src/ui"
        sed 's/^/# /' "$tmp/back"
    else
        pass "the session calls only leaves of src/ui"
    fi
fi

# No circle of files in src/ui (issue 25's acceptance): in the call graph
# of the UI library's members (o -> p when o calls or reads a name p alone
# defines, nm), no two files reach each other.
if ! command -v nm > /dev/null 2>&1 || [ ! -f "$uilib" ]; then
    skipt "no circle of files in src/ui" "no nm or no $uilib here"
else
    nm -A "$uilib" 2> /dev/null | awk '
        { split($1, a, ":"); m = a[2]; sub(/^libspurdyn_ui_a-/, "", m); node[m] = 1 }
        NF == 3 && $2 ~ /^[TDRB]$/ { def[$3] = m }
        NF >= 2 && $(NF-1) == "U" { use[m] = use[m] " " $NF }
        END {
            for (m in use) {
                n = split(use[m], u, " ")
                for (k = 1; k <= n; k++) {
                    p = def[u[k]]
                    if (p != "" && p != m && !((m, p) in edge)) {
                        edge[m, p] = 1
                        adj[m] = adj[m] " " p
                    }
                }
            }
            for (m in node) {         # what m reaches
                delete seen
                top = 0
                stack[++top] = m
                while (top > 0) {
                    q = stack[top--]
                    n = split(adj[q], nx, " ")
                    for (k = 1; k <= n; k++)
                        if (!(nx[k] in seen)) {
                            seen[nx[k]] = 1
                            reach[m, nx[k]] = 1
                            stack[++top] = nx[k]
                        }
                }
            }
            for (m in node)
                for (p in node)
                    if (m < p && ((m, p) in reach) && ((p, m) in reach))
                        print m " and " p " reach each other"
        }' | sort > "$tmp/circle"
    if [ -s "$tmp/circle" ]; then
        flunk "no circle of files in src/ui"
        sed 's/^/# /' "$tmp/circle"
    else
        pass "no circle of files in src/ui (the calls between the members of $uilib)"
    fi
fi

# OpenMP and MPI only where the page says.
only_in() {   # WHAT PATTERN SENTENCE-START
    listed=$(tr '\n' ' ' < "$doc" | sed -n "s/.*$3\([^;]*\).*/\1/p")
    : > "$tmp/where"
    for p in "$src"/src/core/*.[ch] "$src"/src/ui/*.[ch]; do
        grep -qE "$2" "$p" || continue
        rel=src/${p#"$src"/src/}
        case " $listed " in *"$rel"*) ;; *) echo "$rel" >> "$tmp/where" ;; esac
    done
    if [ -z "$listed" ]; then
        flunk "$1 only in the files ARCHITECTURE.md lists (no list found)"
    elif [ -s "$tmp/where" ]; then
        flunk "$1 only in the files ARCHITECTURE.md lists"
        sed 's/^/# not listed: /' "$tmp/where"
    else
        pass "$1 only in the files ARCHITECTURE.md lists"
    fi
}
only_in "OpenMP" '#[ \t]*pragma[ \t]+omp|omp_[a-z_]+\(|<omp\.h>' 'OpenMP pragmas and calls appear only in'
only_in "MPI" '<mpi\.h>|MPI_[A-Z][a-z_]+\(|HAVE_MPI' 'MPI only in'

# No message is parsed or edited after it is made (issue 25 item 2): no
# strstr, strncmp, strcmp or sscanf on an error's msg or a cause buffer.
grep -nE '\b(strstr|strncmp|strcmp|sscanf)\([^;]*(\.msg|->msg|\bcause)\b' \
    "$src"/src/core/*.c "$src"/src/ui/*.c > "$tmp/parse" 2> /dev/null
if [ -s "$tmp/parse" ]; then
    flunk "no error message is parsed after it is made"
    sed 's/^/# /' "$tmp/parse"
else
    pass "no error message is parsed after it is made"
fi

# No test point is a constant pass: ok(1, ...) in C, ok "..." true in sh.
grep -nE '\bok\(1[ ]*,' "$src"/tests/unit/*.c "$src"/tests/ui/*.c > "$tmp/const" 2> /dev/null
grep -nE '^[ \t]*ok "[^"]*" +(true|:|"true"|'"'"'true'"'"')[ \t]*$' "$src"/tests/*.sh "$src"/tests/tui/*.sh \
    >> "$tmp/const" 2> /dev/null
if [ -s "$tmp/const" ]; then
    flunk "no test point is a constant pass"
    sed 's/^/# /' "$tmp/const"
else
    pass "no test point is a constant pass"
fi

echo "1..$n"
exit $fail
