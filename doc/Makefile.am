man_MANS = aniso.1
EXTRA_DIST = aniso.1 guide.md benchmarks.md
