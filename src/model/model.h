/* chutesim model: immutable parameters in SI units, generated from params.def. */
#ifndef CS_MODEL_H
#define CS_MODEL_H

#include <stddef.h>
#include <stdio.h>

#define CS_TABLE_MAX 32

/* A table parameter: n values (n <= CS_TABLE_MAX). */
typedef struct {
    int n;
    double v[CS_TABLE_MAX];
} cs_table;

/* Every model parameter, named section_key. Filled by cs_model_default / cs_model_load;
 * read-only afterwards (functions take const cs_model *). */
typedef struct {
#define PD(s, k, d, u, lo, hi, doc) double s##_##k;
#define PI(s, k, d, u, lo, hi, doc) int s##_##k;
#define PE(s, k, d, w, doc) int s##_##k;
#define PT(s, k, d, u, lo, hi, doc) cs_table s##_##k;
#include "params.def"
#undef PD
#undef PI
#undef PE
#undef PT
    char source[512]; /* model file path, or "(defaults)" */
    char name[64];    /* model name: file stem */
} cs_model;

/* Enumerations: values are the index of the word in params.def. */
enum { CS_ATM_ISA = 0, CS_ATM_CONSTANT = 1 };
enum { CS_INFL_POWER = 0, CS_INFL_LUDTKE = 1 };
enum { CS_WIND_CONSTANT = 0, CS_WIND_POWER = 1, CS_WIND_LOG = 2 };
enum { CS_TURB_NONE = 0, CS_TURB_LIGHT, CS_TURB_MODERATE, CS_TURB_SEVERE };
enum { CS_FS_HAND_LAUNCH = 0, CS_FS_CLIMB, CS_FS_CRUISE, CS_FS_TURN, CS_FS_APPROACH, CS_FS_LOITER,
       CS_FS_MISSION };
enum { CS_FAIL_NONE = 0, CS_FAIL_BATTERY, CS_FAIL_MOTOR, CS_FAIL_FLYAWAY, CS_FAIL_OPERATOR,
       CS_FAIL_GPS_LOSS, CS_FAIL_LOSS_OF_CONTROL, CS_FAIL_TUMBLE };
enum { CS_GSTART_AIRBORNE = 0, CS_GSTART_HAND_LAUNCH };
enum { CS_JAM_ELEVATOR = 0, CS_JAM_AILERON };

/* Parameter metadata, one entry per params.def line. */
typedef enum { CS_PT_REAL, CS_PT_INT, CS_PT_ENUM, CS_PT_TABLE } cs_ptype;
typedef struct {
    const char *section, *key, *unit, *doc;
    cs_ptype type;
    double def, lo, hi;   /* numeric default and allowed range (enum: index) */
    const char *words;    /* enum words "a|b|c", or table default "1,2,3" */
    size_t offset;        /* offset of the field in cs_model */
} cs_param_info;

/* The parameter table and its length. */
const cs_param_info *cs_params(size_t *count);
/* Look up "section.key" or (section, key); NULL if unknown. */
const cs_param_info *cs_param_find(const char *section, const char *key);

/* All defaults. */
void cs_model_default(cs_model *m);

/* Load an INI model file over the defaults. Returns 0, or 2 with a message
 * "FILE:LINE: [section] key = value: what is wrong (allowed: ...)" in err. */
int cs_model_load(cs_model *m, const char *path, char *err, size_t errsz);

/* Apply one override "section.key=value" (from --set). 0, or 2 with message in err. */
int cs_model_set(cs_model *m, const char *assignment, char *err, size_t errsz);

/* Cross-parameter checks after loading (e.g. table lengths). 0 or 2 with message. */
int cs_model_validate(const cs_model *m, char *err, size_t errsz);

/* Format the current value of a parameter into buf. */
void cs_param_format(const cs_model *m, const cs_param_info *p, char *buf, size_t n);
/* Allowed range/words of a parameter as text. */
void cs_param_allowed(const cs_param_info *p, char *buf, size_t n);
/* The enum word of an enum parameter's current value. */
const char *cs_enum_word(const cs_param_info *p, int index, char *buf, size_t n);

/* Print every parameter (section.key, value, unit, range, doc) as text or markdown. */
void cs_model_print(FILE *f, const cs_model *m, int markdown);
/* Write the model as a complete INI file (every key, with docs as comments). */
int cs_model_write_ini(FILE *f, const cs_model *m);

/* Derived geometry (SI). */
double cs_model_total_mass(const cs_model *m);   /* uav + canopy + lines, kg */
double cs_model_s0(const cs_model *m);           /* nominal area pi D0^2/4, m^2 */
double cs_model_cds0(const cs_model *m);         /* cd0 * S0, m^2 */

#endif
