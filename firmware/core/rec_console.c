/* Serial console: parameters by name with unit and range, EEPROM save, event log, status,
 * accelerometer calibration. See rec_console.h. */
#include "rec_console.h"

#include <stddef.h>

#include "rec_rom.h"

static const char k_names[] REC_ROM =
#define REC_PARAM(type, name, def, lo, hi, unit, doc) #name "\0"
#include "rec_params_x.h"
#undef REC_PARAM
    ;
static const char k_units[] REC_ROM =
#define REC_PARAM(type, name, def, lo, hi, unit, doc) unit "\0"
#include "rec_params_x.h"
#undef REC_PARAM
    ;

/* indices used by 'cal' */
enum {
#define REC_PARAM(type, name, def, lo, hi, unit, doc) REC_PI_##name,
#include "rec_params_x.h"
#undef REC_PARAM
    REC_PI_COUNT
};

int16_t rec_param_index(const char *name)
{
    uint8_t i;
    for (i = 0; i < REC_PI_COUNT; i++) {
        const char *r = rec_rom_str(k_names, i);
        const char *n = name;
        while (*n && *n == rec_rom_byte(r)) {
            n++;
            r++;
        }
        if (!*n && !rec_rom_byte(r)) return (int16_t)i;
    }
    return -1;
}

/* --- output: one line of an answer at a time into the TX ring --- */

/* The line being produced: characters before `skip` were sent already; with `dry` the line
 * is only measured (n = its length). */
static struct {
    const rec_console_io *io;
    rec_console_query room;
    uint8_t skip, n, full, dry;
} g_out;

static void out(char ch)
{
    if (g_out.dry) {
        g_out.n++;
    } else if (g_out.skip) {
        g_out.skip--;
    } else if (!g_out.full) {
        if (g_out.room && !g_out.room(g_out.io->ctx)) {
            g_out.full = 1;
        } else {
            g_out.io->tx(g_out.io->ctx, ch);
            g_out.n++;
        }
    }
}

/* Prints a REC_ROM string. */
static void put_rom(const char *r)
{
    char c;
    while ((c = rec_rom_byte(r)) != 0) {
        out(c);
        r++;
    }
}
#define put(s) put_rom(REC_STR(s))

/* Decimal, 16-bit divisions below 65536 (a 32-bit one costs ~40 us on the AVR). */
static void put_num(int32_t v)
{
    char b[11];
    uint8_t n = 0;
    uint32_t u = v < 0 ? (uint32_t)(-(v + 1)) + 1U : (uint32_t)v;
    uint16_t w;
    if (v < 0) out('-');
    while (u > 0xFFFFU) {
        b[n++] = (char)('0' + u % 10U);
        u /= 10U;
    }
    w = (uint16_t)u;
    do {
        b[n++] = (char)('0' + w % 10U);
        w /= 10U;
    } while (w);
    while (n)
        out(b[--n]);
}

static void put_hex8(uint8_t v)
{
    uint8_t k;
    for (k = 0; k < 2; k++) {
        uint8_t d = k ? (uint8_t)(v & 15U) : (uint8_t)(v >> 4);
        out((char)(d < 10U ? d + 48U : d + 87U));
    }
}

static void nl(void)
{
    put("\r\n");
}

/* "name = value unit [lo..hi]" of parameter i, its name and unit strings given. */
static void show_param_at(const rec_params *p, uint8_t i, const char *name, const char *unit)
{
    put_rom(name);
    put(" = ");
    put_num(rec_param_get(p, i));
    put(" ");
    put_rom(unit);
    put(" [");
    put_num(rec_param_lo(i));
    put("..");
    put_num(rec_param_hi(i));
    put("]");
    nl();
}

static void show_param(const rec_params *p, uint8_t i)
{
    show_param_at(p, i, rec_rom_str(k_names, i), rec_rom_str(k_units, i));
}

/* The next string of a NUL-separated REC_ROM table. */
static const char *rom_next(const char *r)
{
    while (rec_rom_byte(r))
        r++;
    return r + 1;
}

/* --- parsing --- */

/* RAM string a equals REC_ROM string b. */
static uint8_t streq_rom(const char *a, const char *b)
{
    while (*a && *a == rec_rom_byte(b)) {
        a++;
        b++;
    }
    return *a == rec_rom_byte(b);
}
#define streq(a, s) streq_rom(a, REC_STR(s))

/* Splits the line at the first space: returns the rest (or "" if none). */
static char *split(char *s)
{
    while (*s && *s != ' ')
        s++;
    if (!*s) return s;
    *s++ = 0;
    while (*s == ' ')
        s++;
    return s;
}

/* Decimal integer, optional '-'; returns 0 on a syntax error. */
static uint8_t parse_int(const char *s, int32_t *v)
{
    uint8_t neg = 0, n = 0;
    int32_t x = 0;
    if (*s == '-') {
        neg = 1;
        s++;
    }
    while (*s >= '0' && *s <= '9' && n < 9) {
        x = x * 10 + (*s++ - '0');
        n++;
    }
    if (!n || *s) return 0;
    *v = neg ? -x : x;
    return 1;
}

/* Answers (rec_console.job). */
enum { J_NONE, J_MSG, J_ERR, J_MSGP, J_LIST, J_LOG, J_STATUS, J_SAVE };

/* Starts an answer: head line msg (J_ERR: after "err: "; J_MSGP: followed by parameter pi
 * on the same line), then pn parameter lines from pi. */
static void answer(rec_console *c, uint8_t job, const char *msg, uint8_t pi, uint8_t pn)
{
    c->job = job;
    c->k = 0;
    c->sent = 0;
    c->msg = msg;
    c->pi = pi;
    c->pn = pn;
}
#define say(c, s) answer(c, J_MSG, REC_STR(s), 0, 0)
#define err(c, s) answer(c, J_ERR, REC_STR(s), 0, 0)

/* Reports a failed combination / range check and restores *saved. */
static uint8_t check(rec_console *c, rec_params *p, const rec_params *saved)
{
    int16_t v = rec_params_validate(p);
    if (v == REC_PV_OK) return 1;
    *p = *saved;
    if (v >= 0)
        answer(c, J_MSGP, REC_STR("err: out of range: "), (uint8_t)v, 0);
    else
        answer(c, J_ERR, rec_params_error(v), 0, 0);
    return 0;
}

static uint8_t cmd_set(rec_console *c, rec_params *p, rec_state *st, char *args)
{
    char *val = split(args);
    int16_t i = rec_param_index(args);
    int32_t v;
    rec_params saved = *p;
    if (i < 0) {
        err(c, "unknown parameter");
        return 0;
    }
    if (!parse_int(val, &v)) {
        err(c, "value");
        return 0;
    }
    if (v < (int32_t)rec_param_lo((uint8_t)i) || v > (int32_t)rec_param_hi((uint8_t)i)) {
        answer(c, J_MSGP, REC_STR("err: range "), (uint8_t)i, 0);
        return 0;
    }
    rec_param_set(p, (uint8_t)i, v);
    if (!check(c, p, &saved)) return 0;
    rec_params_changed(p, st);
    answer(c, J_MSGP, REC_STR("ok "), (uint8_t)i, 0);
    return 1;
}

static void log_line(const rec_state *st, uint8_t k)
{
    rec_event e;
    if (k == 0) {
        put_num(rec_event_count(st));
        put(" events of ");
        put_num(st->ev_total);
    } else if (rec_event_get(st, (uint8_t)(k - 1U), &e)) {
        put_num((int32_t)e.time_ms);
        put(" ms ");
        put_rom(rec_state_name(e.from));
        put(" > ");
        put_rom(rec_state_name(e.to));
        put(" ");
        put_rom(rec_cause_name(e.cause));
    }
    nl();
}

static void status_line(const rec_state *st, uint8_t k)
{
    uint8_t i;
    switch (k) {
    case 0:
        put("state ");
        put_rom(rec_state_name(st->state));
        put(" trigger ");
        put_rom(rec_trigger_name(st));
        put(" faults 0x");
        put_hex8(st->faults);
        put(" reset 0x");
        put_hex8(st->reset_flags);
        break;
    case 1:
        put("batt ");
        put_num(st->batt_mv);
        put(" mV cells ");
        put_num(st->cells);
        put(" avcc ");
        put_num(st->vref_mv);
        put(" mV rbat ");
        put_num(st->rbat_mv);
        put(" mV");
        break;
    case 2:
        put("acc");
        for (i = 0; i < 3; i++) {
            put(" ");
            put_num(st->acc_mg[i]);
        }
        put(" mg counts");
        for (i = 0; i < 3; i++) {
            put(" ");
            put_num((st->acc_avg_q4[i] + 8U) >> 4);
        }
        break;
    case 3:
        put("gps ");
        put_rom(st->gps.ever_fix ? REC_STR("fix") : REC_STR("nofix"));
        put(" alt ");
        put_num(st->gps.alt_cm);
        put(" cm home ");
        put_rom(st->home_set ? REC_STR("set") : REC_STR("none"));
        break;
    default:
        put("ground ");
        put_num(st->ground_set ? st->ground_alt_cm : 0);
        put(" cm sink ");
        put_num(st->sink_valid ? st->sink_cms : 0);
        put(" cm/s");
        break;
    }
    nl();
}

/* Calibration with the board at rest, flat, Z up: X and Y read 0 g, Z reads +1 g; the
 * zero of Z is taken as the mean of the X and Y zeros (same supply-ratiometric sensor). */
static uint8_t cmd_cal(rec_console *c, rec_params *p, rec_state *st)
{
    rec_params saved = *p;
    uint16_t x = (uint16_t)((st->acc_avg_q4[0] + 8U) >> 4);
    uint16_t y = (uint16_t)((st->acc_avg_q4[1] + 8U) >> 4);
    uint16_t z = (uint16_t)((st->acc_avg_q4[2] + 8U) >> 4);
    uint16_t z0 = (uint16_t)((x + y + 1U) / 2U);
    if (z <= z0) {
        err(c, "cal needs the board flat, Z up");
        return 0;
    }
    p->acc_zero_x = x;
    p->acc_zero_y = y;
    p->acc_zero_z = z0;
    p->acc_cpg_x10 = (uint16_t)((z - z0) * 10U);
    if (!check(c, p, &saved)) return 0;
    st->faults &= (uint8_t)~REC_FAULT_ACC; /* re-tested at the next boot */
    answer(c, J_MSG, REC_STR("ok cal (not saved)"), REC_PI_acc_zero_x, 4);
    return 1;
}

/* Runs one command line (the answer follows through rec_console_poll); 1 = parameters
 * changed. */
static uint8_t run(rec_console *c, rec_params *p, rec_state *st, char *line,
                   const rec_console_io *io)
{
    char *args = split(line);
    uint8_t ground = st->state <= REC_ST_DISARMED;
    if (!*line) return 0;
    if (streq(line, "status")) {
        answer(c, J_STATUS, 0, 0, 0);
    } else if (streq(line, "disarm")) {
        if (rec_disarm(p, st, st->now_ms))
            err(c, "refused: flying or releasing");
        else
            say(c, "ok disarmed");
    } else if (!ground) { /* armed: only status and disarm */
        err(c, "refused: armed (status, disarm only)");
    } else if (streq(line, "help")) {
        say(c, "list get set save defaults log status cal disarm");
    } else if (streq(line, "list")) {
        answer(c, J_LIST, k_names, 0, 0);
        c->unit = k_units;
    } else if (streq(line, "get")) {
        int16_t k = rec_param_index(args);
        if (k < 0)
            err(c, "unknown parameter");
        else
            answer(c, J_MSGP, REC_STR(""), (uint8_t)k, 0);
    } else if (streq(line, "log")) {
        answer(c, J_LOG, 0, 0, 0);
    } else if (streq(line, "set")) {
        return cmd_set(c, p, st, args);
    } else if (streq(line, "defaults")) {
        rec_params_default(p);
        rec_params_changed(p, st);
        say(c, "ok defaults (not saved)");
        return 1;
    } else if (streq(line, "cal")) {
        return cmd_cal(c, p, st);
    } else if (!streq(line, "save")) {
        err(c, "unknown command (help)");
    } else if (rec_params_validate(p) != REC_PV_OK || !io->ee_write ||
               !io->ee_write(io->ctx, p)) {
        err(c, "save failed");
    } else {
        answer(c, J_SAVE, 0, 0, 0);
    }
    return 0;
}

/* Produces line c->k of the answer: 0 = there is none (answer done), 1 = produced,
 * 2 = not yet (a save in progress). */
static uint8_t job_line(rec_console *c, const rec_params *p, const rec_state *st,
                        const rec_console_io *io)
{
    uint8_t k = c->k;
    switch (c->job) {
    case J_MSG:
    case J_ERR:
    case J_MSGP:
        if (k == 0) {
            if (c->job == J_ERR) put("err: ");
            put_rom(c->msg);
            if (c->job == J_MSGP)
                show_param(p, c->pi);
            else
                nl();
        } else if (k <= c->pn) {
            show_param(p, (uint8_t)(c->pi + k - 1U));
        } else {
            return 0;
        }
        return 1;
    case J_LIST: /* the name and unit pointers follow k (no table walk per line) */
        if (k >= REC_PI_COUNT) return 0;
        show_param_at(p, k, c->msg, c->unit);
        return 1;
    case J_LOG:
        if (k > rec_event_count(st)) return 0;
        log_line(st, k);
        return 1;
    case J_STATUS:
        if (k > 4U) return 0;
        status_line(st, k);
        return 1;
    case J_SAVE:
        if (k) return 0;
        if (c->ee_busy) {
            uint8_t b = c->ee_busy(io->ctx);
            if (b == 1U) return 2;
            if (b) { /* abandoned (the set was reloaded meanwhile) */
                put("err: save failed");
                nl();
                return 1;
            }
        }
        put("ok saved");
        nl();
        return 1;
    default:
        return 0;
    }
}

/* A line that fits the free TX space goes out whole (values cannot change between its
 * pieces); only a longer one (a long error, a parameter line) goes in pieces. */
#define WHOLE_MAX 60U

/* One step of the answer in progress; 1 while it continues. */
static uint8_t step(rec_console *c, const rec_params *p, const rec_state *st,
                    const rec_console_io *io)
{
    uint8_t r, room = 0xFFU, len;
    g_out.io = io;
    g_out.room = c->room;
    g_out.skip = 0;
    g_out.full = 0;
    if (c->room) {
        room = c->room(io->ctx);
        if (room < REC_CONSOLE_MIN_ROOM) return 1;
        g_out.n = 0;
        g_out.dry = 1;
        r = job_line(c, p, st, io);
        g_out.dry = 0;
        if (r != 1) {
            if (!r) c->job = J_NONE;
            return r != 0;
        }
        len = (uint8_t)(g_out.n - c->sent);
        if (g_out.n <= WHOLE_MAX && len > room) return 1; /* wait until it fits whole */
    }
    g_out.skip = c->sent;
    g_out.n = 0;
    r = job_line(c, p, st, io);
    if (!r) {
        c->job = J_NONE;
        return 0;
    }
    if (r == 1) {
        if (g_out.full) {
            c->sent = (uint8_t)(c->sent + g_out.n);
        } else {
            c->sent = 0;
            c->k++;
            if (c->job == J_LIST) {
                c->msg = rom_next(c->msg);
                c->unit = rom_next(c->unit);
            }
        }
    }
    return 1;
}

/* rec_console_poll with work to do (out of line: the idle call stays a few instructions). */
static uint8_t __attribute__((noinline)) poll_work(rec_console *c, rec_params *p, rec_state *st,
                                                   const rec_console_io *io)
{
    if (c->hold) return 0;
    if (c->job) {
        (void)step(c, p, st, io);
        if (c->job) return 0;
    }
    if (!c->pend) return 0;
    c->pend = 0;
    c->line[c->len] = 0;
    c->len = 0;
    {
        uint8_t ch = run(c, p, st, c->line, io);
        if (!c->room) /* unlimited output: the whole answer now */
            while (c->job && step(c, p, st, io)) {
                if (c->job == J_SAVE && c->ee_busy && c->ee_busy(io->ctx) == 1U) break;
            }
        return ch;
    }
}

uint8_t rec_console_poll(rec_console *c, rec_params *p, rec_state *st, const rec_console_io *io)
{
    return (c->job || c->pend) ? poll_work(c, p, st, io) : 0U;
}

uint8_t rec_console_busy(const rec_console *c)
{
    return c->job != J_NONE || c->pend;
}

void rec_console_init(rec_console *c)
{
    c->len = 0;
    c->skip = 0;
    c->pend = 0;
    c->hold = 0;
    c->job = J_NONE;
    c->room = 0;
    c->ee_busy = 0;
}

void rec_console_async(rec_console *c, rec_console_query room, rec_console_query ee_busy)
{
    c->room = room;
    c->ee_busy = ee_busy;
}

uint8_t rec_console_feed(rec_console *c, rec_params *p, rec_state *st, uint8_t byte,
                         const rec_console_io *io)
{
    if (c->pend) { /* a command waits for the answer in progress: bytes ignored, and the rest
                      of a line cut by that is not a command */
        c->skip = (byte == '\r' || byte == '\n') ? 0U : 1U;
        return 0;
    }
    if (byte == '\r' || byte == '\n') {
        uint8_t run_it = !c->skip && c->len;
        c->skip = 0;
        if (!run_it) {
            c->len = 0;
            return 0;
        }
        c->pend = 1;
        return rec_console_poll(c, p, st, io);
    }
    if (c->skip) return 0;
    if ((c->len == 0 && byte == '$') || c->len >= REC_CONSOLE_LINE - 1U || byte < 0x20U ||
        byte > 0x7EU) {
        c->skip = 1; /* NMEA, over-long or binary: not a command */
        c->len = 0;
        return 0;
    }
    c->line[c->len++] = (char)byte;
    return 0;
}
