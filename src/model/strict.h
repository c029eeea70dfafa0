/* Strict input shared by every reader of the project (issue 24): the model file, the
 * scenario matrix, the [dispersion] specs and the command line. One file reader (regular
 * files only, whole lines of any length, a bounded size), one line splitter (UTF-8 BOM
 * skipped, CRLF accepted, NUL and control bytes refused with FILE:LINE), one number parser
 * (the model reader's decimal rules: no hexadecimal, no spaces, no NaN or infinity, no
 * overflow or underflow) and one option scanner (--opt value and --opt=value alike, flags
 * take no value, a missing value is named, no argument limit). */
#ifndef CS_STRICT_H
#define CS_STRICT_H
#include <stddef.h>

#define CS_TEXT_MAX_BYTES (16u << 20) /* largest text input file, bytes */

/* Reads the whole file PATH into *buf (malloc'd, NUL-terminated; the caller frees) and its
 * length into *len. Only a regular file is read (a FIFO, a device or a directory is
 * refused without blocking); at most max bytes. what names the input in messages ("model
 * file", "matrix file"). 0, or 2 with "PATH: ..." in err. */
int cs_text_read_file(const char *path, const char *what, size_t max, char **buf, size_t *len,
                      char *err, size_t errsz);

/* Iterator over the lines of a text in memory. */
typedef struct {
    const char *text;
    size_t len, pos;
    int line; /* 1-based number of the line last returned */
} cs_text_lines;

/* Starts at the beginning of text (a UTF-8 byte-order mark is skipped). */
void cs_text_lines_init(cs_text_lines *it, const char *text, size_t len);
/* The next whole line in *s, *n (without '\n' and a trailing '\r'): 1, or 0 at the end. */
int cs_text_next_line(cs_text_lines *it, const char **s, size_t *n);
/* 2 with "NAME:LINE: NUL byte at column C (...)" or a control character (tab allowed) in
 * err when [s, s+n) holds one; else 0. what names the input ("model file"). */
int cs_text_check_control(const char *name, int line, const char *s, size_t n,
                          const char *what, char *err, size_t errsz);
/* Index of the first control byte of [s, s+n) (tab allowed), or -1. */
long cs_text_control_at(const char *s, size_t n);

/* A decimal number [+-] digits [. digits] [(e|E) [+-] digits] spanning [s, s+n) exactly
 * (the model reader's rule). 0 with *v; 1 with the reason in why ("not a number",
 * "hexadecimal ... is not allowed", "trailing characters ...", "overflows", ...). */
int cs_parse_real(const char *s, size_t n, double *v, char *why, size_t wn);
/* An integer [+-] digits spanning [s, s+n) exactly (at most 15 digits). 0 or 1 with why. */
int cs_parse_int(const char *s, size_t n, long long *v, char *why, size_t wn);
/* cs_parse_int of a whole string within lo .. hi: 0, or 1 with the reason in why. */
int cs_parse_int_range(const char *s, long long lo, long long hi, long long *v, char *why,
                       size_t wn);
/* cs_parse_real of a whole string: 0, or 1 with the reason in why. */
int cs_parse_real_str(const char *s, double *v, char *why, size_t wn);

/* One option a command accepts: its name without "--" and whether it takes a value. */
typedef struct {
    const char *name;
    int takes_value;
} cs_opt_spec;

/* Scanner state over argv (start with {0}). */
typedef struct {
    int i;
} cs_opt_iter;

enum { CS_OPT_END = 0, CS_OPT_OPTION = 1, CS_OPT_WORD = 2, CS_OPT_HELP = 3, CS_OPT_ERROR = 4 };

/* The next argument: CS_OPT_OPTION with *spec and *value (NULL for a flag), CS_OPT_WORD with
 * *value (a positional word), CS_OPT_HELP for -h/--help, CS_OPT_END, or CS_OPT_ERROR with
 * the message in err (unknown option, a flag given a value, a missing value). specs ends
 * with a {NULL, 0} entry. A word starting with '-' and a digit is a positional word. */
int cs_opt_next(cs_opt_iter *it, int argc, char **argv, const cs_opt_spec *specs,
                const cs_opt_spec **spec, const char **value, char *err, size_t errsz);
#endif
