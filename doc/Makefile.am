man_MANS = aniso.1
dist_doc_DATA = guide.md report-schema.json benchmarks.md findings.md
EXTRA_DIST = aniso.1
