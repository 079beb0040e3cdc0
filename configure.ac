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

AC_PROG_CC
AC_PROG_CC_C99
AC_C_INLINE
AC_OPENMP
AC_SUBST([OPENMP_CFLAGS])

PKG_PROG_PKG_CONFIG

dnl --- required libraries ---------------------------------------------------
PKG_CHECK_MODULES([GSL], [gsl >= 2.5])
PKG_CHECK_MODULES([CHECK], [check >= 0.11])
have_check=yes

dnl MPFR ships mpfr.pc since 4.1; older systems only have the header.
PKG_CHECK_MODULES([MPFR], [mpfr >= 4.0], [],
  [AC_CHECK_HEADER([mpfr.h], [], [AC_MSG_ERROR([MPFR not found: install libmpfr-dev])])
   AC_CHECK_LIB([mpfr], [mpfr_init2], [MPFR_LIBS="-lmpfr -lgmp"],
                [AC_MSG_ERROR([MPFR not found: install libmpfr-dev])], [-lgmp])])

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
  aniso.pc
])
AC_OUTPUT

AS_IF([test "x$OPENMP_CFLAGS" = x], [omp_state=no], [omp_state="yes ($OPENMP_CFLAGS)"])
cat <<SUMMARY

aniso $PACKAGE_VERSION configured
  C compiler .......... $CC $CFLAGS
  OpenMP .............. $omp_state
  GSL ................. yes
  MPFR ................ yes
  FFTW ................ yes
  BLAS ................ $blas_name
  jansson, libpng ..... yes
  Check (make check) .. $have_check
  gnuplot (reports) ... ${GNUPLOT:-no}
  chromium (tests) .... ${CHROMIUM:-no}
  install prefix ...... $prefix
SUMMARY
