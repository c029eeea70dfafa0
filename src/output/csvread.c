#include "csvread.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *read_line(FILE *f)
{
    size_t cap = 256, n = 0;
    char *b = malloc(cap);
    if (!b) return NULL;
    int ch;
    while ((ch = fgetc(f)) != EOF && ch != '\n') {
        if (n + 1 >= cap) {
            cap *= 2;
            char *nb = realloc(b, cap);
            if (!nb) {
                free(b);
                return NULL;
            }
            b = nb;
        }
        b[n++] = (char)ch;
    }
    if (ch == EOF && n == 0) {
        free(b);
        return NULL;
    }
    if (n && b[n - 1] == '\r') n--;
    b[n] = 0;
    return b;
}

int cs_csv_read(const char *path, cs_csv *c, char *err, size_t errsz)
{
    memset(c, 0, sizeof *c);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errsz, "%s: cannot open", path);
        return -1;
    }
    char *h = read_line(f);
    if (!h) {
        snprintf(err, errsz, "%s:1: empty file", path);
        fclose(f);
        return -1;
    }
    c->ncols = 1;
    for (char *p = h; *p; p++) c->ncols += *p == ',';
    c->names = calloc((size_t)c->ncols, sizeof *c->names);
    int k = 0;
    for (char *tok = strtok(h, ","); tok && k < c->ncols; tok = strtok(NULL, ",")) c->names[k++] = strdup(tok);
    c->ncols = k;
    free(h);
    size_t cap = 1024;
    c->data = malloc(cap * (size_t)c->ncols * sizeof(double));
    char *line;
    while ((line = read_line(f))) {
        if (!line[0] || line[0] == '#') {
            free(line);
            continue;
        }
        if (c->nrows == cap) {
            cap *= 2;
            c->data = realloc(c->data, cap * (size_t)c->ncols * sizeof(double));
        }
        double *row = c->data + c->nrows * (size_t)c->ncols;
        char *p = line;
        for (int j = 0; j < c->ncols; j++) {
            char *end;
            double v = strtod(p, &end);
            row[j] = (end == p) ? NAN : v;
            char *comma = strchr(p, ',');
            if (!comma) {
                for (int q = j + 1; q < c->ncols; q++) row[q] = NAN;
                break;
            }
            p = comma + 1;
        }
        c->nrows++;
        free(line);
    }
    fclose(f);
    return 0;
}

int cs_csv_col(const cs_csv *c, const char *name)
{
    for (int j = 0; j < c->ncols; j++)
        if (strcmp(c->names[j], name) == 0) return j;
    return -1;
}

double *cs_csv_column(const cs_csv *c, const char *name)
{
    int j = cs_csv_col(c, name);
    if (j < 0) return NULL;
    double *v = malloc((c->nrows + 1) * sizeof *v);
    for (size_t i = 0; i < c->nrows; i++) v[i] = c->data[i * (size_t)c->ncols + j];
    return v;
}

void cs_csv_free(cs_csv *c)
{
    for (int j = 0; j < c->ncols; j++) free(c->names[j]);
    free(c->names);
    free(c->data);
    memset(c, 0, sizeof *c);
}
