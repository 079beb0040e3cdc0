ACLOCAL_AMFLAGS = -I m4
SUBDIRS = src tests proofs doc bench

pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = aniso.pc

EXTRA_DIST = README.md COPYING scripts/install-deps.sh scripts/quickstart.sh scripts/main-job.sh \
	.ci/run bootstrap

.PHONY: bench
bench: all
	$(MAKE) -C bench bench

# Run each libFuzzer harness for a bounded time (needs --enable-fuzzing;
# tests/fuzz/fuzz.am).  make fuzz FUZZ_SECONDS=N to change the time.
.PHONY: fuzz
fuzz: all
	$(MAKE) -C tests fuzz
