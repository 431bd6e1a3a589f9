#!/bin/sh
# check-layering.sh - the core never prints, exits, reads the environment or
# includes UI headers (ARCHITECTURE.md); TAP output.
src=${SD_SRCDIR:-.}/src/core
n=0; fail=0
check() {
    n=$((n + 1))
    hits=$(grep -nE "$2" "$src"/*.c "$src"/*.h 2>/dev/null | grep -v 'layering-ok')
    if [ -z "$hits" ]; then echo "ok $n - core: no $1"
    else echo "not ok $n - core: $1 found"; echo "$hits" | sed 's/^/# /'; fail=1; fi
}
check "printing to stdout/stderr" '\b(printf|puts|putchar)\s*\(|\bstd(out|err)\b'
check "exit/abort" '\b(exit|abort|_Exit)\s*\('
check "getenv" '\bgetenv\s*\('
check "readline or curses" 'readline/|curses\.h'
echo "1..$n"
exit $fail
