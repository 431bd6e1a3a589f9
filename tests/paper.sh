#!/bin/sh
# paper.sh - regression of the paper's quick findings (Table 9 and section
# 4.4, data/paper) under the default reading (the one the defaults match):
# the findings it reproduces must stay reproduced; the known misses are TODO
# (tests/paper-default.expect lists which is which; doc/REPRODUCTION.md has
# the whole table).
here=$(dirname "$0")
r=$("$SPURDYN" -b --no-init -c reading | sed -n '1s/:.*//p')
case $r in
    ''|custom*) echo "1..1"; echo "not ok 1 - the defaults match no shipped reading ($r)"; exit 0 ;;
esac
exec sh "$here/reproduce.sh" --tap "$r" "${SD_SRCDIR:-$here/..}/tests/paper-default.expect"
