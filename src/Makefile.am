# libaniso and the aniso program.  Module groups add themselves through the
# *.am fragments included below, so that each group's files are listed in
# one place.

AM_CPPFLAGS = -I$(top_builddir) -I$(srcdir) -DANISO_PKGDATADIR='"$(pkgdatadir)"'
AM_CFLAGS = $(WARN_CFLAGS) $(OPENMP_CFLAGS) $(GSL_CFLAGS) $(MPFR_CFLAGS) $(FFTW_CFLAGS) \
	$(JANSSON_CFLAGS) $(PNG_CFLAGS) $(BLAS_CFLAGS)

lib_LTLIBRARIES = libaniso.la
libaniso_la_SOURCES = error.c rng.c outfile.c pointset.c sampler.c exec.c exec.h \
	transform.c
libaniso_la_LIBADD = $(GSL_LIBS) $(MPFR_LIBS) $(FFTW_LIBS) $(JANSSON_LIBS) $(PNG_LIBS) \
	$(BLAS_LIBS) -lm
libaniso_la_LDFLAGS = -version-info 0:0:0 $(OPENMP_CFLAGS)

anisoincludedir = $(includedir)/aniso
anisoinclude_HEADERS = aniso.h error.h rng.h outfile.h pointset.h sampler.h transform.h

bin_PROGRAMS = aniso
aniso_SOURCES = cli/main.c cli/cli.c cli/cli.h cli/commands.h \
	cli/cmd_samplers.c cli/cmd_generate.c
aniso_LDADD = libaniso.la $(GSL_LIBS) $(MPFR_LIBS) $(JANSSON_LIBS) -lm
aniso_LDFLAGS = $(OPENMP_CFLAGS)

include samplers/samplers.am
include theory.am
include spectrum.am
include verify.am
include report.am
