/* Strict input shared by every reader: see strict.h. */
#include "strict.h"

#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* Copy at most `max` characters of s for a message, with "..." when cut. */
static void quote(char *buf, size_t bn, const char *s, size_t n, size_t max)
{
    if (n > max)
        snprintf(buf, bn, "%.*s...", (int)max, s);
    else
        snprintf(buf, bn, "%.*s", (int)n, s);
}

/* ---- files ---------------------------------------------------------------------------- */
static const char *file_kind(mode_t mode)
{
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

int cs_text_read_file(const char *path, const char *what, size_t max, char **out, size_t *outlen,
                      char *err, size_t errsz)
{
    *out = NULL;
    *outlen = 0;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, errsz, "%s: cannot open %s: %s", path, what, strerror(errno));
        return 2;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        snprintf(err, errsz, "%s: cannot read %s: %s", path, what, strerror(errno));
        close(fd);
        return 2;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errsz, "%s: is %s, not a %s (allowed: a regular text file)", path,
                 file_kind(st.st_mode), what);
        close(fd);
        return 2;
    }
    if ((unsigned long long)st.st_size > (unsigned long long)max) {
        snprintf(err, errsz, "%s: %s too large (%lld bytes; allowed: up to %zu bytes)", path,
                 what, (long long)st.st_size, max);
        close(fd);
        return 2;
    }
    size_t cap = (size_t)st.st_size + 1, len = 0;
    char *buf = malloc(cap);
    if (!buf) {
        snprintf(err, errsz, "%s: out of memory reading the %s", path, what);
        close(fd);
        return 2;
    }
    for (;;) {
        if (len + 1 >= cap) { /* the file grew while we read it */
            if (cap > max) {
                snprintf(err, errsz, "%s: %s too large (allowed: up to %zu bytes)", path, what,
                         max);
                free(buf);
                close(fd);
                return 2;
            }
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                snprintf(err, errsz, "%s: out of memory reading the %s", path, what);
                free(buf);
                close(fd);
                return 2;
            }
            buf = nb;
            cap *= 2;
        }
        ssize_t r = read(fd, buf + len, cap - 1 - len);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            snprintf(err, errsz, "%s: read error: %s", path, strerror(errno));
            free(buf);
            close(fd);
            return 2;
        }
        if (r == 0) break;
        len += (size_t)r;
    }
    close(fd);
    buf[len] = 0;
    *out = buf;
    *outlen = len;
    return 0;
}

/* ---- lines ---------------------------------------------------------------------------- */
void cs_text_lines_init(cs_text_lines *it, const char *text, size_t len)
{
    it->text = text;
    it->len = len;
    it->pos = len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3) ? 3 : 0; /* UTF-8 byte-order mark */
    it->line = 0;
}

int cs_text_next_line(cs_text_lines *it, const char **s, size_t *n)
{
    if (it->pos >= it->len) return 0;
    it->line++;
    const char *nl = memchr(it->text + it->pos, '\n', it->len - it->pos);
    size_t end = nl ? (size_t)(nl - it->text) : it->len;
    *s = it->text + it->pos;
    *n = end - it->pos;
    it->pos = nl ? end + 1 : it->len;
    if (*n && (*s)[*n - 1] == '\r') (*n)--; /* CRLF */
    return 1;
}

long cs_text_control_at(const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if ((c < 0x20 && c != '\t') || c == 0x7f) return (long)i;
    }
    return -1;
}

int cs_text_check_control(const char *name, int line, const char *s, size_t n,
                          const char *what, char *err, size_t errsz)
{
    long bad = cs_text_control_at(s, n);
    if (bad < 0) return 0;
    unsigned char c = (unsigned char)s[bad];
    if (c == 0)
        snprintf(err, errsz, "%s:%d: NUL byte at column %ld (allowed: text; a %s has no NUL bytes)",
                 name, line, bad + 1, what);
    else
        snprintf(err, errsz,
                 "%s:%d: control character 0x%02x at column %ld (allowed: printable text and "
                 "tabs)",
                 name, line, c, bad + 1);
    return 2;
}

/* ---- numbers -------------------------------------------------------------------------- */
int cs_parse_real(const char *s, size_t n, double *out, char *why, size_t wn)
{
    char buf[400];
    size_t i = 0, mant = 0;
    int nonzero = 0;
    if (n == 0) {
        snprintf(why, wn, "empty value");
        return 1;
    }
    if (i < n && (s[i] == '+' || s[i] == '-')) i++;
    while (i < n && s[i] >= '0' && s[i] <= '9') nonzero |= s[i++] != '0', mant++;
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && s[i] >= '0' && s[i] <= '9') nonzero |= s[i++] != '0', mant++;
    }
    if (mant == 0) {
        size_t k = (s[0] == '+' || s[0] == '-') ? 1 : 0;
        const char *w = s + k;
        size_t wl = n - k;
        if ((wl == 3 && (!strncasecmp(w, "nan", 3) || !strncasecmp(w, "inf", 3))) ||
            (wl == 8 && !strncasecmp(w, "infinity", 8)))
            snprintf(why, wn, "not a finite number");
        else
            snprintf(why, wn, "not a number");
        return 1;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1, ed = 0;
        if (j < n && (s[j] == '+' || s[j] == '-')) j++;
        while (j < n && s[j] >= '0' && s[j] <= '9') j++, ed++;
        if (ed) i = j;
    }
    if (i < n) {
        char q[64];
        quote(q, sizeof q, s + i, n - i, 40);
        if ((s[i] == 'x' || s[i] == 'X') && i > 0 && s[i - 1] == '0')
            snprintf(why, wn, "not a decimal number (hexadecimal '%s' is not allowed)", q);
        else
            snprintf(why, wn, "trailing characters '%s' after the number", q);
        return 1;
    }
    if (n >= sizeof buf) {
        snprintf(why, wn, "number too long (%zu characters)", n);
        return 1;
    }
    memcpy(buf, s, n);
    buf[n] = 0;
    errno = 0;
    char *end;
    double v = strtod(buf, &end);
    if (end != buf + n) {
        snprintf(why, wn, "not a number");
        return 1;
    }
    if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1)) {
        snprintf(why, wn, "overflows (magnitude above %g)", DBL_MAX);
        return 1;
    }
    if ((nonzero && v == 0) || (v != 0 && fabs(v) < DBL_MIN) || (errno == ERANGE && v != 0)) {
        snprintf(why, wn, "underflows (nonzero magnitude below %g)", DBL_MIN);
        return 1;
    }
    *out = v == 0 ? 0.0 : v; /* no -0 */
    return 0;
}

int cs_parse_int(const char *s, size_t n, long long *out, char *why, size_t wn)
{
    size_t i = 0;
    if (n == 0) {
        snprintf(why, wn, "empty value");
        return 1;
    }
    if (s[0] == '+' || s[0] == '-') i++;
    size_t d0 = i;
    while (i < n && s[i] >= '0' && s[i] <= '9') i++;
    if (i == d0 || i < n) {
        double v;
        char w2[200];
        if (cs_parse_real(s, n, &v, w2, sizeof w2) == 0)
            snprintf(why, wn, "not an integer");
        else
            snprintf(why, wn, "%s", w2);
        return 1;
    }
    if (i - d0 > 15) {
        snprintf(why, wn, "out of range");
        return 1;
    }
    char buf[24];
    memcpy(buf, s, n);
    buf[n] = 0;
    *out = strtoll(buf, NULL, 10);
    return 0;
}

int cs_parse_int_range(const char *s, long long lo, long long hi, long long *v, char *why,
                       size_t wn)
{
    long long x;
    if (cs_parse_int(s, strlen(s), &x, why, wn)) return 1;
    if (x < lo || x > hi) {
        snprintf(why, wn, "out of range");
        return 1;
    }
    *v = x;
    return 0;
}

int cs_parse_real_str(const char *s, double *v, char *why, size_t wn)
{
    return cs_parse_real(s, strlen(s), v, why, wn);
}

/* ---- options -------------------------------------------------------------------------- */
int cs_opt_next(cs_opt_iter *it, int argc, char **argv, const cs_opt_spec *specs,
                const cs_opt_spec **spec, const char **value, char *err, size_t errsz)
{
    *spec = NULL;
    *value = NULL;
    if (it->i >= argc) return CS_OPT_END;
    const char *a = argv[it->i++];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) return CS_OPT_HELP;
    if (a[0] != '-' || !a[1] || (a[1] >= '0' && a[1] <= '9') ||
        (a[1] == '.' && a[2] >= '0' && a[2] <= '9')) {
        *value = a;
        return CS_OPT_WORD;
    }
    const char *nm = a[1] == '-' ? a + 2 : NULL;
    const char *eq = nm ? strchr(nm, '=') : NULL;
    size_t nl = nm ? (eq ? (size_t)(eq - nm) : strlen(nm)) : 0;
    const cs_opt_spec *s = NULL;
    for (int k = 0; nm && nl && specs[k].name; k++)
        if (strlen(specs[k].name) == nl && !strncmp(specs[k].name, nm, nl)) s = &specs[k];
    char q[80];
    quote(q, sizeof q, a, strlen(a), 60);
    if (!s) {
        snprintf(err, errsz, "unknown option '%s'", q);
        return CS_OPT_ERROR;
    }
    *spec = s;
    if (!s->takes_value) {
        if (eq) {
            snprintf(err, errsz, "option --%s takes no value (got '%s')", s->name, q);
            return CS_OPT_ERROR;
        }
        return CS_OPT_OPTION;
    }
    if (eq) {
        *value = eq + 1;
        return CS_OPT_OPTION;
    }
    if (it->i >= argc) {
        snprintf(err, errsz, "option --%s needs a value", s->name);
        return CS_OPT_ERROR;
    }
    const char *v = argv[it->i];
    if (v[0] == '-' && v[1] == '-' && v[2]) {
        quote(q, sizeof q, v, strlen(v), 60);
        snprintf(err, errsz,
                 "option --%s needs a value (got the option '%s'; write --%s=VALUE for a value "
                 "that starts with --)",
                 s->name, q, s->name);
        return CS_OPT_ERROR;
    }
    it->i++;
    *value = v;
    return CS_OPT_OPTION;
}
