# proofs/: the supplementary material's derivations as claim files, checked
# step by step by `aniso prove` (installed to $(pkgdatadir)/proofs, where
# `aniso prove` looks by default).  tests/test_prove_cli.sh checks them all
# in `make check`.
proofsdir = $(pkgdatadir)/proofs
dist_proofs_DATA = \
	jitter-profile.claim \
	polar-cones.claim \
	bigO-sum.claim \
	constant-direction.claim \
	worst-regimes.claim \
	worst-infimum.claim \
	best-case.claim \
	pilleboue-isotropic.claim \
	shift-variance.claim \
	normalisation.claim \
	regular-grid.claim \
	knees.claim

# The claim language and what each file proves, installed with the other
# documentation (doc/theory.md section 7 points to it).
proofsdocdir = $(docdir)/proofs
dist_proofsdoc_DATA = README.md
