# SPDX-License-Identifier: MIT
# swinglab: one non-recursive Makefile. Each folder lists its own files in a
# fragment of its own (core/DOMAIN/DOMAIN.am, io/io.am, tui/tui.am,
# tui/commands/commands.am, recordings/recordings.am, tests/*.am), included
# below, so that this file stays a table of contents.

ACLOCAL_AMFLAGS = -I m4
AM_CPPFLAGS = -I$(top_srcdir) -I$(top_builddir)
AM_CFLAGS = -std=c11 $(WARN_CFLAGS) $(SAN_CFLAGS)
AM_LDFLAGS = $(SAN_CFLAGS)

EXTRA_DIST = bootstrap .ci/run swingcore.pc.in
CLEANFILES =
# configure's exit trap runs `rm -f core ... && rm -f confdefs.h`; with the
# core/ folder of this layout the first rm fails and confdefs.h stays.
DISTCLEANFILES = confdefs.h
BUILT_SOURCES =
noinst_PROGRAMS =
noinst_LTLIBRARIES =
check_PROGRAMS =
check_SCRIPTS =
TESTS =
dist_noinst_DATA =
dist_noinst_SCRIPTS =
EXTRA_PROGRAMS =
bench_bins =

# ---- libswingcore: computes; no curses, no ports, no printing ------------
# The installed library exports the documented API only: the functions and
# tables declared in the installed headers (core/exports.sh lists them from
# the headers at build time, so the list cannot drift from them). Private
# helpers (core/base/linalg.h, *_internal.h, ...) and the SUNDIALS code
# linked into it stay hidden. The program's own layers and the unit tests
# link libswingcore_internal.la instead: the same objects, every symbol.
lib_LTLIBRARIES = libswingcore.la
libswingcore_la_SOURCES =
libswingcore_la_LDFLAGS = -version-info $(SWINGCORE_LT_VERSION) \
	-export-symbols core/swingcore.sym $(AM_LDFLAGS)
libswingcore_la_LIBADD = $(SUNDIALS_LIBS) -lm
EXTRA_libswingcore_la_DEPENDENCIES = core/swingcore.sym
noinst_LTLIBRARIES += libswingcore_internal.la
libswingcore_internal_la_LIBADD = $(SUNDIALS_LIBS) -lm
core/swingcore.sym: $(nobase_swingcore_HEADERS) $(srcdir)/core/exports.sh
	$(AM_V_GEN)$(MKDIR_P) core && \
	$(SHELL) $(srcdir)/core/exports.sh '$(CC)' '$(srcdir)' $(nobase_swingcore_HEADERS) >$@.tmp && \
	mv $@.tmp $@
CLEANFILES += core/swingcore.sym core/swingcore.sym.tmp
EXTRA_DIST += core/exports.sh
# Headers include each other as "core/DOMAIN/x.h": install them, folders
# kept, under $(includedir)/swingcore (swingcore.pc adds that to -I).
swingcoredir = $(includedir)/swingcore
nobase_swingcore_HEADERS = core/swingcore.h
pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = swingcore.pc

# ---- libswingio (not installed): the world into samples ------------------
noinst_LTLIBRARIES += libswingio.la
libswingio_la_SOURCES =
libswingio_la_CFLAGS = $(AM_CFLAGS) $(SERIALPORT_CFLAGS)
libswingio_la_LIBADD = $(SERIALPORT_LIBS)

# ---- the program -----------------------------------------------------------
bin_PROGRAMS = swinglab
swinglab_SOURCES =
swinglab_CFLAGS = $(AM_CFLAGS) $(NCURSES_CFLAGS)
swinglab_LDADD = libswingio.la libswingcore_internal.la $(NCURSES_LIBS) $(SERIALPORT_LIBS) $(SUNDIALS_LIBS) -lm
# Link the uninstalled libraries statically: ./swinglab in the build tree is
# then the real binary, not a libtool wrapper script.
swinglab_LDFLAGS = -static $(AM_LDFLAGS)

# ---- tests: every program and script speaks TAP ---------------------------
# Check writes TAP when CK_TAP_LOG_FILE_NAME is '-', so automake counts each
# test case, not each program.
TEST_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS) -DSRCDIR='"$(abs_top_srcdir)"' -DBUILDDIR='"$(abs_top_builddir)"' -DSHARED_DATA='"$(SHARED_DATA)"'
TEST_LIBS = libswingio.la libswingcore_internal.la $(CHECK_LIBS) $(SERIALPORT_LIBS) $(SUNDIALS_LIBS) -lm
TEST_EXTENSIONS = .sh
LOG_DRIVER = env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
SH_LOG_DRIVER = $(LOG_DRIVER)
SH_LOG_COMPILER = $(SHELL)
AM_TESTS_ENVIRONMENT = \
	CK_TAP_LOG_FILE_NAME=- CK_VERBOSITY=silent CK_DEFAULT_TIMEOUT=120 \
	top_srcdir='$(abs_top_srcdir)' top_builddir='$(abs_top_builddir)' \
	SHARED_DATA='$(SHARED_DATA)' SWINGLAB='$(abs_top_builddir)/swinglab$(EXEEXT)' \
	TMUX_BIN='$(TMUX)' PYTHON3='$(PYTHON3)' CC='$(CC)' SAN_CFLAGS='$(SAN_CFLAGS)'; \
	export CK_TAP_LOG_FILE_NAME CK_VERBOSITY CK_DEFAULT_TIMEOUT top_srcdir top_builddir SHARED_DATA SWINGLAB TMUX_BIN PYTHON3 CC SAN_CFLAGS;
EXTRA_DIST += tests/lib.sh

if !HAVE_CHECK
# Without Check the suite cannot run: fail loudly instead of passing with nothing.
TESTS += tests/no-check.sh
endif
EXTRA_DIST += tests/no-check.sh

AM_DISTCHECK_CONFIGURE_FLAGS = --with-shared-data='$(SHARED_DATA)'

include $(srcdir)/core/base/base.am
include $(srcdir)/core/sensor/sensor.am
include $(srcdir)/core/swing/swing.am
include $(srcdir)/core/physics/physics.am
include $(srcdir)/core/kalman/kalman.am
include $(srcdir)/core/synth/synth.am
include $(srcdir)/io/io.am
include $(srcdir)/tui/tui.am
include $(srcdir)/tui/commands/commands.am
include $(srcdir)/recordings/recordings.am
include $(srcdir)/doc/doc.am
include $(srcdir)/tests/tests.am
include $(srcdir)/tests/bench/bench.am
include $(srcdir)/tests/fuzz/fuzz.am

# The fragments above list core's files in libswingcore_la_SOURCES; the
# internal library is built from the same objects.
libswingcore_internal_la_SOURCES = $(libswingcore_la_SOURCES)

# `make bench`: every performance figure, medians of runs, into doc/benchmarks.md.
bench: all $(bench_bins)
	@$(SHELL) $(top_srcdir)/tests/bench/run
.PHONY: bench
