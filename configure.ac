dnl SPDX-License-Identifier: GPL-3.0-or-later
dnl Copyright (C) 2026 the aniso authors; see COPYING.
AC_PREREQ([2.69])
AC_INIT([aniso], [0.1.0], [], [aniso])
AC_CONFIG_SRCDIR([src/core/pointset.c])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([1.15 foreign subdir-objects -Wall -Wno-portability parallel-tests color-tests])
AM_SILENT_RULES([yes])
AM_PROG_AR
LT_INIT

dnl libaniso's interface version, by libtool's rules (not the package
dnl version): on a release, if the interface changed at all, REVISION=0 and
dnl CURRENT+1, else REVISION+1; if interfaces were added, AGE+1; if any were
dnl removed or changed incompatibly, AGE=0.
dnl 2:0:0 (issue 23): 33 internal functions left the export list (removed
dnl interfaces) and aniso_init, aniso_thread_cap, aniso_output_*,
dnl aniso_outfile_{is_stream,names_stdout,set_fifo_wait,remove_temporaries},
dnl aniso_nufft_{grid_for,work_bytes} and the scheduler's setters came in.
dnl 3:0:0 (issues 22, 23): interfaces changed incompatibly since 2:0:0
dnl (aniso_verify_options' tolerance, alpha, ... became its verdict rules,
dnl fields were added inside public structs: aniso_verify_claim,
dnl aniso_report_options, aniso_report_result), so CURRENT+1 and AGE=0;
dnl added ones (aniso_plot_set_gnuplot_program, aniso_report_default_name,
dnl ...) do not count for AGE after an incompatible change.
dnl 4:0:0 (issue 23, the ABI policy): aniso_report_result became opaque,
dnl text fields left aniso_floor_prediction, aniso_verify_counts and the
dnl model check's result, aniso_rate_confirmation's model became a pointer,
dnl the verify, variance and report options gained their layout stamp and
dnl their options_default became static inline (rules 2 and 4: CURRENT+1,
dnl AGE=0).
ANISO_LT_CURRENT=4
ANISO_LT_REVISION=0
ANISO_LT_AGE=0
AC_SUBST([ANISO_LT_CURRENT])
AC_SUBST([ANISO_LT_REVISION])
AC_SUBST([ANISO_LT_AGE])

dnl Autoconf 2.70+ AC_PROG_CC selects the newest C standard the compiler
dnl supports (C11 or later); aniso uses C11 (_Thread_local).
AC_PROG_CC
AS_CASE([$ac_prog_cc_stdc], [c11|c17|c2x|c23], [],
  [AC_MSG_ERROR([aniso needs a C11 compiler (found: ${ac_prog_cc_stdc:-unknown})])])
AC_C_INLINE
AC_OPENMP
AC_SUBST([OPENMP_CFLAGS])

PKG_PROG_PKG_CONFIG

dnl --- required libraries ---------------------------------------------------
PKG_CHECK_MODULES([GSL], [gsl >= 2.5])
dnl Check is needed only by `make check`: without it the library and the
dnl program build, and `make check` says what is missing.
PKG_CHECK_MODULES([CHECK], [check >= 0.11], [have_check=yes],
  [have_check="no (make check will ask for it: install check >= 0.11)"])
AM_CONDITIONAL([HAVE_CHECK], [test "x$have_check" = xyes])

dnl MPFR ships mpfr.pc since 4.1; older systems only have the header, and
dnl then aniso.pc cannot name it in Requires.private (it lists -lmpfr in
dnl Libs.private instead).
PC_REQUIRES_PRIVATE_MPFR=""
PC_LIBS_PRIVATE_MPFR=""
PKG_CHECK_MODULES([MPFR], [mpfr >= 4.0], [PC_REQUIRES_PRIVATE_MPFR="mpfr"],
  [AC_CHECK_HEADER([mpfr.h], [], [AC_MSG_ERROR([MPFR not found: install libmpfr-dev])])
   AC_CHECK_LIB([mpfr], [mpfr_init2], [MPFR_LIBS="-lmpfr -lgmp"; PC_LIBS_PRIVATE_MPFR="-lmpfr -lgmp"],
                [AC_MSG_ERROR([MPFR not found: install libmpfr-dev])], [-lgmp])])
AC_SUBST([PC_REQUIRES_PRIVATE_MPFR])
AC_SUBST([PC_LIBS_PRIVATE_MPFR])

dnl --- Arb: ball arithmetic for certified claim steps (required) ---------------
dnl Debian's libflint-arb-dev has no .pc file: header and library by hand.
AC_CHECK_HEADER([arb.h], [], [AC_MSG_ERROR([Arb not found: install libflint-arb-dev])])
save_LIBS=$LIBS
LIBS=""
AC_SEARCH_LIBS([arb_hypgeom_bessel_j], [flint-arb arb], [ARB_LIBS="$LIBS -lflint"],
  [AC_MSG_ERROR([Arb not found: install libflint-arb-dev])], [-lflint -lmpfr -lgmp])
LIBS=$save_LIBS
AC_SUBST([ARB_LIBS])
dnl --- end of Arb ----------------------------------------------------------------

PKG_CHECK_MODULES([FFTW], [fftw3 >= 3.3])
PKG_CHECK_MODULES([JANSSON], [jansson >= 2.10])
PKG_CHECK_MODULES([PNG], [libpng >= 1.6])

dnl --- BLAS: OpenBLAS when present, else GSL's CBLAS -----------------------
AC_ARG_WITH([openblas],
  [AS_HELP_STRING([--without-openblas], [use GSL's CBLAS even if OpenBLAS is present])],
  [], [with_openblas=check])
blas_name="GSL CBLAS"
BLAS_CFLAGS=""
BLAS_LIBS=""
AS_IF([test "x$with_openblas" != xno],
  [PKG_CHECK_MODULES([OPENBLAS], [openblas], [have_openblas=yes], [have_openblas=no])
   AS_IF([test "x$have_openblas" = xno],
     [AC_CHECK_LIB([openblas], [cblas_zgemm], [have_openblas=yes; OPENBLAS_LIBS="-lopenblas"; OPENBLAS_CFLAGS=""])])
   AS_IF([test "x$have_openblas" = xyes],
     [blas_name="OpenBLAS"; BLAS_CFLAGS="$OPENBLAS_CFLAGS"; BLAS_LIBS="$OPENBLAS_LIBS"
      AC_DEFINE([HAVE_OPENBLAS], [1], [Define if OpenBLAS provides the CBLAS])])])
AS_IF([test "x$BLAS_LIBS" = x], [BLAS_LIBS="-lgslcblas"])
dnl GSL's pkg-config links gslcblas; with OpenBLAS we take GSL without it.
AS_IF([test "x$blas_name" = xOpenBLAS], [GSL_LIBS=`echo "$GSL_LIBS" | sed 's/-lgslcblas//'`])
AC_DEFINE_UNQUOTED([ANISO_BLAS_NAME], ["$blas_name"], [The BLAS aniso links])
AC_SUBST([BLAS_CFLAGS])
AC_SUBST([BLAS_LIBS])

dnl --- optional tools ----------------------------------------------------------
AC_PATH_PROG([GNUPLOT], [gnuplot], [])
AC_DEFINE_UNQUOTED([ANISO_GNUPLOT], ["${GNUPLOT:-gnuplot}"], [gnuplot program])
AC_PATH_PROGS([CHROMIUM], [chromium chromium-browser google-chrome], [])
AC_SUBST([CHROMIUM])

AC_CHECK_FUNCS([posix_spawnp pipe2])

dnl dlopen for plugin: integrands: in libc (glibc 2.34+) or in -ldl.
save_LIBS=$LIBS
LIBS=""
AC_SEARCH_LIBS([dlopen], [dl], [DL_LIBS=$LIBS],
  [AC_MSG_ERROR([dlopen not found: plugin: integrands need it])])
LIBS=$save_LIBS
AC_SUBST([DL_LIBS])

dnl --- MPI: optional, off by default ---------------------------------------------
dnl With --with-mpi the work-item scheduler (core/sched.c) deals items over
dnl the ranks of `mpirun -np K aniso ...'.  The default build has no MPI
dnl at all, so a machine without an MPI library builds aniso as before.
AC_ARG_WITH([mpi],
  [AS_HELP_STRING([--with-mpi],
    [run work items on every rank under mpirun (needs an MPI library, e.g. Debian's libopenmpi-dev openmpi-bin; off by default)])],
  [], [with_mpi=no])
mpi_state=no
AS_IF([test "x$with_mpi" != xno],
  [ANISO_CHECK_MPI([mpi_state="yes ($aniso_mpi_how)"
                    AC_DEFINE([ANISO_HAVE_MPI], [1], [Define if aniso is built with MPI])],
     [AC_MSG_ERROR([--with-mpi: no MPI library found (install libopenmpi-dev openmpi-bin, or give MPI_CFLAGS and MPI_LIBS)])])
   AC_PATH_PROGS([MPIRUN], [mpirun mpiexec], [])],
  [MPI_CFLAGS=""; MPI_LIBS=""; AC_SUBST([MPI_CFLAGS]) AC_SUBST([MPI_LIBS])])
AC_SUBST([MPIRUN])
AM_CONDITIONAL([HAVE_MPI], [test "x$mpi_state" != xno])

dnl --- the Python module `aniso' (python/): when Python 3 and NumPy are found ---
dnl Debian: python3-dev (Python.h) and python3-numpy (NumPy's C API).
AC_ARG_WITH([python],
  [AS_HELP_STRING([--with-python],
    [build the Python module `aniso' (needs Python 3 headers and NumPy: Debian's python3-dev python3-numpy; default: when found)])],
  [], [with_python=check])
python_state=no
dnl Without PYTHON=, prefer an interpreter that has NumPy: a PATH python3
dnl (pyenv, a virtualenv) often lacks the packages Debian's /usr/bin/python3
dnl has, and a module built for it would then be skipped silently.
AS_IF([test "x$with_python" != xno && test -z "$PYTHON"],
  [for aniso_py in python3 /usr/bin/python3; do
     AS_IF([$aniso_py -c 'import numpy, sysconfig' >/dev/null 2>&1],
       [PYTHON=`$aniso_py -c 'import sys; print(sys.executable)'`; break])
   done])
AS_IF([test "x$with_python" != xno],
  [AM_PATH_PYTHON([3.6], [aniso_have_python=yes], [aniso_have_python=no])
   aniso_py_missing=""
   AS_IF([test "x$aniso_have_python" = xyes],
     [AC_MSG_CHECKING([for Python 3 headers])
      PYTHON_CFLAGS=`$PYTHON -c 'import sysconfig; print("-I" + sysconfig.get_paths()[["include"]])' 2>/dev/null`
      save_CPPFLAGS=$CPPFLAGS
      CPPFLAGS="$CPPFLAGS $PYTHON_CFLAGS"
      AC_COMPILE_IFELSE([AC_LANG_SOURCE([[#include <Python.h>
int f(void) { return PY_MAJOR_VERSION; }]])],
        [AC_MSG_RESULT([$PYTHON_CFLAGS])],
        [AC_MSG_RESULT([no]); aniso_py_missing="python3-dev"])
      AC_MSG_CHECKING([for NumPy's C API])
      NUMPY_CFLAGS=`$PYTHON -c 'import numpy; print("-I" + numpy.get_include())' 2>/dev/null`
      CPPFLAGS="$CPPFLAGS $NUMPY_CFLAGS"
      AS_IF([test "x$NUMPY_CFLAGS" != x],
        [AC_COMPILE_IFELSE([AC_LANG_SOURCE([[#include <Python.h>
#include <numpy/arrayobject.h>
int f(void) { return NPY_DOUBLE; }]])],
          [AC_MSG_RESULT([$NUMPY_CFLAGS])],
          [AC_MSG_RESULT([no]); aniso_py_missing="$aniso_py_missing python3-numpy"])],
        [AC_MSG_RESULT([no]); aniso_py_missing="$aniso_py_missing python3-numpy"])
      CPPFLAGS=$save_CPPFLAGS],
     [aniso_py_missing="python3-dev python3-numpy"])
   AS_IF([test "x$aniso_py_missing" = x],
     [python_state="yes ($PYTHON $PYTHON_VERSION, into $pyexecdir)"],
     [AS_IF([test "x$with_python" = xyes],
        [AC_MSG_ERROR([--with-python: install$aniso_py_missing])])
      python_state="no (for $PYTHON install$aniso_py_missing, or give PYTHON=)"])])
AC_SUBST([PYTHON_CFLAGS])
AC_SUBST([NUMPY_CFLAGS])
AM_CONDITIONAL([HAVE_PYTHON], [test "x${python_state%% *}" = xyes])
dnl The test suite says which packages a skipped Python test needs.
AS_IF([test "x$with_python" = xno], [python_missing_note="configured --without-python"],
      [python_missing_note="${PYTHON:-python3} lacks:${aniso_py_missing:- Python 3}"])
AC_SUBST([python_missing_note])
dnl --- end of the Python module ---------------------------------------------------

dnl --- aniso.pc: what a static link needs beyond Requires ------------------
dnl (BLAS and OpenMP have no dependable .pc files.)
PC_LIBS_PRIVATE="$BLAS_LIBS $MPI_LIBS $OPENMP_CFLAGS $DL_LIBS $PC_LIBS_PRIVATE_MPFR -lm"
AC_SUBST([PC_LIBS_PRIVATE])

dnl --- fuzzing (clang's libFuzzer) ---------------------------------------------
AC_ARG_ENABLE([fuzzing],
  [AS_HELP_STRING([--enable-fuzzing],
    [build the libFuzzer harnesses in tests/fuzz (needs clang: CC=clang)])])
FUZZ_CFLAGS=""
AS_IF([test "x$enable_fuzzing" = xyes],
  [save_CFLAGS=$CFLAGS
   CFLAGS="$CFLAGS -fsanitize=fuzzer"
   AC_MSG_CHECKING([whether $CC links libFuzzer harnesses])
   AC_LINK_IFELSE([AC_LANG_SOURCE([[
#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void) d; (void) n; return 0; }
]])], [AC_MSG_RESULT([yes])],
     [AC_MSG_RESULT([no])
      AC_MSG_ERROR([--enable-fuzzing needs clang with libFuzzer (e.g. CC=clang, libclang-rt-dev)])])
   CFLAGS=$save_CFLAGS
   FUZZ_CFLAGS="-fsanitize=fuzzer"])
AM_CONDITIONAL([ENABLE_FUZZING], [test "x$enable_fuzzing" = xyes])
AC_SUBST([FUZZ_CFLAGS])

AC_ARG_ENABLE([werror],
  [AS_HELP_STRING([--enable-werror], [treat compiler warnings as errors])])
WARN_CFLAGS="-Wall -Wextra"
AS_IF([test "x$enable_werror" = xyes], [WARN_CFLAGS="$WARN_CFLAGS -Werror"])
AC_SUBST([WARN_CFLAGS])

AC_CONFIG_FILES([
  Makefile
  src/Makefile
  tests/Makefile
  proofs/Makefile
  doc/Makefile
  bench/Makefile
  python/Makefile
  aniso.pc
])
AC_OUTPUT

AS_IF([test "x$OPENMP_CFLAGS" = x], [omp_state=no], [omp_state="yes ($OPENMP_CFLAGS)"])
cat <<SUMMARY

aniso $PACKAGE_VERSION configured
  C compiler .......... $CC $CFLAGS
  OpenMP .............. $omp_state
  MPI ................. $mpi_state
  Python module ....... $python_state
  GSL ................. yes
  MPFR ................ yes
  FFTW ................ yes
  BLAS ................ $blas_name
  jansson, libpng ..... yes
  Check (make check) .. $have_check
  fuzzers (make fuzz) . ${enable_fuzzing:-no}
  gnuplot (reports) ... ${GNUPLOT:-no}
  chromium (tests) .... ${CHROMIUM:-no}
  install prefix ...... $prefix
SUMMARY
