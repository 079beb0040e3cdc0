/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* regress_main.c: replay inputs through a fuzz harness (for make check).
 *
 * Linked with one harness, it feeds every file of the folders given on the
 * command line (default: the harness's crashes/ and seeds/ folders) to
 * LLVMFuzzerTestOneInput.  An input that once crashed aniso must now run
 * cleanly: a crash here fails the test; the sanitizer build catches
 * leaks and undefined behaviour. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int
run_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    unsigned char *buf = NULL;
    size_t len = 0, cap = 0, got;

    if (!fp) {
        fprintf(stderr, "%s: cannot open\n", path);
        return 1;
    }
    do {
        if (cap - len < 4096) {
            unsigned char *nb = realloc(buf, cap = cap ? 2 * cap : 65536);
            if (!nb) {
                free(buf);
                fclose(fp);
                return 1;
            }
            buf = nb;
        }
        got = fread(buf + len, 1, cap - len, fp);
        len += got;
    } while (got > 0);
    fclose(fp);
    LLVMFuzzerTestOneInput(buf, len);
    free(buf);
    return 0;
}

static int
run_dir(const char *dir, size_t *count)
{
    DIR *d = opendir(dir);
    struct dirent *de;
    int bad = 0;

    if (!d) {
        fprintf(stderr, "%s: cannot open the folder\n", dir);
        return 1;
    }
    while ((de = readdir(d))) {
        char path[4096];
        if (de->d_name[0] == '.')
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
        printf("  %s\n", path);
        fflush(stdout);
        bad |= run_file(path);
        (*count)++;
    }
    closedir(d);
    return bad;
}

int
main(int argc, char **argv)
{
    size_t count = 0;
    int bad = 0, i;

    if (argc > 1) {
        for (i = 1; i < argc; i++)
            bad |= run_dir(argv[i], &count);
    } else {
        bad |= run_dir(FUZZ_SRCDIR "/crashes/" FUZZ_NAME, &count);
        bad |= run_dir(FUZZ_SRCDIR "/seeds/" FUZZ_NAME, &count);
    }
    printf("%s: %zu inputs replayed\n%d passed, %d failed\n", FUZZ_NAME, count,
           bad ? 0 : 1, bad ? 1 : 0);
    return bad;
}
