ACLOCAL_AMFLAGS = -I m4
SUBDIRS = src tests proofs doc bench

pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = aniso.pc

EXTRA_DIST = README.md scripts/install-deps.sh scripts/quickstart.sh scripts/main-job.sh \
	.ci/run bootstrap

.PHONY: bench
bench: all
	$(MAKE) -C bench bench
