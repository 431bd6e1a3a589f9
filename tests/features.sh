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
# wait_cpu PID SECONDS: wait until process PID has used SECONDS of CPU time
# (all its threads; /proc), or has ended.  A test that interrupts a long
# computation waits for it to be computing, not for a time that depends on
# the machine's speed: the set-up before it takes a small fixed amount of
# CPU, the computation minutes.  Without /proc it sleeps SECONDS.
wait_cpu() {
    if [ ! -r "/proc/$1/stat" ]; then sleep "$2"; return; fi
    tck=$(getconf CLK_TCK 2>/dev/null || echo 100)
    while [ -r "/proc/$1/stat" ]; do
        # utime and stime: fields 14 and 15 after the command name's ')'.
        t=$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | awk -v k="$tck" '{print int(($12 + $13) * 100 / k)}')
        [ -n "$t" ] && [ "$t" -ge $(( $2 * 100 )) ] && return
        sleep 0.05
    done
}
