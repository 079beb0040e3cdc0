/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* png_colours.c: print "WIDTH HEIGHT COLOURS" of a PNG (distinct RGB
 * colours, counted up to 65536), for the report's screenshot test: a
 * blank page has one or two colours, a page with figures thousands. */
#include <config.h>

#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int
main(int argc, char **argv)
{
    png_image im;
    png_bytep buf;
    unsigned char *seen;
    size_t i, n, colours = 0;
    if (argc != 2) {
        fprintf(stderr, "usage: png_colours FILE.png\n");
        return 2;
    }
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, argv[1])) {
        fprintf(stderr, "png_colours: %s: %s\n", argv[1], im.message);
        return 1;
    }
    im.format = PNG_FORMAT_RGB;
    buf = malloc(PNG_IMAGE_SIZE(im));
    seen = calloc((size_t) 1 << 21, 1);   /* one bit per 24-bit colour */
    if (!buf || !seen || !png_image_finish_read(&im, NULL, buf, 0, NULL)) {
        fprintf(stderr, "png_colours: %s: cannot read\n", argv[1]);
        return 1;
    }
    n = (size_t) im.width * im.height;
    for (i = 0; i < n; i++) {
        unsigned long c = ((unsigned long) buf[3 * i] << 16) | ((unsigned long) buf[3 * i + 1] << 8)
                          | buf[3 * i + 2];
        if (!(seen[c >> 3] & (1u << (c & 7)))) {
            seen[c >> 3] |= (unsigned char) (1u << (c & 7));
            colours++;
        }
    }
    printf("%u %u %zu\n", im.width, im.height, colours);
    free(buf);
    free(seen);
    return 0;
}
