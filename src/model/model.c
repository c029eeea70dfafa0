/* Parameter table, INI loader (inih), --set overrides and validation. */
#include "model.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const cs_param_info k_params[] = {
#define PD(s, k, d, u, lo, hi, doc)                                                            \
    {#s, #k, u, doc, CS_PT_REAL, d, lo, hi, NULL, offsetof(cs_model, s##_##k)},
#define PI(s, k, d, u, lo, hi, doc)                                                            \
    {#s, #k, u, doc, CS_PT_INT, d, lo, hi, NULL, offsetof(cs_model, s##_##k)},
#define PE(s, k, d, w, doc) {#s, #k, "-", doc, CS_PT_ENUM, d, 0, 0, w, offsetof(cs_model, s##_##k)},
#define PT(s, k, d, u, lo, hi, doc)                                                            \
    {#s, #k, u, doc, CS_PT_TABLE, 0, lo, hi, d, offsetof(cs_model, s##_##k)},
#include "params.def"
#undef PD
#undef PI
#undef PE
#undef PT
};
#define N_PARAMS (sizeof k_params / sizeof k_params[0])

const cs_param_info *cs_params(size_t *count)
{
    if (count) *count = N_PARAMS;
    return k_params;
}

const cs_param_info *cs_param_find(const char *section, const char *key)
{
    for (size_t i = 0; i < N_PARAMS; i++)
        if (strcmp(k_params[i].section, section) == 0 && strcmp(k_params[i].key, key) == 0)
            return &k_params[i];
    return NULL;
}

static int enum_count(const char *words)
{
    int n = 1;
    for (const char *c = words; *c; c++) n += (*c == '|');
    return n;
}

const char *cs_enum_word(const cs_param_info *p, int index, char *buf, size_t n)
{
    const char *w = p->words;
    for (int i = 0; i < index && w; i++) {
        w = strchr(w, '|');
        if (w) w++;
    }
    if (!w || n == 0) {
        if (n) buf[0] = 0;
        return buf;
    }
    size_t len = strcspn(w, "|");
    if (len >= n) len = n - 1;
    memcpy(buf, w, len);
    buf[len] = 0;
    return buf;
}

static int enum_index(const cs_param_info *p, const char *word)
{
    char buf[64];
    int n = enum_count(p->words);
    for (int i = 0; i < n; i++)
        if (strcmp(cs_enum_word(p, i, buf, sizeof buf), word) == 0) return i;
    return -1;
}

/* Parse a real: full consumption, finite. 0 ok, 1 not numeric, 2 not finite. */
static int parse_real(const char *s, double *out)
{
    char *end;
    while (isspace((unsigned char)*s)) s++;
    if (!*s) return 1;
    errno = 0;
    double v = strtod(s, &end);
    while (isspace((unsigned char)*end)) end++;
    if (end == s || *end) return 1;
    if (!isfinite(v)) return 2;
    *out = v;
    return 0;
}

static int parse_table(const char *s, cs_table *t, char *why, size_t wn)
{
    char buf[1024];
    if (strlen(s) >= sizeof buf) {
        snprintf(why, wn, "table too long");
        return 1;
    }
    strcpy(buf, s);
    t->n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        double v;
        int r = parse_real(tok, &v);
        if (r) {
            snprintf(why, wn, "entry %d '%s' is %s", t->n + 1, tok,
                     r == 2 ? "not finite" : "not a number");
            return 1;
        }
        if (t->n >= CS_TABLE_MAX) {
            snprintf(why, wn, "more than %d entries", CS_TABLE_MAX);
            return 1;
        }
        t->v[t->n++] = v;
    }
    if (t->n == 0) {
        snprintf(why, wn, "empty table");
        return 1;
    }
    return 0;
}

void cs_param_allowed(const cs_param_info *p, char *buf, size_t n)
{
    switch (p->type) {
    case CS_PT_REAL: snprintf(buf, n, "%g .. %g %s", p->lo, p->hi, p->unit); break;
    case CS_PT_INT: snprintf(buf, n, "integer %g .. %g", p->lo, p->hi); break;
    case CS_PT_ENUM: snprintf(buf, n, "%s", p->words); break;
    case CS_PT_TABLE:
        snprintf(buf, n, "1..%d comma-separated values in %g .. %g %s", CS_TABLE_MAX, p->lo,
                 p->hi, p->unit);
        break;
    }
}

/* Parse and store a value; on failure write "what is wrong" into why. */
static int param_assign(cs_model *m, const cs_param_info *p, const char *value, char *why,
                        size_t wn)
{
    char *base = (char *)m + p->offset;
    double v = 0;
    int r;
    switch (p->type) {
    case CS_PT_REAL:
    case CS_PT_INT:
        r = parse_real(value, &v);
        if (r == 1) {
            snprintf(why, wn, "not a number");
            return 1;
        }
        if (r == 2) {
            snprintf(why, wn, "not a finite number");
            return 1;
        }
        if (p->type == CS_PT_INT && v != floor(v)) {
            snprintf(why, wn, "not an integer");
            return 1;
        }
        if (v < p->lo || v > p->hi) {
            snprintf(why, wn, "out of range");
            return 1;
        }
        if (p->type == CS_PT_REAL)
            *(double *)base = v;
        else
            *(int *)base = (int)v;
        return 0;
    case CS_PT_ENUM: {
        char w[64];
        size_t len = strlen(value);
        while (len && isspace((unsigned char)value[len - 1])) len--;
        if (len >= sizeof w) len = sizeof w - 1;
        memcpy(w, value, len);
        w[len] = 0;
        int idx = enum_index(p, w);
        if (idx < 0) {
            snprintf(why, wn, "unknown word");
            return 1;
        }
        *(int *)base = idx;
        return 0;
    }
    case CS_PT_TABLE: {
        cs_table t;
        if (parse_table(value, &t, why, wn)) return 1;
        for (int i = 0; i < t.n; i++)
            if (t.v[i] < p->lo || t.v[i] > p->hi) {
                snprintf(why, wn, "entry %d (%g) out of range", i + 1, t.v[i]);
                return 1;
            }
        *(cs_table *)base = t;
        return 0;
    }
    }
    return 1;
}

void cs_model_default(cs_model *m)
{
    memset(m, 0, sizeof *m);
    for (size_t i = 0; i < N_PARAMS; i++) {
        const cs_param_info *p = &k_params[i];
        char *base = (char *)m + p->offset;
        char why[128];
        switch (p->type) {
        case CS_PT_REAL: *(double *)base = p->def; break;
        case CS_PT_INT:
        case CS_PT_ENUM: *(int *)base = (int)p->def; break;
        case CS_PT_TABLE: parse_table(p->words, (cs_table *)base, why, sizeof why); break;
        }
    }
    snprintf(m->source, sizeof m->source, "(defaults)");
    snprintf(m->name, sizeof m->name, "defaults");
}

/* Levenshtein distance, for "did you mean". */
static int lev(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 99;
    int d[64][64];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int x = d[i - 1][j] + 1, y = d[i][j - 1] + 1;
            d[i][j] = c < x ? (c < y ? c : y) : (x < y ? x : y);
        }
    return d[la][lb];
}

int cs_levenshtein(const char *a, const char *b) { return lev(a, b); }

const char *cs_nearest_word(const char *word, const char *const *names, size_t n)
{
    const char *best = NULL;
    int bd = 99;
    for (size_t i = 0; i < n; i++) {
        int d = lev(word, names[i]);
        if (d < bd) bd = d, best = names[i];
    }
    int lim = (int)strlen(word) / 3;
    if (lim < 2) lim = 2;
    return bd <= lim ? best : NULL;
}

static void suggest(const char *section, const char *key, char *buf, size_t n)
{
    char want[160];
    snprintf(want, sizeof want, "%s.%s", section, key);
    int best = 1 << 30;
    const cs_param_info *bp = NULL;
    for (size_t i = 0; i < N_PARAMS; i++) {
        char cand[160];
        snprintf(cand, sizeof cand, "%s.%s", k_params[i].section, k_params[i].key);
        int d = lev(want, cand);
        /* prefer keys of the same section */
        if (strcmp(k_params[i].section, section) == 0) d = lev(key, k_params[i].key);
        if (d < best) {
            best = d;
            bp = &k_params[i];
        }
    }
    if (bp)
        snprintf(buf, n, "did you mean [%s] %s?", bp->section, bp->key);
    else
        buf[0] = 0;
}

static int section_known(const char *section)
{
    for (size_t i = 0; i < N_PARAMS; i++)
        if (strcmp(k_params[i].section, section) == 0) return 1;
    return 0;
}

static void known_sections(char *buf, size_t n)
{
    buf[0] = 0;
    const char *last = "";
    for (size_t i = 0; i < N_PARAMS; i++) {
        if (strcmp(k_params[i].section, last) == 0) continue;
        last = k_params[i].section;
        if (strstr(buf, last)) continue;
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s", l ? ", " : "", last);
    }
}

/* ---- loading ------------------------------------------------------------------------ */
typedef struct {
    cs_model *m;
    const char *path;
    FILE *f;
    int line;          /* line most recently read */
    unsigned char seen[N_PARAMS];
    int seen_line[N_PARAMS];
    int failed, fail_line;
    char *err;
    size_t errsz;
} load_ctx;

static char *reader(char *str, int num, void *stream)
{
    load_ctx *c = stream;
    char *r = fgets(str, num, c->f);
    if (r) c->line++;
    return r;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    load_ctx *c = user;
    if (c->failed) return 0;
    char why[256], allowed[256];
    if (!name) return 1; /* section start (INI_CALL_HANDLER_ON_NEW_SECTION) */
    if (!section_known(section)) {
        known_sections(allowed, sizeof allowed);
        snprintf(c->err, c->errsz, "%s:%d: [%s] %s = %s: unknown section [%s] (allowed: %s)",
                 c->path, c->line, section, name, value, section, allowed);
        c->failed = 1;
        c->fail_line = c->line;
        return 0;
    }
    const cs_param_info *p = cs_param_find(section, name);
    if (!p) {
        suggest(section, name, why, sizeof why);
        snprintf(c->err, c->errsz, "%s:%d: [%s] %s = %s: unknown key (%s)", c->path, c->line,
                 section, name, value, why);
        c->failed = 1;
        c->fail_line = c->line;
        return 0;
    }
    size_t idx = (size_t)(p - k_params);
    if (c->seen[idx]) {
        snprintf(c->err, c->errsz, "%s:%d: [%s] %s = %s: duplicate key (first set on line %d)",
                 c->path, c->line, section, name, value, c->seen_line[idx]);
        c->failed = 1;
        c->fail_line = c->line;
        return 0;
    }
    if (param_assign(c->m, p, value, why, sizeof why)) {
        cs_param_allowed(p, allowed, sizeof allowed);
        snprintf(c->err, c->errsz, "%s:%d: [%s] %s = %s: %s (allowed: %s)", c->path, c->line,
                 section, name, value, why, allowed);
        c->failed = 1;
        c->fail_line = c->line;
        return 0;
    }
    c->seen[idx] = 1;
    c->seen_line[idx] = c->line;
    return 1;
}

static void model_name_from_path(cs_model *m, const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t len = strcspn(b, ".");
    if (len >= sizeof m->name) len = sizeof m->name - 1;
    memcpy(m->name, b, len);
    m->name[len] = 0;
}

int cs_model_load(cs_model *m, const char *path, char *err, size_t errsz)
{
    cs_model_default(m);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errsz, "%s:0: cannot open model file: %s", path, strerror(errno));
        return 2;
    }
    load_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.path = path;
    c.f = f;
    c.err = err;
    c.errsz = errsz;
    int r = ini_parse_stream(reader, &c, handler, &c);
    int rerr = ferror(f);
    fclose(f);
    if (rerr) {
        snprintf(err, errsz, "%s:%d: read error", path, c.line);
        return 2;
    }
    if (c.failed && !(r > 0 && r < c.fail_line)) return 2;
    if (r != 0) {
        snprintf(err, errsz,
                 "%s:%d: malformed line (allowed: '[section]', 'key = value', '; comment' or "
                 "'# comment')",
                 path, r > 0 ? r : c.line);
        return 2;
    }
    snprintf(m->source, sizeof m->source, "%s", path);
    model_name_from_path(m, path);
    return cs_model_validate(m, err, errsz);
}

int cs_model_set(cs_model *m, const char *a, char *err, size_t errsz)
{
    const char *eq = strchr(a, '=');
    const char *dot = strchr(a, '.');
    if (!eq || !dot || dot > eq || dot == a || dot + 1 == eq || !eq[1]) {
        snprintf(err, errsz,
                 "--set %s: bad syntax (allowed: --set section.key=value, e.g. --set "
                 "wind.speed_mps=5)",
                 a);
        return 2;
    }
    char section[64], key[96];
    size_t ls = (size_t)(dot - a), lk = (size_t)(eq - dot - 1);
    if (ls >= sizeof section || lk >= sizeof key) {
        snprintf(err, errsz, "--set %s: name too long", a);
        return 2;
    }
    memcpy(section, a, ls);
    section[ls] = 0;
    memcpy(key, dot + 1, lk);
    key[lk] = 0;
    const char *value = eq + 1;
    char why[256], allowed[256];
    const cs_param_info *p = cs_param_find(section, key);
    if (!p) {
        suggest(section, key, why, sizeof why);
        snprintf(err, errsz, "--set %s: [%s] %s = %s: unknown key (%s)", a, section, key, value,
                 why);
        return 2;
    }
    if (param_assign(m, p, value, why, sizeof why)) {
        cs_param_allowed(p, allowed, sizeof allowed);
        snprintf(err, errsz, "--set %s: [%s] %s = %s: %s (allowed: %s)", a, section, key, value,
                 why, allowed);
        return 2;
    }
    return cs_model_validate(m, err, errsz);
}

int cs_model_validate(const cs_model *m, char *err, size_t errsz)
{
    const cs_table *a = &m->parachute_alpha_deg;
    if (m->parachute_cd_table.n != a->n || m->parachute_cm_table.n != a->n) {
        snprintf(err, errsz,
                 "%s: [parachute] cd_table/cm_table have %d/%d entries but alpha_deg has %d "
                 "(allowed: the same count)",
                 m->source, m->parachute_cd_table.n, m->parachute_cm_table.n, a->n);
        return 2;
    }
    if (a->n < 2) {
        snprintf(err, errsz, "%s: [parachute] alpha_deg: need at least 2 breakpoints",
                 m->source);
        return 2;
    }
    for (int i = 1; i < a->n; i++)
        if (!(a->v[i] > a->v[i - 1])) {
            snprintf(err, errsz,
                     "%s: [parachute] alpha_deg: entry %d (%g) is not above entry %d (allowed: "
                     "strictly increasing)",
                     m->source, i + 1, a->v[i], i);
            return 2;
        }
    return 0;
}

void cs_param_format(const cs_model *m, const cs_param_info *p, char *buf, size_t n)
{
    const char *base = (const char *)m + p->offset;
    switch (p->type) {
    case CS_PT_REAL: snprintf(buf, n, "%.10g", *(const double *)base); break;
    case CS_PT_INT: snprintf(buf, n, "%d", *(const int *)base); break;
    case CS_PT_ENUM: cs_enum_word(p, *(const int *)base, buf, n); break;
    case CS_PT_TABLE: {
        const cs_table *t = (const cs_table *)base;
        size_t l = 0;
        buf[0] = 0;
        for (int i = 0; i < t->n && l < n; i++)
            l += (size_t)snprintf(buf + l, n - l, "%s%.10g", i ? "," : "", t->v[i]);
        break;
    }
    }
}

void cs_model_print(FILE *f, const cs_model *m, int md)
{
    char val[1024], allowed[256];
    if (md) {
        fprintf(f, "| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n");
    } else {
        fprintf(f, "%-34s %-14s %-8s %-28s %s\n", "section.key", "value", "unit", "allowed",
                "doc");
    }
    for (size_t i = 0; i < N_PARAMS; i++) {
        const cs_param_info *p = &k_params[i];
        cs_param_format(m, p, val, sizeof val);
        cs_param_allowed(p, allowed, sizeof allowed);
        char full[160];
        snprintf(full, sizeof full, "%s.%s", p->section, p->key);
        if (md) {
            /* escape | in enum words */
            char aw[300];
            size_t l = 0;
            for (const char *c = allowed; *c && l + 3 < sizeof aw; c++) {
                if (*c == '|') aw[l++] = '\\';
                aw[l++] = *c;
            }
            aw[l] = 0;
            char vw[1100];
            l = 0;
            for (const char *c = val; *c && l + 3 < sizeof vw; c++) {
                if (*c == '|') vw[l++] = '\\';
                vw[l++] = *c;
            }
            vw[l] = 0;
            fprintf(f, "| `%s` | %s | %s | %s | %s |\n", full, vw, p->unit, aw, p->doc);
        } else {
            fprintf(f, "%-34s %-14s %-8s %-28s %s\n", full, val, p->unit, allowed, p->doc);
        }
    }
}

int cs_model_write_ini(FILE *f, const cs_model *m)
{
    char val[1024], allowed[256];
    const char *last = "";
    fprintf(f, "; chutesim model, every parameter resolved (source: %s)\n", m->source);
    for (size_t i = 0; i < N_PARAMS; i++) {
        const cs_param_info *p = &k_params[i];
        if (strcmp(p->section, last) != 0) {
            fprintf(f, "\n[%s]\n", p->section);
            last = p->section;
        }
        cs_param_format(m, p, val, sizeof val);
        cs_param_allowed(p, allowed, sizeof allowed);
        fprintf(f, "%s = %s\n", p->key, val);
    }
    return ferror(f) ? -1 : 0;
}

double cs_model_total_mass(const cs_model *m)
{
    return m->uav_mass_kg + m->parachute_mass_kg + m->parachute_lines_mass_kg;
}

double cs_model_s0(const cs_model *m)
{
    return M_PI * m->parachute_diameter_m * m->parachute_diameter_m / 4.0;
}

double cs_model_cds0(const cs_model *m)
{
    return m->parachute_cd0 * cs_model_s0(m);
}
