# features.sh - what the binary under test was built with (sourced, not run).
# The one source is the "Features:" line of `$SPURDYN --version`
# (+readline/-readline, +ncurses/-ncurses, +openmp/-openmp), printed from the
# same conditionals that compile those parts in; the C unit tests read the
# same conditionals (HAVE_READLINE, HAVE_NCURSES from config.h, _OPENMP).
#   have FEATURE         status 0 when built in
#   need FEATURE...      skip the whole TAP test unless all are built in
#   skip_unless FEATURE DESCRIPTION
#                        status 0 when built in; otherwise counts a TAP
#                        point "ok N - DESCRIPTION # SKIP built without FEATURE"
#                        (uses the caller's counter n) and returns 1
sd_features=$("$SPURDYN" --version 2>/dev/null | sed -n 's/^Features: //p')
if [ -z "$sd_features" ]; then
    echo "Bail out! features.sh: no Features line in $SPURDYN --version"
    exit 99
fi
have() {
    case " $sd_features " in
        *" +$1 "*) return 0 ;;
        *" -$1 "*) return 1 ;;
        *) echo "Bail out! features.sh: unknown feature '$1' (have: $sd_features)"; exit 99 ;;
    esac
}
need() {
    for f in "$@"; do
        have "$f" || { echo "1..0 # SKIP built without $f"; exit 0; }
    done
}
skip_unless() {
    have "$1" && return 0
    n=$((n + 1))
    echo "ok $n - $2 # SKIP built without $1"
    return 1
}
