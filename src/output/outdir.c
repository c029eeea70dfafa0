#define _XOPEN_SOURCE 700
#include "outdir.h"

#include <errno.h>
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int cs_path_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

int cs_mkdirs(const char *path)
{
    char buf[1100];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = 0;
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    return 0;
}

static int rm_cb(const char *p, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(p);
}

int cs_rmtree(const char *path)
{
    if (!cs_path_exists(path)) return 0;
    return nftw(path, rm_cb, 16, FTW_DEPTH | FTW_PHYS);
}

int cs_outdir_begin(cs_outdir *o, const char *dir, int force, char *err, size_t errsz)
{
    memset(o, 0, sizeof *o);
    size_t len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/') len--;
    if (len == 0 || len >= sizeof o->final_dir) {
        snprintf(err, errsz, "--out '%s': bad output directory name", dir);
        return 2;
    }
    memcpy(o->final_dir, dir, len);
    o->final_dir[len] = 0;
    o->force = force;
    if (cs_path_exists(o->final_dir) && !force) {
        snprintf(err, errsz, "%s: output directory exists (use --force to replace it)",
                 o->final_dir);
        return 2;
    }
    snprintf(o->stage_dir, sizeof o->stage_dir, "%s.tmp-%ld", o->final_dir, (long)getpid());
    cs_rmtree(o->stage_dir);
    if (cs_mkdirs(o->stage_dir) != 0) {
        snprintf(err, errsz, "%s: cannot create output directory: %s", o->stage_dir,
                 strerror(errno));
        return 2;
    }
    return 0;
}

void cs_outdir_path(const cs_outdir *o, const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", o->stage_dir, name);
}

int cs_outdir_commit(cs_outdir *o, char *err, size_t errsz)
{
    char old[1200];
    snprintf(old, sizeof old, "%s.old-%ld", o->final_dir, (long)getpid());
    int had = cs_path_exists(o->final_dir);
    if (had) {
        if (!o->force) {
            snprintf(err, errsz, "%s: output directory appeared during the run", o->final_dir);
            return 1;
        }
        if (rename(o->final_dir, old) != 0) {
            snprintf(err, errsz, "%s: cannot move old output aside: %s", o->final_dir,
                     strerror(errno));
            return 1;
        }
    }
    if (rename(o->stage_dir, o->final_dir) != 0) {
        snprintf(err, errsz, "%s: cannot rename %s: %s", o->final_dir, o->stage_dir,
                 strerror(errno));
        if (had) rename(old, o->final_dir);
        return 1;
    }
    if (had) cs_rmtree(old);
    return 0;
}

void cs_outdir_abort(cs_outdir *o)
{
    if (o->stage_dir[0]) cs_rmtree(o->stage_dir);
}

FILE *cs_file_open(const char *path, char *tmp, size_t tmpsz)
{
    snprintf(tmp, tmpsz, "%s.tmp", path);
    return fopen(tmp, "w");
}

int cs_file_commit(FILE *f, const char *tmp, const char *path)
{
    int bad = ferror(f);
    if (fclose(f) != 0) bad = 1;
    if (bad) {
        remove(tmp);
        return -1;
    }
    return rename(tmp, path);
}
