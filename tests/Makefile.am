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
# -no-install: test programs run from the build tree without libtool's
# wrapper scripts relinking them.
AM_LDFLAGS = $(OPENMP_CFLAGS) -no-install

# Check forks each test by default; the sanitizer build and the thread
# tests are simpler to read without it.
AM_TESTS_ENVIRONMENT = CK_DEFAULT_TIMEOUT=600; export CK_DEFAULT_TIMEOUT; \
	ANISO_BIN='$(abs_top_builddir)/src/aniso'; export ANISO_BIN; \
	PROOFS_DIR='$(abs_top_srcdir)/proofs'; export PROOFS_DIR; \
	TEST_SRCDIR='$(abs_srcdir)'; export TEST_SRCDIR;

check_PROGRAMS =
TESTS =
EXTRA_DIST = data
noinst_HEADERS = testutil.h

# The shared test library: the Check runner, the expensive tier, temporary
# files and point-set helpers, linked into every test program.
check_LTLIBRARIES = libtestutil.la
libtestutil_la_SOURCES = testutil.c

# The expensive tier: `make check` runs the quick tests (ANISO_TEST_LEVEL
# unset); `make check-expensive` also runs the long statistical ones.
.PHONY: check-expensive
check-expensive:
	ANISO_TEST_LEVEL=expensive; export ANISO_TEST_LEVEL; \
	$(MAKE) $(AM_MAKEFLAGS) check

check_PROGRAMS += test_error test_rng test_pointset test_transform
TESTS += test_error test_rng test_pointset test_transform
TESTS += test_cli.sh check-layers.sh
EXTRA_DIST += test_cli.sh check-layers.sh

include samplers.am
include theory.am
include spectrum.am
include verify.am
include report.am
