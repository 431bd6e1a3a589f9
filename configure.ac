dnl configure.ac for spurdyn -- see README.md for the two commands that build
dnl and test everything.  GSL is required; readline and ncurses are optional.
AC_PREREQ([2.69])
AC_INIT([spurdyn], [0.1.0], [], [spurdyn])
AC_CONFIG_SRCDIR([src/ui/main.c])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([1.14 foreign subdir-objects color-tests parallel-tests -Wall])
AC_REQUIRE_AUX_FILE([tap-driver.sh])

dnl --enable-debug: -g -O0 unless the user gave CFLAGS.  This must come
dnl before AC_PROG_CC, which otherwise sets its own default (-g -O2); the
dnl warning set is added below as WARN_CFLAGS (as tmux does).
AC_ARG_ENABLE([debug],
  [AS_HELP_STRING([--enable-debug], [-g -O0 (unless CFLAGS is given) and many warnings])])
AS_IF([test "x$enable_debug" = xyes && test "x${CFLAGS+set}" != xset], [CFLAGS="-g -O0"])
AC_PROG_CC
AC_PROG_RANLIB
AM_PROG_AR
PKG_PROG_PKG_CONFIG
AC_SEARCH_LIBS([cos], [m])
dnl OpenMP: optional, --disable-openmp builds sweeps with one thread.
AC_OPENMP

dnl Exact arithmetic: no fused multiply-add anywhere, so that the batched
dnl lanes (src/core/integrate-batch.c, vector code) and the scalar path round
dnl every operation alike on any target (x86-64's baseline has no FMA, so
dnl this changes nothing there; on aarch64 or -march=native it keeps the
dnl results of every build the same).
SD_FP_CFLAGS=
AC_MSG_CHECKING([whether $CC accepts -ffp-contract=off])
sd_save_CFLAGS=$CFLAGS
CFLAGS="$CFLAGS -Werror -ffp-contract=off"
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([], [])],
  [AC_MSG_RESULT([yes]); SD_FP_CFLAGS=-ffp-contract=off], [AC_MSG_RESULT([no])])
CFLAGS=$sd_save_CFLAGS
AC_SUBST([SD_FP_CFLAGS])
dnl The lanes' kernels compiled for SSE2, AVX2 and AVX-512F, picked at run
dnl time (GCC's target_clones, an ifunc): x86-64 with a compiler and C
dnl library that have it.
AC_MSG_CHECKING([for __attribute__((target_clones))])
sd_save_CFLAGS=$CFLAGS
CFLAGS="$CFLAGS -Werror"
AC_LINK_IFELSE([AC_LANG_PROGRAM(
  [[#if !defined(__x86_64__)
#error not x86-64
#endif
__attribute__((target_clones("avx512f", "avx2", "default"))) int sd_tc(int x);
__attribute__((target_clones("avx512f", "avx2", "default"))) int sd_tc(int x) { return x + 1; }]],
  [[__builtin_cpu_init(); return sd_tc(__builtin_cpu_supports("avx2")) == 7;]])],
  [AC_MSG_RESULT([yes]); AC_DEFINE([HAVE_TARGET_CLONES], [1],
     [Define to 1 if functions can be cloned per instruction set (target_clones).])],
  [AC_MSG_RESULT([no])])
CFLAGS=$sd_save_CFLAGS

dnl fopencookie (GNU): the atomic writer's stream keeps the errno of its
dnl first failed write (ENOSPC, not a later EIO); without it, fdopen.
AC_CHECK_FUNCS([fopencookie])

dnl The warnings of a debug build: each flag is kept only when the compiler
dnl accepts it (-Werror: clang only warns about an unknown -W option).
WARN_CFLAGS=
AS_IF([test "x$enable_debug" = xyes], [
  sd_warn="-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wwrite-strings -Wpointer-arith"
  dnl Without OpenMP the sweep's "#pragma omp" lines are unknown pragmas by
  dnl design (they are what makes the loops parallel where OpenMP exists); a
  dnl real typo in a pragma is still caught by the OpenMP builds.
  AS_IF([test "x$OPENMP_CFLAGS" = x], [sd_warn="$sd_warn -Wno-unknown-pragmas"])
  for sd_flag in $sd_warn; do
    AC_MSG_CHECKING([whether $CC accepts $sd_flag])
    sd_save_CFLAGS=$CFLAGS
    CFLAGS="$CFLAGS -Werror $sd_flag"
    AC_COMPILE_IFELSE([AC_LANG_PROGRAM([], [])],
      [AC_MSG_RESULT([yes]); WARN_CFLAGS="$WARN_CFLAGS $sd_flag"],
      [AC_MSG_RESULT([no])])
    CFLAGS=$sd_save_CFLAGS
  done
  WARN_CFLAGS=${WARN_CFLAGS# }])
AC_SUBST([WARN_CFLAGS])

dnl --enable-fuzz: the libFuzzer harnesses of tests/fuzz (clang).  Every
dnl object gets the fuzzer's coverage instrumentation and ASan+UBSan (UB
dnl aborts, so the fuzzer sees it); the harnesses link with -fsanitize=fuzzer.
dnl The program and the tests of this build run under the same sanitizers.
AC_ARG_ENABLE([fuzz],
  [AS_HELP_STRING([--enable-fuzz], [build the libFuzzer harnesses (needs clang: CC=clang)])])
FUZZ_LDFLAGS=
AS_IF([test "x$enable_fuzz" = xyes], [
  sd_fuzz_cflags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  AC_MSG_CHECKING([whether $CC builds libFuzzer harnesses])
  sd_save_CFLAGS=$CFLAGS
  sd_save_LDFLAGS=$LDFLAGS
  CFLAGS="$CFLAGS $sd_fuzz_cflags"
  LDFLAGS="$LDFLAGS -fsanitize=fuzzer,address,undefined"
  AC_LINK_IFELSE([AC_LANG_SOURCE([[#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { return d != NULL && n > 1000; }]])],
    [AC_MSG_RESULT([yes])],
    [AC_MSG_RESULT([no])
     AC_MSG_ERROR([--enable-fuzz needs a compiler with libFuzzer: ./configure --enable-fuzz CC=clang (Debian: clang libclang-rt-dev)])])
  CFLAGS="$sd_save_CFLAGS $sd_fuzz_cflags"
  LDFLAGS="$sd_save_LDFLAGS -fsanitize=address,undefined"
  FUZZ_LDFLAGS="-fsanitize=fuzzer"])
AC_SUBST([FUZZ_LDFLAGS])
AM_CONDITIONAL([ENABLE_FUZZ], [test "x$enable_fuzz" = xyes])

dnl GSL: pkg-config first, else the link test (cblas before gsl).
PKG_CHECK_MODULES([GSL], [gsl >= 2.5], [],
  [AC_CHECK_LIB([gsl], [gsl_integration_qag], [GSL_LIBS="-lgsl -lgslcblas"],
     [AC_MSG_ERROR([GSL >= 2.5 not found (Debian: libgsl-dev)])], [-lgslcblas -lm])])

dnl GNU Readline: optional, --with-readline=yes|no|check.
AC_ARG_WITH([readline],
  [AS_HELP_STRING([--with-readline], [line editing at the prompt @<:@default=check@:>@])],
  [], [with_readline=check])
have_readline=no
AS_IF([test "x$with_readline" != xno], [
  PKG_CHECK_MODULES([READLINE], [readline], [have_readline=yes],
    [save_LIBS=$LIBS
     AC_SEARCH_LIBS([readline], [readline], [have_readline=yes
       AS_IF([test "x$ac_cv_search_readline" != "xnone required"],
             [READLINE_LIBS=$ac_cv_search_readline])])
     LIBS=$save_LIBS])
  AS_IF([test "x$have_readline" = xyes],
        [AC_CHECK_HEADERS([readline/readline.h], [], [have_readline=no])])
  AS_IF([test "x$with_readline$have_readline" = xyesno],
        [AC_MSG_ERROR([readline requested but not found])])])
AS_IF([test "x$have_readline" = xyes], [AC_DEFINE([HAVE_READLINE], [1], [Use GNU Readline.])])
AM_CONDITIONAL([HAVE_READLINE], [test "x$have_readline" = xyes])

dnl ncurses: ncursesw, then ncurses, then a bare library search.
AC_ARG_WITH([ncurses],
  [AS_HELP_STRING([--without-ncurses], [no full-screen view])], [], [with_ncurses=check])
have_ncurses=no
AS_IF([test "x$with_ncurses" != xno], [
  PKG_CHECK_MODULES([NCURSESW], [ncursesw],
    [have_ncurses=yes; NCURSES_CFLAGS=$NCURSESW_CFLAGS; NCURSES_LIBS=$NCURSESW_LIBS],
    [PKG_CHECK_MODULES([NCURSES], [ncurses], [have_ncurses=yes],
      [save_LIBS=$LIBS
       AC_SEARCH_LIBS([initscr], [ncursesw ncurses],
         [have_ncurses=yes; NCURSES_LIBS=$ac_cv_search_initscr])
       LIBS=$save_LIBS])])
  AS_IF([test "x$with_ncurses$have_ncurses" = xyesno],
        [AC_MSG_ERROR([ncurses requested but not found])])])
AC_SUBST([NCURSES_CFLAGS])
AC_SUBST([NCURSES_LIBS])
AS_IF([test "x$have_ncurses" = xyes], [AC_DEFINE([HAVE_NCURSES], [1], [Full-screen ncurses view.])])
AM_CONDITIONAL([HAVE_NCURSES], [test "x$have_ncurses" = xyes])

dnl MPI: optional, off by default; --with-mpi runs the chunks of sweeps and
dnl maps across the ranks of `mpirun -np N spurdyn -b FILE` (src/ui/mpi.c).
dnl The flags come from pkg-config (Open MPI's ompi-c), else from the
dnl wrapper compiler (mpicc --showme); everything else builds with $CC.
AC_ARG_WITH([mpi],
  [AS_HELP_STRING([--with-mpi], [share sweeps and maps across MPI ranks (Open MPI) @<:@default=no@:>@])],
  [], [with_mpi=no])
have_mpi=no
MPIRUN=
AS_IF([test "x$with_mpi" != xno], [
  PKG_CHECK_MODULES([MPI], [ompi-c], [have_mpi=yes],
    [AC_PATH_PROG([MPICC], [mpicc], [])
     AS_IF([test -n "$MPICC"], [
       MPI_CFLAGS=`$MPICC --showme:compile 2>/dev/null`
       MPI_LIBS=`$MPICC --showme:link 2>/dev/null`
       AS_IF([test -n "$MPI_LIBS"], [have_mpi=yes])])])
  AS_IF([test "x$have_mpi" = xyes], [
    sd_save_CFLAGS=$CFLAGS
    sd_save_LIBS=$LIBS
    CFLAGS="$CFLAGS $MPI_CFLAGS"
    LIBS="$MPI_LIBS $LIBS"
    AC_MSG_CHECKING([whether an MPI program links])
    AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include <mpi.h>]],
        [[int p; return MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &p);]])],
      [AC_MSG_RESULT([yes])], [AC_MSG_RESULT([no]); have_mpi=no])
    CFLAGS=$sd_save_CFLAGS
    LIBS=$sd_save_LIBS])
  AS_IF([test "x$have_mpi" = xno],
    [AC_MSG_ERROR([--with-mpi: MPI not found (Debian: libopenmpi-dev openmpi-bin)])])
  AC_PATH_PROG([MPIRUN], [mpirun], [])])
AS_IF([test "x$have_mpi" = xyes], [AC_DEFINE([HAVE_MPI], [1], [Share sweeps across MPI ranks.])])
AM_CONDITIONAL([HAVE_MPI], [test "x$have_mpi" = xyes])
AC_SUBST([MPI_CFLAGS])
AC_SUBST([MPI_LIBS])
AC_SUBST([MPIRUN])

dnl gnuplot is needed at run time only: record a default, $GNUPLOT overrides.
AC_PATH_PROG([GNUPLOT], [gnuplot], [gnuplot])
AC_DEFINE_UNQUOTED([GNUPLOT_DEFAULT], ["$GNUPLOT"], [Default gnuplot program.])
AC_PATH_PROG([TMUX], [tmux], [])
AC_SUBST([TMUX])

dnl valgrind is needed by `make check-valgrind` only.
AC_PATH_PROG([VALGRIND], [valgrind], [])
AC_SUBST([VALGRIND])

AC_CONFIG_FILES([Makefile man/spurdyn.1])
AC_OUTPUT
AS_ECHO(["
spurdyn $PACKAGE_VERSION configured:
  readline   $have_readline
  ncurses    $have_ncurses
  OpenMP     ${OPENMP_CFLAGS:-no}
  MPI        $have_mpi
  CFLAGS     $CFLAGS
  warnings   ${WARN_CFLAGS:-none}
  gnuplot    $GNUPLOT
  fuzz       ${enable_fuzz:-no}
"])
