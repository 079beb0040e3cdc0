/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* image.h: PNG pictures of spectra (libpng).
 *
 * The window [-K, K]^2 is drawn with u to the right and v upwards, each
 * lattice point an f x f block (f chosen so the picture is about 512 pixels
 * wide), log10 P mapped through a perceptually ordered colour map
 * (viridis-like) between the smallest positive and the largest value off DC
 * (at most 8 decades apart), with a legend bar of the scale whose decades
 * (or, within one decade, its ends) are labelled in a small built-in bitmap
 * font.  The picture is framed, with ticks and labels at u, v = -K, -K/2,
 * 0, K/2, K on the bottom and left axes and the letters u and v.  DC, which
 * holds N and is left out of the scale, is marked by a red ring.  The file is written through aniso_outfile (temporary file, then
 * rename).
 */
#ifndef ANISO_IMAGE_H
#define ANISO_IMAGE_H

#include "spectrum.h"

#ifdef __cplusplus
extern "C" {
#endif

int aniso_image_write_spectrum(const aniso_spectrum *s, const char *path);

#ifdef __cplusplus
}
#endif

#endif
