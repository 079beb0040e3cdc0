dnl SPDX-License-Identifier: GPL-3.0-or-later
dnl Copyright (C) 2026 the aniso authors; see COPYING.

dnl _ANISO_MPI_TRY(CFLAGS, LIBS, HOW): keep them if mpi.h compiles and
dnl MPI_Init_thread links.
AC_DEFUN([_ANISO_MPI_TRY], [
  AS_IF([test "x$aniso_mpi_found" = xno], [
    aniso_mpi_save_CFLAGS=$CFLAGS
    aniso_mpi_save_LIBS=$LIBS
    CFLAGS="$CFLAGS $1"
    LIBS="$2 $LIBS"
    AC_MSG_CHECKING([for MPI through $3])
    AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include <mpi.h>]],
        [[int provided; return MPI_Init_thread(0, 0, MPI_THREAD_FUNNELED, &provided);]])],
      [aniso_mpi_found=yes; aniso_mpi_how="$3"; MPI_CFLAGS="$1"; MPI_LIBS="$2"
       AC_MSG_RESULT([yes])],
      [AC_MSG_RESULT([no])])
    CFLAGS=$aniso_mpi_save_CFLAGS
    LIBS=$aniso_mpi_save_LIBS])])

dnl ANISO_CHECK_MPI([ACTION-IF-FOUND], [ACTION-IF-NOT-FOUND])
dnl
dnl Find the C flags and libraries of an MPI implementation without
dnl replacing $CC: aniso is built by the ordinary compiler and links the
dnl MPI library like any other.  Tried in order, first one that compiles
dnl and links MPI_Init_thread wins:
dnl   1. MPI_CFLAGS / MPI_LIBS given by the user (./configure MPI_LIBS=...),
dnl      and then only those;
dnl   2. pkg-config: ompi-c (Open MPI), then mpi-c, mpich, mpi;
dnl   3. the wrapper compiler's own report: mpicc --showme:compile and
dnl      --showme:link (Open MPI), or mpicc -show (MPICH), MPICC naming it.
dnl Sets and substitutes MPI_CFLAGS and MPI_LIBS, and aniso_mpi_how (how
dnl they were found, for the configure summary).
AC_DEFUN([ANISO_CHECK_MPI], [
AC_REQUIRE([PKG_PROG_PKG_CONFIG])
AC_ARG_VAR([MPI_CFLAGS], [C compiler flags for MPI, overriding pkg-config and mpicc])
AC_ARG_VAR([MPI_LIBS], [linker flags for MPI, overriding pkg-config and mpicc])
AC_ARG_VAR([MPICC], [the MPI wrapper compiler asked for flags when pkg-config has none])
aniso_mpi_found=no
aniso_mpi_how=""

dnl The user's flags are final: when they fail, nothing else is tried
dnl (aniso_mpi_found=given stops the searches below).
AS_IF([test "x${MPI_LIBS+set}" = xset],
  [_ANISO_MPI_TRY([$MPI_CFLAGS], [$MPI_LIBS], [MPI_CFLAGS and MPI_LIBS])
   AS_IF([test "x$aniso_mpi_found" = xno], [aniso_mpi_found=given])])
for aniso_mpi_pc in ompi-c mpi-c mpich mpi; do
  AS_IF([test "x$aniso_mpi_found" = xno && test -n "$PKG_CONFIG" \
         && $PKG_CONFIG --exists "$aniso_mpi_pc" 2>/dev/null],
    [aniso_mpi_pc_cflags=`$PKG_CONFIG --cflags "$aniso_mpi_pc"`
     aniso_mpi_pc_libs=`$PKG_CONFIG --libs "$aniso_mpi_pc"`
     _ANISO_MPI_TRY([$aniso_mpi_pc_cflags], [$aniso_mpi_pc_libs], [pkg-config $aniso_mpi_pc])])
done
AS_IF([test "x$aniso_mpi_found" = xno], [
  AC_PATH_PROGS([MPICC], [mpicc mpicc.openmpi mpicc.mpich], [])
  AS_IF([test -n "$MPICC"], [
    AS_IF([aniso_mpi_w_cflags=`$MPICC --showme:compile 2>/dev/null` \
           && aniso_mpi_w_libs=`$MPICC --showme:link 2>/dev/null`],
      [_ANISO_MPI_TRY([$aniso_mpi_w_cflags], [$aniso_mpi_w_libs], [$MPICC --showme])],
      [dnl MPICH: "-show" prints the whole command line; keep its -I/-D and -L/-l/-Wl parts.
       aniso_mpi_w_show=`$MPICC -show 2>/dev/null`
       aniso_mpi_w_cflags=""
       aniso_mpi_w_libs=""
       for aniso_mpi_w in $aniso_mpi_w_show; do
         AS_CASE([$aniso_mpi_w],
           [-I*|-D*], [aniso_mpi_w_cflags="$aniso_mpi_w_cflags $aniso_mpi_w"],
           [-L*|-l*|-Wl,*], [aniso_mpi_w_libs="$aniso_mpi_w_libs $aniso_mpi_w"])
       done
       AS_IF([test -n "$aniso_mpi_w_libs"],
         [_ANISO_MPI_TRY([$aniso_mpi_w_cflags], [$aniso_mpi_w_libs], [$MPICC -show])])])])])
AC_SUBST([MPI_CFLAGS])
AC_SUBST([MPI_LIBS])
AS_IF([test "x$aniso_mpi_found" = xyes], [$1], [$2])
])
