# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# Test suites: one Check program per module (test_<module>.c), plus the CLI
# tests that run the built binary.  Module groups add their suites through
# the *.am fragments included at the end.

AM_CPPFLAGS = -I$(top_builddir) -I$(top_srcdir)/src \
	-DTEST_SRCDIR='"$(abs_srcdir)"' -DTEST_BUILDDIR='"$(abs_builddir)"' \
	-DANISO_BIN='"$(abs_top_builddir)/src/aniso"' \
	-DPROOFS_DIR='"$(abs_top_srcdir)/proofs"'
AM_CFLAGS = $(WARN_CFLAGS) $(OPENMP_CFLAGS) $(CHECK_CFLAGS) $(GSL_CFLAGS) $(MPFR_CFLAGS) \
	$(FFTW_CFLAGS) $(JANSSON_CFLAGS)
LDADD = libtestutil.la $(top_builddir)/src/libaniso.la $(CHECK_LIBS) $(GSL_LIBS) $(MPFR_LIBS) \
	$(JANSSON_LIBS) -lm
# -static links the uninstalled libaniso statically, so suites that test
# internal helpers (aniso_smp_*, aniso_exec_*, not exported by the shared
# library) can reach them.
AM_LDFLAGS = $(OPENMP_CFLAGS) -static

# Check forks each test by default; the sanitizer build and the thread
# tests are simpler to read without it.
# The Check timeouts only catch hangs; they are scaled by the machine's
# load measured as each suite starts (calibrate.sh, issue 23).
AM_TESTS_ENVIRONMENT = CK_DEFAULT_TIMEOUT=600; export CK_DEFAULT_TIMEOUT; \
	CK_TIMEOUT_MULTIPLIER=`$(SHELL) $(srcdir)/calibrate.sh`; export CK_TIMEOUT_MULTIPLIER; \
	ANISO_BIN='$(abs_top_builddir)/src/aniso'; export ANISO_BIN; \
	PROOFS_DIR='$(abs_top_srcdir)/proofs'; export PROOFS_DIR; \
	TEST_SRCDIR='$(abs_srcdir)'; export TEST_SRCDIR; \
	ANISO_BUILD_CFLAGS='$(CFLAGS)'; export ANISO_BUILD_CFLAGS; \
	ANISO_BUILD_LDFLAGS='$(LDFLAGS)'; export ANISO_BUILD_LDFLAGS; \
	ANISO_BUILD_CC='$(CC)'; export ANISO_BUILD_CC;

check_PROGRAMS =
TESTS =
EXTRA_DIST = data
noinst_HEADERS = testutil.h

# The expensive tier: `make check` runs the quick tests (ANISO_TEST_LEVEL
# unset); `make check-expensive` also runs the long statistical ones.
check-expensive:
	ANISO_TEST_LEVEL=expensive; export ANISO_TEST_LEVEL; \
	$(MAKE) $(AM_MAKEFLAGS) check

TESTS += test_cli.sh check-layers.sh check-funclen.sh test_robust.sh test_pkgconfig.sh
EXTRA_DIST += lib.sh test_cli.sh check-layers.sh check-funclen.sh test_robust.sh test_pkgconfig.sh fuzz/fuzz.am
# A user's sampler as users run it: exec: batches, --jobs, no orphans,
# --input folders and globs, escaped headers (issues 22, 23).
TESTS += test_exec_batch.sh
EXTRA_DIST += test_exec_batch.sh sleeping-sampler.sh
# issue 23: the exported symbols against the headers; outputs, signals, limits
TESTS += test_symbols.sh test_outputs.sh
EXTRA_DIST += test_symbols.sh test_outputs.sh calibrate.sh
# issue 23: public structs keep the ABI policy (opaque, or a versioned
# layout); no name printed by any command can add a line (test_names.sh)
TESTS += check-abi.sh test_names.sh
EXTRA_DIST += check-abi.sh test_names.sh

# The Python module (python/, doc/python.md): skipped (77), naming the
# missing packages, when configure did not build it.
TESTS += test_python.sh
EXTRA_DIST += test_python.sh
AM_TESTS_ENVIRONMENT += ANISO_PYTHON='$(PYTHON)'; export ANISO_PYTHON; \
	ANISO_PYTHON_MODULE_DIR='$(abs_top_builddir)/python'; export ANISO_PYTHON_MODULE_DIR; \
	ANISO_PYTHON_TESTS='$(abs_top_srcdir)/python/tests'; export ANISO_PYTHON_TESTS; \
	ANISO_PYTHON_MISSING='$(python_missing_note)'; export ANISO_PYTHON_MISSING;
if HAVE_PYTHON
AM_TESTS_ENVIRONMENT += ANISO_PYTHON_BUILT=yes; export ANISO_PYTHON_BUILT;
endif

# MPI (configure --with-mpi): the scheduler and the program under mpirun.
# test_sched_mpi is a plain program (Check forks, and a forked child cannot
# use MPI); the scripts skip (77) when mpirun is missing.
EXTRA_DIST += test_sched_mpi.sh test_mpi.sh test_sched_mpi.c
if HAVE_MPI
AM_TESTS_ENVIRONMENT += MPIRUN='$(MPIRUN)'; export MPIRUN;
TESTS += test_sched_mpi.sh test_mpi.sh
endif

# Without Check (configure says so) the suites that need it are replaced
# by one that fails saying what to install.
if HAVE_CHECK
# The shared test library: the Check runner, the expensive tier, temporary
# files and point-set helpers, linked into every test program.
check_LTLIBRARIES = libtestutil.la
libtestutil_la_SOURCES = testutil.c

check_PROGRAMS += test_error test_rng test_pointset test_transform test_sched
TESTS += test_error test_rng test_pointset test_transform test_sched
check_PROGRAMS += test_outfile
TESTS += test_outfile
# test_sched_mpi takes its items from the shared test library, so it is
# built where that library is (without Check, test_sched_mpi.sh skips).
if HAVE_MPI
check_PROGRAMS += test_sched_mpi
test_sched_mpi_SOURCES = test_sched_mpi.c
endif

include samplers.am
include theory.am
include spectrum.am
include measure.am
include verify.am
include report.am
include fuzz/fuzz.am
else
TESTS += no-check.sh
no-check.sh:
	@printf '%s\n' '#!/bin/sh' \
	  'echo "make check needs the Check unit-test library (>= 0.11), which configure did not find:"' \
	  'echo "install it (Debian: apt-get install check) and run configure again."' \
	  'exit 1' > $@ && chmod +x $@
CLEANFILES = no-check.sh
fuzz:
	@echo "make fuzz needs Check and clang: see tests/fuzz/fuzz.am"; exit 1
endif
