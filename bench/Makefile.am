# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the aniso authors; see COPYING.
# Benchmarks: `make bench` builds the programs, runs them and writes
# their sections of doc/benchmarks.md (machine, date, numbers).  They are not part of
# `make check`: timings belong here, not in unit tests.

AM_CPPFLAGS = -I$(top_builddir) -I$(top_srcdir)/src -DPROOFS_DIR='"$(abs_top_srcdir)/proofs"' \
	-DANISO_BIN='"$(abs_top_builddir)/src/aniso"'
AM_CFLAGS = $(WARN_CFLAGS) $(OPENMP_CFLAGS) $(GSL_CFLAGS) $(MPFR_CFLAGS) $(FFTW_CFLAGS) \
	$(BLAS_CFLAGS)
LDADD = $(top_builddir)/src/libaniso.la $(GSL_LIBS) $(MPFR_LIBS) $(FFTW_LIBS) $(BLAS_LIBS) -lm
AM_LDFLAGS = $(OPENMP_CFLAGS)

EXTRA_PROGRAMS = bench_samplers
bench_samplers_SOURCES = bench_samplers.c
include benches.am

EXTRA_DIST = run-bench.sh
CLEANFILES = $(EXTRA_PROGRAMS)

# MPI strong scaling (configure --with-mpi only): a script, copied beside
# the programs so that run-bench.sh runs it like them.
MPI_BENCHES =
EXTRA_DIST += bench_mpi.sh
CLEANFILES += bench_mpi
if HAVE_MPI
MPI_BENCHES += bench_mpi
# the scheduler's own cost per call, run by bench_mpi under mpirun
noinst_PROGRAMS = bench_sched_mpi
endif
EXTRA_DIST += bench_sched_mpi.c
bench_sched_mpi_SOURCES = bench_sched_mpi.c
bench_mpi: $(srcdir)/bench_mpi.sh
	cp $(srcdir)/bench_mpi.sh $@ && chmod +x $@

# The per-item times of doc/scaling.md's model (any build): a script, copied
# like bench_mpi.
SCRIPT_BENCHES = bench_items
EXTRA_DIST += bench_items.sh
CLEANFILES += bench_items
bench_items: $(srcdir)/bench_items.sh
	cp $(srcdir)/bench_items.sh $@ && chmod +x $@
SCRIPT_BENCHES += bench_exec
EXTRA_DIST += bench_exec.sh jitter_sampler.py
CLEANFILES += bench_exec
bench_exec: $(srcdir)/bench_exec.sh
	sed 's|^srcdir_default=$$|srcdir_default=$(abs_srcdir)|' $(srcdir)/bench_exec.sh >$@ && chmod +x $@
# The false-NOMODEL rate (a script, like bench_items).
SCRIPT_BENCHES += bench_nomodel
EXTRA_DIST += bench_nomodel.sh
CLEANFILES += bench_nomodel
bench_nomodel: $(srcdir)/bench_nomodel.sh
	cp $(srcdir)/bench_nomodel.sh $@ && chmod +x $@
# How often verify --budget and --sizes quick decide (a script, like bench_nomodel).
SCRIPT_BENCHES += bench_budget
EXTRA_DIST += bench_budget.sh
CLEANFILES += bench_budget
bench_budget: $(srcdir)/bench_budget.sh
	cp $(srcdir)/bench_budget.sh $@ && chmod +x $@

# The Python module against the CLI (needs the module: configure found
# Python 3 and NumPy): a script, copied like bench_items.
EXTRA_DIST += bench_python.sh
CLEANFILES += bench_python
if HAVE_PYTHON
SCRIPT_BENCHES += bench_python
endif
bench_python: $(srcdir)/bench_python.sh
	cp $(srcdir)/bench_python.sh $@ && chmod +x $@

# BENCH names the benchmarks to run (default all); each one's section of
# doc/benchmarks.md is replaced, the rest of the file is kept.
BENCH = $(EXTRA_PROGRAMS) $(SCRIPT_BENCHES) $(MPI_BENCHES)
bench: $(BENCH) $(noinst_PROGRAMS)
	MPIRUN='$(MPIRUN)'; export MPIRUN; PYTHON='$(PYTHON)'; export PYTHON; \
	ANISO_SRCDIR='$(abs_top_srcdir)'; export ANISO_SRCDIR; \
	SHELL="$(SHELL)" $(SHELL) $(srcdir)/run-bench.sh "$(abs_top_srcdir)/doc/benchmarks.md" $(BENCH)
