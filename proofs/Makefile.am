# proofs/: the supplementary's derivations as claim files.
proofsdir = $(pkgdatadir)/proofs
dist_proofs_DATA =
