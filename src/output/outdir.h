/* Output directories and files that never appear half-written.
 * A run writes into a staging directory DIR.tmp-PID beside DIR; on success the staging
 * directory is renamed to DIR (an existing DIR is replaced only with force). Single files
 * are written to NAME.tmp and renamed. */
#ifndef CS_OUTDIR_H
#define CS_OUTDIR_H
#include <stddef.h>
#include <stdio.h>

typedef struct {
    char final_dir[1024];
    char stage_dir[1100];
    int force;
} cs_outdir;

/* Check DIR (error 2 if it exists without force) and create the staging directory. */
int cs_outdir_begin(cs_outdir *o, const char *dir, int force, char *err, size_t errsz);
/* Path of NAME inside the staging directory. */
void cs_outdir_path(const cs_outdir *o, const char *name, char *buf, size_t n);
/* Rename staging to final (replacing the old one when force). 0 ok, 1 error. */
int cs_outdir_commit(cs_outdir *o, char *err, size_t errsz);
/* Remove the staging directory (on input errors before anything useful was written). */
void cs_outdir_abort(cs_outdir *o);

/* Open PATH.tmp for writing; cs_file_commit closes and renames it to PATH. */
FILE *cs_file_open(const char *path, char *tmp, size_t tmpsz);
int cs_file_commit(FILE *f, const char *tmp, const char *path);
/* mkdir -p */
int cs_mkdirs(const char *path);
/* rm -rf */
int cs_rmtree(const char *path);
int cs_path_exists(const char *path);
#endif
