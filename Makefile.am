## Makefile.am - the one non-recursive makefile of spurdyn.
ACLOCAL_AMFLAGS = -I m4
# WARN_CFLAGS: the warning set of --enable-debug, from configure (empty
# otherwise); -O and -g are the user's CFLAGS or configure's default.
AM_CFLAGS = -std=gnu99 $(SD_FP_CFLAGS) $(OPENMP_CFLAGS) $(WARN_CFLAGS)
AM_CPPFLAGS = -I$(top_srcdir)/src -I$(top_srcdir)/src/core
ARFLAGS = cr

# ===================== The core: GSL and libm only =====================
noinst_LIBRARIES = src/core/libspurdyn.a
src_core_libspurdyn_a_CPPFLAGS = $(AM_CPPFLAGS) $(GSL_CFLAGS)
CORE_SOURCES = src/core/sd.h src/core/sd.c \
	src/core/params.h src/core/params.c src/core/params-internal.h src/core/params-text.c \
	src/core/reading.h src/core/reading.c \
	src/core/geometry.h src/core/geometry.c
# Mesh physics (stiffness, load sharing, friction, impact, meshing cycle).
CORE_MESH_SOURCES = src/core/pcurve.h src/core/pcurve.c src/core/mesh.h src/core/mesh.c \
	src/core/stiffness.h src/core/stiffness.c src/core/loadshare.h src/core/loadshare.c \
	src/core/friction.h src/core/friction.c src/core/impact.h src/core/impact.c \
	src/core/meshforce.h src/core/meshforce.c src/core/pipeline.h src/core/pipeline.c \
	src/core/operating.h src/core/operating.c
# Dynamics (model, integrator, trajectory, analyses).
CORE_DYN_SOURCES = src/core/model.h src/core/model.c src/core/integrate.h \
	src/core/integrate-internal.h src/core/integrate.c src/core/integrate-step.c \
	src/core/integrate-mode.c src/core/integrate-general.c src/core/integrate-fast.c \
	src/core/integrate-batch.c \
	src/core/pow109.h src/core/pow109.c src/core/trajectory.h src/core/trajectory.c \
	src/core/period.h src/core/period.c src/core/lyapunov.h src/core/lyapunov.c \
	src/core/spectrum.h src/core/spectrum.c src/core/orbit.h src/core/orbit.c \
	src/core/continue.h src/core/continue-internal.h src/core/continue.c \
	src/core/continue-orbit.c src/core/continue-locate.c src/core/continue2.c
# Sweeps and caches.
CORE_SWEEP_SOURCES = src/core/sweep.h src/core/sweep-internal.h src/core/sweep.c \
	src/core/map.h src/core/map.c src/core/basins.h src/core/basins-internal.h \
	src/core/basins.c src/core/basins-file.c src/core/sweep-early.c \
	src/core/sweep-run.c src/core/sweep-lanes.c src/core/sweep-cache.c src/core/sweep-trans.c src/core/sweep-file.c \
	src/core/sweep-dist.c src/core/study.h src/core/study.c \
	src/core/start.h src/core/start.c
src_core_libspurdyn_a_SOURCES = $(CORE_SOURCES) $(CORE_MESH_SOURCES) \
	$(CORE_DYN_SOURCES) $(CORE_SWEEP_SOURCES)

# ===================== The program =====================
# The UI is a library too, so that tests/ui links it without main.c.
bin_PROGRAMS = src/spurdyn
noinst_LIBRARIES += src/ui/libspurdyn-ui.a
UI_CPPFLAGS = $(AM_CPPFLAGS) -I$(top_srcdir)/src/ui $(GSL_CFLAGS) \
	$(READLINE_CFLAGS) $(NCURSES_CFLAGS) $(MPI_CFLAGS) -DSD_DATADIR='"$(pkgdatadir)"' \
	-DSD_SRCDATADIR='"$(abs_top_srcdir)/data"' \
	-DSD_BUILDBIN='"$(abs_top_builddir)/src/spurdyn$(EXEEXT)"'
UI_LIBS = src/ui/libspurdyn-ui.a src/core/libspurdyn.a $(GSL_LIBS) $(READLINE_LIBS) \
	$(NCURSES_LIBS) $(MPI_LIBS)
src_ui_libspurdyn_ui_a_CPPFLAGS = $(UI_CPPFLAGS)
src_spurdyn_CPPFLAGS = $(UI_CPPFLAGS)
src_spurdyn_SOURCES = src/ui/main.c
UI_SOURCES = src/ui/util.h src/ui/util.c \
	src/ui/interrupt.h src/ui/interrupt.c src/ui/tempname.h src/ui/tempname.c \
	src/ui/session.h src/ui/session.c src/ui/cmd.h src/ui/cmd.c src/ui/cmdopt.c \
	src/ui/dispatch.h src/ui/dispatch.c src/ui/commands.h src/ui/commands.c \
	src/ui/repl.h src/ui/repl.c src/ui/format.h src/ui/format.c \
	src/ui/table.h src/ui/table.c src/ui/phaserows.h src/ui/phaserows.c \
	src/ui/gnuplot.h src/ui/gnuplot.c src/ui/tplot.h src/ui/tplot.c \
	src/ui/textplot.h src/ui/textplot.c src/ui/progress.h src/ui/progress.c
# Commands: one file per command.
UI_CMD_SOURCES = src/ui/cmd-echo.c src/ui/cmd-gear.c src/ui/cmd-geometry.c src/ui/cmd-shell.c \
	src/ui/cmd-help.c src/ui/cmd-history.c src/ui/cmd-pause.c src/ui/cmd-quit.c \
	src/ui/cmd-reset.c src/ui/cmd-set.c src/ui/cmd-show.c src/ui/cmd-source.c \
	src/ui/cmd-export.c src/ui/cmd-stiffness.c src/ui/cmd-loadshare.c \
	src/ui/cmd-friction.c src/ui/cmd-impact.c src/ui/cmd-meshforce.c \
	src/ui/cmd-plot.c src/ui/plot-int.h src/ui/plot-text.c src/ui/plot-figure.c src/ui/cmd-reading.c
# The dynamics commands and their glue.
UI_DYN_SOURCES = src/ui/dyn.h src/ui/dyn.c src/ui/cmd-run.c src/ui/cmd-period.c \
	src/ui/cmd-lyap.c src/ui/cmd-transient.c src/ui/cmd-impacts.c src/ui/cmd-state.c \
	src/ui/cmd-ic.c src/ui/cmd-start.c src/ui/cmd-save.c src/ui/cmd-orbit.c src/ui/contui.h \
	src/ui/contui.c src/ui/cmd-continue.c src/ui/cmd-continue2.c src/ui/contui-refine.c
# Text plots of the dynamics and of the tables.
UI_PLOT_SOURCES = src/ui/cmd-phase.c src/ui/cmd-poincare.c src/ui/cmd-spectrum.c \
	src/ui/tableplot.h src/ui/tableplot.c
# The full-screen explorer and the owner of the curses screen.
UI_VIEW_SOURCES = src/ui/view.h src/ui/view.c src/ui/cmd-view.c \
	src/ui/tplot-curses.h src/ui/tplot-curses.c
src_ui_libspurdyn_ui_a_SOURCES = $(UI_SOURCES) $(UI_CMD_SOURCES) $(UI_DYN_SOURCES) \
	$(UI_PLOT_SOURCES) $(UI_VIEW_SOURCES)
# Sweeps: the commands, their tables, progress, files and the merge mode.
UI_SWEEP_SOURCES = src/ui/sweepui.h src/ui/sweepui-int.h src/ui/sweepui.c \
	src/ui/sweepui-run.c src/ui/sweepui-table.c src/ui/sweepui-file.c src/ui/cmd-sweep.c \
	src/ui/cmd-bifurcation.c src/ui/mapui.h src/ui/mapui.c src/ui/cmd-map.c \
	src/ui/basinsui.h src/ui/basinsui.c src/ui/cmd-basins.c
src_ui_libspurdyn_ui_a_SOURCES += $(UI_SWEEP_SOURCES)
# One batch session over MPI ranks (./configure --with-mpi); mpiui.h alone
# (rank 0 of 1) otherwise.
src_ui_libspurdyn_ui_a_SOURCES += src/ui/mpiui.h
if HAVE_MPI
src_ui_libspurdyn_ui_a_SOURCES += src/ui/mpiui.c
endif
src_spurdyn_LDADD = $(UI_LIBS)

man_MANS = man/spurdyn.1
gearsdir = $(pkgdatadir)/gears
# Slurm scripts: a command file over MPI ranks, or as a job array of shards
# (doc/CLUSTER.md).
clusterdir = $(pkgdatadir)/cluster
cluster_DATA = data/cluster/mpi.slurm data/cluster/shards.slurm
gears_DATA = data/gears/reference.gear data/gears/industrial.gear
examplesdir = $(pkgdatadir)/examples
paperdir = $(pkgdatadir)/paper
paper_DATA = data/paper/table9-case1.sd data/paper/table9-case2.sd data/paper/table9-case3.sd \
	data/paper/table9-case4.sd data/paper/s44-startup.sd data/paper/s47-damping.sd \
	data/paper/table10-omega.sd
examples_DATA = data/examples/mesh.sd data/examples/impact.sd data/examples/meshcycle.sd \
	data/examples/industrial.sd \
	data/examples/operating-points.sd data/examples/startup.sd data/examples/figures.sd \
	$(FIGURE_EXAMPLES)
# One command file per figure type, each writing its PNGs in the current
# directory.
FIGURE_EXAMPLES = data/examples/fig-stiffness.sd data/examples/fig-loadshare.sd \
	data/examples/fig-friction.sd data/examples/fig-force.sd data/examples/fig-phase.sd \
	data/examples/fig-poincare.sd data/examples/fig-history.sd data/examples/fig-bifurcation.sd \
	data/examples/fig-episode.sd data/examples/fig-impact.sd data/examples/fig-meshcycle.sd \
	data/examples/fig-kv.sd data/examples/fig-phase-eng.sd

# ===================== Tests =====================
UNIT_TESTS = tests/unit/test-geometry tests/unit/test-params tests/unit/test-reading
UNIT_TESTS += tests/unit/test-stiffness tests/unit/test-loadshare tests/unit/test-friction \
	tests/unit/test-impact tests/unit/test-meshforce tests/unit/test-pipeline \
	tests/unit/test-keys tests/unit/test-operating
check_PROGRAMS = $(UNIT_TESTS) tests/numdiff
tests_numdiff_LDADD = -lm
UNIT_CPPFLAGS = $(AM_CPPFLAGS) $(GSL_CFLAGS) -I$(top_srcdir)/tests
# No UI libraries: the core's independence is checked at link time.
UNIT_LDADD = src/core/libspurdyn.a $(GSL_LIBS)
tests_unit_test_geometry_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_geometry_LDADD = $(UNIT_LDADD)
tests_unit_test_params_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_params_LDADD = $(UNIT_LDADD)
tests_unit_test_reading_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_reading_LDADD = $(UNIT_LDADD)
tests_unit_test_stiffness_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_stiffness_LDADD = $(UNIT_LDADD)
tests_unit_test_loadshare_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_loadshare_LDADD = $(UNIT_LDADD)
tests_unit_test_friction_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_friction_LDADD = $(UNIT_LDADD)
tests_unit_test_impact_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_impact_LDADD = $(UNIT_LDADD)
tests_unit_test_meshforce_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_meshforce_LDADD = $(UNIT_LDADD)
tests_unit_test_pipeline_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_pipeline_LDADD = $(UNIT_LDADD)
tests_unit_test_keys_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_keys_LDADD = $(UNIT_LDADD)
tests_unit_test_operating_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_operating_LDADD = $(UNIT_LDADD)
# Readers of hostile input: bounded lines, invisible bytes, stored values (issue 12).
UNIT_TESTS += tests/unit/test-readers
tests_unit_test_readers_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_readers_LDADD = $(UNIT_LDADD)
# The text-plot rasteriser is pure: it links with the core alone (its text
# grows in the core's sd_buf), like a core module.
UNIT_TESTS += tests/unit/test-tplot tests/unit/test-spectrum
tests_unit_test_tplot_SOURCES = tests/unit/test-tplot.c src/ui/tplot.c src/ui/tplot.h
tests_unit_test_tplot_CPPFLAGS = $(UNIT_CPPFLAGS) -I$(top_srcdir)/src/ui
tests_unit_test_tplot_LDADD = $(UNIT_LDADD)
tests_unit_test_spectrum_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_spectrum_LDADD = $(UNIT_LDADD)
# Dynamics: model, integrator, trajectory, exponent and period.
UNIT_TESTS += tests/unit/test-model tests/unit/test-integrate tests/unit/test-trajectory \
	tests/unit/test-lyapunov tests/unit/test-pow109 tests/unit/test-order
tests_unit_test_order_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_order_LDADD = $(UNIT_LDADD)
tests_unit_test_pow109_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_pow109_LDADD = $(UNIT_LDADD)
tests_unit_test_model_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_model_LDADD = $(UNIT_LDADD)
tests_unit_test_integrate_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_integrate_LDADD = $(UNIT_LDADD)
tests_unit_test_trajectory_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_trajectory_LDADD = $(UNIT_LDADD)
# The lanes against the scalar path, bit for bit (issue 22).
UNIT_TESTS += tests/unit/test-batch
tests_unit_test_batch_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_batch_LDADD = $(UNIT_LDADD)
# Start protocols, and steady state against a linear oscillator's closed form.
UNIT_TESTS += tests/unit/test-start
tests_unit_test_start_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_start_LDADD = $(UNIT_LDADD)
# The S1 pulses' energy against a mesh that supplies none (S1's points TODO).
UNIT_TESTS += tests/unit/test-s1
tests_unit_test_s1_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_s1_LDADD = $(UNIT_LDADD)
# Named counts of consecutive boundary impacts against closed-form drops.
UNIT_TESTS += tests/unit/test-counts
tests_unit_test_counts_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_counts_LDADD = $(UNIT_LDADD)
tests_unit_test_lyapunov_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_lyapunov_LDADD = $(UNIT_LDADD)
# Periodic orbits: Meissner closed form, variational against differences,
# an unstable P-1 inside a P-2 window (issue 15).
UNIT_TESTS += tests/unit/test-orbit
tests_unit_test_orbit_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_orbit_LDADD = $(UNIT_LDADD)
UNIT_TESTS += tests/unit/test-orbit-impact
tests_unit_test_orbit_impact_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_orbit_impact_LDADD = $(UNIT_LDADD)
# Continuation of periodic orbits: a period doubling against the sweep's
# bracket, the switched P-2 branch, a closed-form fold (issue 15).
UNIT_TESTS += tests/unit/test-continue
tests_unit_test_continue_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_continue_LDADD = $(UNIT_LDADD)
# Period detection: convergence tests, the adaptive methods' recurrence.
UNIT_TESTS += tests/unit/test-period
tests_unit_test_period_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_period_LDADD = $(UNIT_LDADD)
# Sweeps: determinism, cache, transitions, shards; the accuracy check.
UNIT_TESTS += tests/unit/test-sweep tests/unit/test-sweep-accuracy
tests_unit_test_sweep_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_sweep_LDADD = $(UNIT_LDADD)
tests_unit_test_sweep_accuracy_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_sweep_accuracy_LDADD = $(UNIT_LDADD)
# Maps: rows as sweeps, threads, shards, files, extension.
UNIT_TESTS += tests/unit/test-map
tests_unit_test_map_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_map_LDADD = $(UNIT_LDADD)
# Basins of attraction: two passes, early exit, attractors, files, shards.
UNIT_TESTS += tests/unit/test-basins
tests_unit_test_basins_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_basins_LDADD = $(UNIT_LDADD)
# Runs shared by processes (threads and an in-memory gather for MPI ranks).
UNIT_TESTS += tests/unit/test-dist
tests_unit_test_dist_CPPFLAGS = $(UNIT_CPPFLAGS)
tests_unit_test_dist_LDADD = $(UNIT_LDADD) -lpthread

# The command table: declared options complete, appear in help and parse;
# undeclared ones are refused; `save` follows the forms' flags.  It links
# the UI library (the only test that does).
UI_TESTS = tests/ui/test-cmdtable
check_PROGRAMS += $(UI_TESTS)
tests_ui_test_cmdtable_CPPFLAGS = $(UI_CPPFLAGS) -I$(top_srcdir)/tests
tests_ui_test_cmdtable_LDADD = $(UI_LIBS)
# Random sessions, interrupted runs included, replay from `save` (issue 12).
UI_TESTS += tests/ui/test-replay
tests_ui_test_replay_SOURCES = tests/ui/test-replay.c tests/ui/cmdgen.h tests/ui/cmdgen.c
tests_ui_test_replay_CPPFLAGS = $(UI_CPPFLAGS) -I$(top_srcdir)/tests
tests_ui_test_replay_LDADD = $(UI_LIBS)

# ===================== Fuzzing (tests/fuzz) =====================
# Seven libFuzzer harnesses: one command line of a batch session, the
# gear-file reader, the sweep-, map- and basins-file readers (mutated field
# by field, keys made whole: tests/fuzz/fuzz-files.c), `spurdyn merge`, and
# one session across many commands.  Every build links each with
# tests/fuzz/regress-main.c into tests/fuzz/regress-NAME, which make check
# runs over the saved inputs (tests/fuzz/regress.sh); ./configure
# --enable-fuzz CC=clang also links them with libFuzzer into
# tests/fuzz/fuzz-NAME, which `make fuzz` and `make fuzz-long` run
# (tests/fuzz/run.sh, tests/fuzz/long.sh).
FUZZ_NAMES = cmd gear sweep merge map basins session
FUZZ_COMMON = tests/fuzz/fuzz.h tests/fuzz/fuzz-common.c tests/fuzz/fuzz-files.c
FUZZ_CPPFLAGS = $(UI_CPPFLAGS) -I$(top_srcdir)/tests/fuzz
FUZZ_REGRESS = tests/fuzz/regress-cmd tests/fuzz/regress-gear tests/fuzz/regress-sweep tests/fuzz/regress-merge tests/fuzz/regress-map tests/fuzz/regress-basins tests/fuzz/regress-session
check_PROGRAMS += $(FUZZ_REGRESS)
FUZZ_PROGS = tests/fuzz/fuzz-cmd tests/fuzz/fuzz-gear tests/fuzz/fuzz-sweep tests/fuzz/fuzz-merge tests/fuzz/fuzz-map tests/fuzz/fuzz-basins tests/fuzz/fuzz-session
if ENABLE_FUZZ
noinst_PROGRAMS = $(FUZZ_PROGS)
endif
tests_fuzz_regress_cmd_SOURCES = tests/fuzz/fuzz-cmd.c tests/fuzz/regress-main.c $(FUZZ_COMMON)
tests_fuzz_regress_cmd_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_regress_cmd_LDADD = $(UI_LIBS)
tests_fuzz_fuzz_cmd_SOURCES = tests/fuzz/fuzz-cmd.c $(FUZZ_COMMON)
tests_fuzz_fuzz_cmd_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_fuzz_cmd_LDFLAGS = $(FUZZ_LDFLAGS)
tests_fuzz_fuzz_cmd_LDADD = $(UI_LIBS)
tests_fuzz_regress_gear_SOURCES = tests/fuzz/fuzz-gear.c tests/fuzz/regress-main.c $(FUZZ_COMMON)
tests_fuzz_regress_gear_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_regress_gear_LDADD = $(UI_LIBS)
tests_fuzz_fuzz_gear_SOURCES = tests/fuzz/fuzz-gear.c $(FUZZ_COMMON)
tests_fuzz_fuzz_gear_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_fuzz_gear_LDFLAGS = $(FUZZ_LDFLAGS)
tests_fuzz_fuzz_gear_LDADD = $(UI_LIBS)
tests_fuzz_regress_sweep_SOURCES = tests/fuzz/fuzz-sweep.c tests/fuzz/fuzz-filemut.c tests/fuzz/regress-main.c $(FUZZ_COMMON)
tests_fuzz_regress_sweep_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_regress_sweep_LDADD = $(UI_LIBS)
tests_fuzz_fuzz_sweep_SOURCES = tests/fuzz/fuzz-sweep.c tests/fuzz/fuzz-filemut.c $(FUZZ_COMMON)
tests_fuzz_fuzz_sweep_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_fuzz_sweep_LDFLAGS = $(FUZZ_LDFLAGS)
tests_fuzz_fuzz_sweep_LDADD = $(UI_LIBS)
tests_fuzz_regress_merge_SOURCES = tests/fuzz/fuzz-merge.c tests/fuzz/fuzz-filemut.c tests/fuzz/regress-main.c $(FUZZ_COMMON)
tests_fuzz_regress_merge_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_regress_merge_LDADD = $(UI_LIBS)
tests_fuzz_fuzz_merge_SOURCES = tests/fuzz/fuzz-merge.c tests/fuzz/fuzz-filemut.c $(FUZZ_COMMON)
tests_fuzz_fuzz_merge_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_fuzz_merge_LDFLAGS = $(FUZZ_LDFLAGS)
tests_fuzz_fuzz_merge_LDADD = $(UI_LIBS)
tests_fuzz_regress_map_SOURCES = tests/fuzz/fuzz-map.c tests/fuzz/fuzz-filemut.c tests/fuzz/regress-main.c $(FUZZ_COMMON)
tests_fuzz_regress_map_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_regress_map_LDADD = $(UI_LIBS)
tests_fuzz_fuzz_map_SOURCES = tests/fuzz/fuzz-map.c tests/fuzz/fuzz-filemut.c $(FUZZ_COMMON)
tests_fuzz_fuzz_map_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_fuzz_map_LDFLAGS = $(FUZZ_LDFLAGS)
tests_fuzz_fuzz_map_LDADD = $(UI_LIBS)
tests_fuzz_regress_basins_SOURCES = tests/fuzz/fuzz-basins.c tests/fuzz/fuzz-filemut.c tests/fuzz/regress-main.c $(FUZZ_COMMON)
tests_fuzz_regress_basins_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_regress_basins_LDADD = $(UI_LIBS)
tests_fuzz_fuzz_basins_SOURCES = tests/fuzz/fuzz-basins.c tests/fuzz/fuzz-filemut.c $(FUZZ_COMMON)
tests_fuzz_fuzz_basins_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_fuzz_basins_LDFLAGS = $(FUZZ_LDFLAGS)
tests_fuzz_fuzz_basins_LDADD = $(UI_LIBS)
tests_fuzz_regress_session_SOURCES = tests/fuzz/fuzz-session.c tests/fuzz/regress-main.c $(FUZZ_COMMON) tests/ui/cmdgen.c tests/ui/cmdgen.h
tests_fuzz_regress_session_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_regress_session_LDADD = $(UI_LIBS)
tests_fuzz_fuzz_session_SOURCES = tests/fuzz/fuzz-session.c $(FUZZ_COMMON) tests/ui/cmdgen.c tests/ui/cmdgen.h
tests_fuzz_fuzz_session_CPPFLAGS = $(FUZZ_CPPFLAGS)
tests_fuzz_fuzz_session_LDFLAGS = $(FUZZ_LDFLAGS)
tests_fuzz_fuzz_session_LDADD = $(UI_LIBS)
# make fuzz [FUZZ_SECONDS=N] [FUZZ_RUNS=N] [FUZZ_TARGETS='cmd gear']
# [FUZZ_CMD_BUDGET_MS=MS] [FUZZ_SESSION_BUDGET_MS=MS]: each target in turn,
# in one process, for N seconds (default 60) or N executions, on a working
# corpus under tests/fuzz/corpus/NAME seeded from tests/fuzz/seeds/NAME;
# findings go to tests/fuzz/findings/.  The command harness stops a command
# after MS milliseconds (empty: its default, 100), the session harness each
# of its commands (empty: 40).
FUZZ_SECONDS = 60
FUZZ_RUNS =
FUZZ_CMD_BUDGET_MS =
FUZZ_SESSION_BUDGET_MS =
FUZZ_TARGETS = $(FUZZ_NAMES)
fuzz:
	@if test -z "$(FUZZ_LDFLAGS)"; then \
	  echo "make fuzz: configure with --enable-fuzz CC=clang first"; exit 1; fi
	$(MAKE) $(AM_MAKEFLAGS) $(FUZZ_PROGS)
	FUZZ_SECONDS='$(FUZZ_SECONDS)' FUZZ_RUNS='$(FUZZ_RUNS)' \
	  FUZZ_CMD_BUDGET_MS='$(FUZZ_CMD_BUDGET_MS)' FUZZ_SESSION_BUDGET_MS='$(FUZZ_SESSION_BUDGET_MS)' \
	  $(SHELL) $(srcdir)/tests/fuzz/run.sh $(abs_top_builddir)/tests/fuzz \
	  $(abs_top_srcdir)/tests/fuzz $(FUZZ_TARGETS)
.PHONY: fuzz
# make fuzz-long [FUZZ_LONG_GOAL=N] [FUZZ_LONG_TURN=S] [FUZZ_LONG_HOURS=H]
# [FUZZ_LONG_JOBS=J] [FUZZ_TARGETS=...] [FUZZ_LONG_FG=1]: every target in turns of S seconds
# (default 900) until each has N executions (default 10^7) in all, the
# totals, coverage, findings and hours to the goal kept in
# tests/fuzz/STATUS.md of the source tree (tests/fuzz/long.sh); in the background under nice -n 19 (log:
# tests/fuzz/fuzz-long.log), in the foreground with FUZZ_LONG_FG=1; each
# turn on J processes (libFuzzer's fork mode) with FUZZ_LONG_JOBS=J.
FUZZ_LONG_GOAL = 10000000
FUZZ_LONG_JOBS = 1
FUZZ_LONG_TURN = 900
FUZZ_LONG_HOURS = 0
FUZZ_LONG_FG =
fuzz-long:
	@if test -z "$(FUZZ_LDFLAGS)"; then \
	  echo "make fuzz-long: configure with --enable-fuzz CC=clang first"; exit 1; fi
	$(MAKE) $(AM_MAKEFLAGS) $(FUZZ_PROGS)
	@set -- $(SHELL) $(srcdir)/tests/fuzz/long.sh $(abs_top_builddir)/tests/fuzz \
	  $(abs_top_srcdir)/tests/fuzz $(FUZZ_TARGETS); \
	export FUZZ_LONG_GOAL='$(FUZZ_LONG_GOAL)' FUZZ_LONG_TURN='$(FUZZ_LONG_TURN)' \
	  FUZZ_LONG_HOURS='$(FUZZ_LONG_HOURS)' FUZZ_LONG_JOBS='$(FUZZ_LONG_JOBS)' FUZZ_CMD_BUDGET_MS='$(FUZZ_CMD_BUDGET_MS)' \
	  FUZZ_SESSION_BUDGET_MS='$(FUZZ_SESSION_BUDGET_MS)'; \
	if test -n "$(FUZZ_LONG_FG)"; then nice -n 19 "$$@"; else \
	  nohup nice -n 19 "$$@" > tests/fuzz/fuzz-long.log 2>&1 < /dev/null & \
	  echo "make fuzz-long: running in the background (pid $$!), log tests/fuzz/fuzz-long.log;" \
	    "tests/fuzz/STATUS.md is updated after every turn"; fi
.PHONY: fuzz-long

CLI_TESTS = tests/cli/set-show.sd tests/cli/atomic.sd tests/cli/units.sd \
	tests/cli/gear.sd tests/cli/source.sd tests/cli/help.sd \
	tests/cli/stiffness.sd tests/cli/loadshare.sd tests/cli/friction.sd \
	tests/cli/impact.sd tests/cli/meshforce.sd tests/cli/cache.sd \
	tests/cli/dynamics.sd tests/cli/incremental.sd tests/cli/runaway.sd \
	tests/cli/textplots.sd tests/cli/save.sd tests/cli/backside.sd \
	tests/cli/plot.sd tests/cli/reading.sd
CLI_TESTS += tests/cli/sweep.sd tests/cli/map.sd tests/cli/basins.sd
# Command arguments once silently accepted (issue 12).
CLI_TESTS += tests/cli/args.sd
# Periodic orbits by Newton shooting (issue 15).
CLI_TESTS += tests/cli/orbit.sd
# Continuation, branches, the refined transitions (issue 15).
CLI_TESTS += tests/cli/continue.sd
# Unknown words named with the nearest; output, > FILE, !CMD (issue 24).
CLI_TESTS += tests/cli/words.sd
SH_TESTS = tests/check-layering.sh tests/check-architecture.sh tests/cli-options.sh tests/check-docs.sh tests/export.sh \
	tests/gnuplot.sh tests/textplot.sh tests/examples.sh tests/tui/prompt.sh
SH_TESTS += tests/tui/view.sh tests/tui/resize.sh
SH_TESTS += tests/sweep.sh
# Files: a full disk, devices, FIFOs, symbolic links and `-` (issue 12).
SH_TESTS += tests/files.sh
# Temporaries that cannot be hijacked, long names, signals, devices that refuse (issue 26).
SH_TESTS += tests/tempfiles.sh
# Two-parameter maps: the acceptance map, -j, shards and merge, extension.
SH_TESTS += tests/map.sh
# Basins of attraction: the coexisting P-1 and P-3, random states, -j, shards, extension.
SH_TESTS += tests/basins.sh
# The lanes: byte-identical sweep, map and basins files at any --lanes and -j (issue 22).
SH_TESTS += tests/lanes.sh
SH_TESTS += tests/start.sh
# The operating point: rpm, N m, um to omega, Fm, eps (issue 27).
SH_TESTS += tests/operating.sh
SH_TESTS += tests/readme.sh
SH_TESTS += tests/verdicts.sh
# The golden comparator of the CLI tests: numbers within tolerance, layout exact.
SH_TESTS += tests/numdiff-test.sh
# Where gear load looks: the build tree's program and an installed copy.
SH_TESTS += tests/datadir.sh
# The paper's quick findings (Table 9, section 4.4) under the default reading.
SH_TESTS += tests/paper.sh
# Hostile input for every reader, bounded in time and memory (issue 12).
SH_TESTS += tests/readers.sh
# Hostile sweep files for sweep load and merge; the chunk index past 2^31.
SH_TESTS += tests/sweep-readers.sh
# src/core/pow109.c is the generator's output (skipped without python3).
SH_TESTS += tests/check-pow109.sh
# The fuzz harnesses' saved inputs and seeds, replayed without libFuzzer.
SH_TESTS += tests/fuzz/regress.sh
# One batch session over MPI ranks: byte-identical to -j 1, Ctrl-C (skipped
# without --with-mpi).
SH_TESTS += tests/mpi.sh
TESTS = $(UNIT_TESTS) $(UI_TESTS) $(CLI_TESTS) $(SH_TESTS)
TEST_EXTENSIONS = .sd .sh
LOG_DRIVER = env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
SD_LOG_DRIVER = $(LOG_DRIVER)
SD_LOG_COMPILER = $(SHELL) $(top_srcdir)/tests/cli/run-cli.sh
SH_LOG_DRIVER = $(LOG_DRIVER)
SH_LOG_COMPILER = $(SHELL)
AM_TESTS_ENVIRONMENT = SPURDYN=$(abs_top_builddir)/src/spurdyn; \
	SD_SRCDIR=$(abs_top_srcdir); SD_DATA=$(abs_top_srcdir)/data; \
	LC_ALL=C; TMUX_BIN='$(TMUX)'; GNUPLOT='$(GNUPLOT)'; COLUMNS=80; VALGRIND='$(VALGRIND)'; \
	MPIRUN='$(MPIRUN)'; \
	export SPURDYN SD_SRCDIR SD_DATA LC_ALL TMUX_BIN GNUPLOT COLUMNS VALGRIND MPIRUN;

EXTRA_DIST = bootstrap README.md COPYING doc man/spurdyn.1.in data tests/tap.h tests/fixtures.h tests/mat2.h tests/lsan.supp \
	tests/features.sh tests/tui/lib.sh tests/reproduce.sh tests/paper-default.expect tests/pngink.py \
	$(SH_TESTS) .ci/run tests/fuzz/run.sh tests/fuzz/long.sh tests/fuzz/STATUS.md
# make check-valgrind: a representative batch session (a run, impacts,
# exports, a sweep on -j 2, save and replay) under valgrind memcheck, which
# must be clean; the suppressions and their reasons are in tests/valgrind.supp.
# Not part of `make check` (it needs valgrind and a build without ASan).
VALGRIND_TESTS = tests/valgrind.sh
EXTRA_DIST += $(VALGRIND_TESTS) tests/valgrind.supp
check-valgrind: all
	$(MAKE) $(AM_MAKEFLAGS) check TESTS='$(VALGRIND_TESTS)' \
	  TEST_SUITE_LOG=tests/valgrind-suite.log
.PHONY: check-valgrind

# A long session (issue 26 item 5): 10^5 random commands in one session,
# its resident size sampled; not part of `make check` (minutes, longer
# under ASan: configure with CFLAGS=-fsanitize=address to run it there).
# SOAK_N=N sets the number of commands, SD_SEED=N the sequence.
EXTRA_PROGRAMS_SOAK = tests/ui/soak
tests_ui_soak_SOURCES = tests/ui/soak.c tests/ui/cmdgen.h tests/ui/cmdgen.c
tests_ui_soak_CPPFLAGS = $(UI_CPPFLAGS) -I$(top_srcdir)/tests
tests_ui_soak_LDADD = $(UI_LIBS)
soak: tests/ui/soak$(EXEEXT)
	tests/ui/soak$(EXEEXT)
.PHONY: soak
# The test scripts, expected outputs and fixtures are copied from the source
# tree only (a directory in EXTRA_DIST would also take the build tree's logs).
dist-hook:
	$(MKDIR_P) $(distdir)/tests
	cp -pR $(srcdir)/tests/cli $(srcdir)/tests/tui $(srcdir)/tests/readers $(distdir)/tests/
	$(MKDIR_P) $(distdir)/tests/fuzz
	cp -pR $(srcdir)/tests/fuzz/seeds $(srcdir)/tests/fuzz/regress $(srcdir)/tests/fuzz/*.dict \
	  $(distdir)/tests/fuzz/
	chmod -R u+w $(distdir)/tests
CLEANFILES = tests/valgrind-suite.log
# The fuzzers' working corpus and findings are hours of machine time, not
# build products: make clean keeps them (a rebuild with other flags needs a
# clean), make distclean removes them.
clean-local:
	-rm -rf tests/cli/*.out tests/cli/*.stderr tests/out paper-figures
distclean-local:
	-rm -rf tests/fuzz/corpus tests/fuzz/findings

# ===================== The reproduction report =====================
# doc/REPRODUCTION.md: every finding of data/paper under every shipped
# reading (tests/reproduce.sh says how each is judged).
reproduce: src/spurdyn$(EXEEXT)
	SPURDYN=$(abs_top_builddir)/src/spurdyn SD_DATA=$(abs_top_srcdir)/data LC_ALL=C \
	  FIGDIR=$(abs_top_builddir)/paper-figures GNUPLOT='$(GNUPLOT)' \
	  $(SHELL) $(srcdir)/tests/reproduce.sh -o $(srcdir)/doc/REPRODUCTION.md
	@echo "wrote $(srcdir)/doc/REPRODUCTION.md"
.PHONY: reproduce

# ===================== The README's figures =====================
# doc/figures/*.png are committed, made by the command files of
# data/examples named after them; `make figures` regenerates them in the
# source tree (gnuplot needed) and says which changed.
README_FIGURES = doc/figures/fig-phase.png doc/figures/fig-poincare.png \
	doc/figures/fig-bifurcation.png doc/figures/fig-kv.png doc/figures/fig-phase-eng.png
figures: src/spurdyn$(EXEEXT)
	@test -n '$(GNUPLOT)' || { echo "make figures: gnuplot was not found by configure"; exit 1; }
	$(MKDIR_P) figures.tmp
	@set -e; for f in $(README_FIGURES); do \
	  b=`basename $$f .png`; \
	  (cd figures.tmp && LC_ALL=C GNUPLOT='$(GNUPLOT)' $(abs_top_builddir)/src/spurdyn -b -e \
	    --no-init $(abs_top_srcdir)/data/examples/$$b.sd > /dev/null); \
	  if cmp -s figures.tmp/$$b.png $(srcdir)/$$f; then echo "$$f: unchanged"; \
	  else cp figures.tmp/$$b.png $(srcdir)/$$f; echo "$$f: regenerated"; fi; \
	done
	rm -rf figures.tmp
.PHONY: figures

# ===================== Benchmarks (not tests) =====================
# The tables of sd_pow109 (src/core/pow109.c) are generated by
# tools/gen-pow109.py and committed; `make gen-pow109` regenerates them and
# shows what changed (nothing, unless the generator changed).  Not run at
# build time: Python is no build dependency.
PYTHON3 = python3
EXTRA_DIST += tools/gen-pow109.py
gen-pow109:
	$(PYTHON3) $(srcdir)/tools/gen-pow109.py > $(srcdir)/src/core/pow109.c.new
	@if cmp -s $(srcdir)/src/core/pow109.c $(srcdir)/src/core/pow109.c.new; then \
	  echo "src/core/pow109.c: regenerated, byte for byte the same"; \
	  rm -f $(srcdir)/src/core/pow109.c.new; \
	else \
	  diff -u $(srcdir)/src/core/pow109.c $(srcdir)/src/core/pow109.c.new | head -40; \
	  mv $(srcdir)/src/core/pow109.c.new $(srcdir)/src/core/pow109.c; \
	  echo "src/core/pow109.c: regenerated with the changes above"; \
	fi
.PHONY: gen-pow109

# Built only by `make bench` (EXTRA_PROGRAMS); they print, so they are not core.
EXTRA_PROGRAMS = bench/bench-dyn bench/bench-sweep bench/bench-map bench/bench-batch \
	$(EXTRA_PROGRAMS_SOAK)
bench_bench_batch_CPPFLAGS = $(UNIT_CPPFLAGS)
bench_bench_batch_LDADD = $(UNIT_LDADD)
bench_bench_dyn_CPPFLAGS = $(UNIT_CPPFLAGS)
bench_bench_dyn_LDADD = $(UNIT_LDADD)
bench_bench_sweep_CPPFLAGS = $(UNIT_CPPFLAGS)
bench_bench_sweep_LDADD = $(UNIT_LDADD)
bench_bench_map_SOURCES = bench/bench-map.c bench/bench-map-setup.h
bench_bench_map_CPPFLAGS = $(UNIT_CPPFLAGS)
bench_bench_map_LDADD = $(UNIT_LDADD)
# The same map across MPI ranks against threads (--with-mpi builds only):
# it uses the session's MPI transport, so it links the UI library.
EXTRA_PROGRAMS += bench/bench-map-mpi
bench_bench_map_mpi_SOURCES = bench/bench-map-mpi.c bench/bench-map-setup.h
bench_bench_map_mpi_CPPFLAGS = $(UI_CPPFLAGS)
bench_bench_map_mpi_LDADD = $(UI_LIBS)
BENCH_MPIRUN_FLAGS = --bind-to none --oversubscribe
CLEANFILES += $(EXTRA_PROGRAMS) $(FUZZ_PROGS)
# The XPPAUT model of the sweep benchmark (run when xppaut is installed).
EXTRA_DIST += bench/sweep.ode
# The work-precision study (`make bench-wp`): its table, and the figure in
# doc/figures drawn by bench/wp.gp.
EXTRA_PROGRAMS += bench/bench-wp
bench_bench_wp_CPPFLAGS = $(UNIT_CPPFLAGS)
bench_bench_wp_LDADD = $(UNIT_LDADD)
EXTRA_DIST += bench/wp.gp
bench-wp: bench/bench-wp$(EXEEXT)
	./bench/bench-wp$(EXEEXT) > bench-wp.dat
	cat bench-wp.dat
	@if test -n '$(GNUPLOT)'; then \
	  LC_ALL=C.UTF-8 $(GNUPLOT) -e "datafile='bench-wp.dat'; outfile='$(srcdir)/doc/figures/work-precision.png'" \
	    $(srcdir)/bench/wp.gp && echo "wrote $(srcdir)/doc/figures/work-precision.png"; \
	else echo "bench-wp: gnuplot was not found by configure: no figure"; fi
.PHONY: bench-wp
if HAVE_MPI
BENCH_MPI = bench/bench-map-mpi$(EXEEXT)
endif
bench: bench/bench-dyn$(EXEEXT) bench/bench-sweep$(EXEEXT) bench/bench-map$(EXEEXT) bench/bench-batch$(EXEEXT) $(BENCH_MPI)
	./bench/bench-batch$(EXEEXT)
	./bench/bench-dyn$(EXEEXT)
	./bench/bench-sweep$(EXEEXT) $(srcdir)/bench/sweep.ode
	./bench/bench-map$(EXEEXT)
	@if test -n '$(BENCH_MPI)'; then \
	  if test "`id -u`" = 0; then \
	    OMPI_ALLOW_RUN_AS_ROOT=1; OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; \
	    export OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM; fi; \
	  echo "$(MPIRUN) $(BENCH_MPIRUN_FLAGS) -np 2 ./$(BENCH_MPI)"; \
	  $(MPIRUN) $(BENCH_MPIRUN_FLAGS) -np 2 ./$(BENCH_MPI); \
	fi
.PHONY: bench
