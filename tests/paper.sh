#!/bin/sh
# paper.sh - regression of the paper's quick findings (Table 9 and section
# 4.4, data/paper) under the default reading: the findings it reproduces
# must stay reproduced; the known misses are TODO (tests/paper-default.expect
# lists which is which; doc/REPRODUCTION.md has the whole table).
here=$(dirname "$0")
exec sh "$here/reproduce.sh" --tap default "${SD_SRCDIR:-$here/..}/tests/paper-default.expect"
