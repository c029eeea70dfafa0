/* A small reader for the CSV files chutesim writes (header row, numeric columns;
 * non-numeric cells read as NaN). */
#ifndef CS_CSVREAD_H
#define CS_CSVREAD_H
#include <stddef.h>

typedef struct {
    int ncols;
    size_t nrows;
    char **names;   /* ncols column names */
    double *data;   /* nrows * ncols, row-major */
} cs_csv;

/* 0 ok; -1 cannot open or malformed (message in err). */
int cs_csv_read(const char *path, cs_csv *out, char *err, size_t errsz);
/* Column index by name, -1 if absent. */
int cs_csv_col(const cs_csv *c, const char *name);
/* Copy column `name` into a new array (caller frees); NULL if absent. */
double *cs_csv_column(const cs_csv *c, const char *name);
void cs_csv_free(cs_csv *c);
#endif
