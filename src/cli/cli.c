/* cli/cli.c: shared command-line helpers (see cli.h). */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../core/error.h"
#include "cli.h"

int
aniso_cli_error(const char *cmd, int status)
{
    const char *msg = aniso_error_message();
    fprintf(stderr, "aniso %s: %s\n", cmd, msg[0] ? msg : aniso_strerror(status));
    switch (status) {
    case ANISO_SUCCESS: return ANISO_EXIT_OK;
    case ANISO_EFAILED: return ANISO_EXIT_FAIL;
    case ANISO_EINVAL: case ANISO_EFORMAT: case ANISO_EDOM: case ANISO_ENOTSUP:
        return ANISO_EXIT_DATA;
    default: return ANISO_EXIT_RUNTIME;
    }
}

int
aniso_cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "aniso %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, " (try 'aniso %s --help')\n", cmd);
    return ANISO_EXIT_USAGE;
}

int
aniso_cli_parse_u64(const char *cmd, const char *opt, const char *s, uint64_t *out)
{
    char *end;
    unsigned long long v;
    if (!s || !*s || *s == '-')
        return aniso_cli_usage_error(cmd, "%s needs a non-negative integer, not '%s'", opt,
                                     s ? s : "");
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno || *end)
        return aniso_cli_usage_error(cmd, "%s needs a non-negative integer, not '%s'", opt, s);
    *out = v;
    return 0;
}

int
aniso_cli_parse_size(const char *cmd, const char *opt, const char *s, size_t *out)
{
    uint64_t v = 0;
    int st = aniso_cli_parse_u64(cmd, opt, s, &v);
    if (st)
        return st;
    if (v > (uint64_t) SIZE_MAX / 2)
        return aniso_cli_usage_error(cmd, "%s value '%s' is too large", opt, s);
    *out = (size_t) v;
    return 0;
}

int
aniso_cli_parse_double(const char *cmd, const char *opt, const char *s, double *out)
{
    char *end;
    double v;
    if (!s || !*s)
        return aniso_cli_usage_error(cmd, "%s needs a number", opt);
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end || !isfinite(v))
        return aniso_cli_usage_error(cmd, "%s needs a finite number, not '%s'", opt, s);
    *out = v;
    return 0;
}

int
aniso_cli_parse_range(const char *cmd, const char *opt, const char *s, size_t *lo, size_t *hi)
{
    char buf[128];
    char *colon;
    int st;
    if (!s || strlen(s) >= sizeof buf || !(colon = strchr(s, ':')))
        return aniso_cli_usage_error(cmd, "%s needs LO:HI, not '%s'", opt, s ? s : "");
    strcpy(buf, s);
    colon = buf + (colon - s);
    *colon = '\0';
    if ((st = aniso_cli_parse_size(cmd, opt, buf, lo)))
        return st;
    if ((st = aniso_cli_parse_size(cmd, opt, colon + 1, hi)))
        return st;
    if (*lo < 1 || *lo > *hi)
        return aniso_cli_usage_error(cmd, "%s needs 1 <= LO <= HI, not '%s'", opt, s);
    return 0;
}

static int
parse_list(const char *cmd, const char *opt, const char *s, size_t max, size_t *count,
           int (*one)(const char *, const char *, const char *, void *, size_t), void *out)
{
    char buf[4096];
    char *tok, *save = NULL;
    size_t n = 0;
    int st;
    if (!s || !*s || strlen(s) >= sizeof buf)
        return aniso_cli_usage_error(cmd, "%s needs a comma-separated list", opt);
    strcpy(buf, s);
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n == max)
            return aniso_cli_usage_error(cmd, "%s takes at most %zu values", opt, max);
        if ((st = one(cmd, opt, tok, out, n)))
            return st;
        n++;
    }
    if (n == 0)
        return aniso_cli_usage_error(cmd, "%s needs at least one value", opt);
    *count = n;
    return 0;
}

static int
one_double(const char *cmd, const char *opt, const char *tok, void *out, size_t i)
{
    return aniso_cli_parse_double(cmd, opt, tok, (double *) out + i);
}

static int
one_size(const char *cmd, const char *opt, const char *tok, void *out, size_t i)
{
    return aniso_cli_parse_size(cmd, opt, tok, (size_t *) out + i);
}

int
aniso_cli_parse_doubles(const char *cmd, const char *opt, const char *s, double *out,
                        size_t max, size_t *count)
{
    return parse_list(cmd, opt, s, max, count, one_double, out);
}

int
aniso_cli_parse_sizes(const char *cmd, const char *opt, const char *s, size_t *out,
                      size_t max, size_t *count)
{
    return parse_list(cmd, opt, s, max, count, one_size, out);
}

static char command_line[4096];

/* Append one argument to command_line, quoted for a POSIX shell.  A control
 * character (a newline could inject a data row after "# command:") is
 * written as an escape inside $'...', so the record stays one line. */
static size_t
append_arg(size_t len, const char *a, int first)
{
    const size_t cap = sizeof command_line;
    const unsigned char *p;
    int ctrl = 0, quote = strpbrk(a, " \t'\"$\\;|&*?") != NULL || !*a;
    char esc[8];

    for (p = (const unsigned char *) a; *p; p++)
        if (*p < 0x20 || *p == 0x7f || *p == '\'')
            ctrl = 1;
    if (!first && len + 1 < cap)
        command_line[len++] = ' ';
    if (!ctrl) {
        int w = snprintf(command_line + len, cap - len, "%s%s%s", quote ? "'" : "", a,
                         quote ? "'" : "");
        return w < 0 ? len : len + (size_t) w < cap ? len + (size_t) w : cap - 1;
    }
    if (len + 2 < cap) {
        command_line[len++] = '$';
        command_line[len++] = '\'';
    }
    for (p = (const unsigned char *) a; *p && len + 6 < cap; p++) {
        if (*p == '\n') strcpy(esc, "\\n");
        else if (*p == '\t') strcpy(esc, "\\t");
        else if (*p == '\r') strcpy(esc, "\\r");
        else if (*p < 0x20 || *p == 0x7f) snprintf(esc, sizeof esc, "\\x%02x", *p);
        else if (*p == '\'' || *p == '\\') { esc[0] = '\\'; esc[1] = (char) *p; esc[2] = 0; }
        else { esc[0] = (char) *p; esc[1] = 0; }
        memcpy(command_line + len, esc, strlen(esc));
        len += strlen(esc);
    }
    if (len + 1 < cap)
        command_line[len++] = '\'';
    command_line[len] = '\0';
    return len;
}

void
aniso_cli_set_command_line(int argc, char **argv)
{
    int i;
    size_t len = 0;
    command_line[0] = '\0';
    for (i = 0; i < argc && len + 8 < sizeof command_line; i++)
        len = append_arg(len, argv[i], i == 0);
}

const char *
aniso_cli_command_line(void)
{
    return command_line;
}

int
aniso_cli_stderr_is_tty(void)
{
    return isatty(STDERR_FILENO);
}

json_t *
aniso_cli_json_number(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

json_t *
aniso_cli_json_pair(const double v[2])
{
    json_t *a = json_array();
    json_array_append_new(a, aniso_cli_json_number(v[0]));
    json_array_append_new(a, aniso_cli_json_number(v[1]));
    return a;
}
