#!/bin/sh
# check-pow109.sh - src/core/pow109.c is what tools/gen-pow109.py writes,
# byte for byte (the tables are generated, not edited); TAP output.
# Skipped without python3 (it is needed only to regenerate the tables).
top=${SD_SRCDIR:-.}
py=${PYTHON3:-python3}
if ! command -v "$py" >/dev/null 2>&1; then
    echo "1..0 # SKIP $py not found"
    exit 0
fi
out=$(mktemp "${TMPDIR:-/tmp}/pow109.XXXXXX") || exit 1
trap 'rm -f "$out"' EXIT
echo "1..1"
if "$py" "$top/tools/gen-pow109.py" > "$out" && cmp -s "$out" "$top/src/core/pow109.c"; then
    echo "ok 1 - src/core/pow109.c is tools/gen-pow109.py's output, byte for byte"
else
    echo "not ok 1 - src/core/pow109.c differs from tools/gen-pow109.py's output"
    diff -u "$top/src/core/pow109.c" "$out" | head -20 | sed 's/^/# /'
    exit 1
fi
