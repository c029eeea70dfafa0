/* fw_console: the console's incremental output (rec_console_async), as the AVR main uses
 * it: a TX ring of 64 bytes drained at 1 byte per poll; every answer arrives complete and
 * in order (list: every parameter line; status: its five lines unchanged by values that
 * move between polls), a short line never goes out in pieces, holding stops commands and
 * output, a second command line waits for the first answer, "ok saved" waits for the
 * EEPROM, and while ARMED only status and disarm answer. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fw_harness.h"
#include "rec_console.h"

#define RING 64

static char ring[RING];
static unsigned r_head, r_tail; /* bytes queued: head - tail */
static char out[16384];
static size_t n_out;
static int busy_polls; /* ee_busy answers 1 this many more times */
static int save_fails; /* then ee_busy answers 2 (abandoned) */
static int max_piece;  /* longest run of bytes queued by one poll */
static int piece;
static int line_len;   /* bytes queued since the last '\n' */
static int cut_short;  /* polls that left a line of <= 60 bytes unfinished */

static void tx(void *ctx, char c)
{
    (void)ctx;
    assert_true(r_head - r_tail < RING - 1U); /* called only with room */
    ring[r_head++ % RING] = c;
    piece++;
    line_len = c == '\n' ? 0 : line_len + 1;
}

static uint8_t room(void *ctx)
{
    (void)ctx;
    return (uint8_t)(RING - 1U - (r_head - r_tail));
}

static uint8_t ee_busy(void *ctx)
{
    (void)ctx;
    if (busy_polls > 0) {
        busy_polls--;
        return 1;
    }
    return save_fails ? 2 : 0;
}

static int ee_writes;
static uint8_t ee_write(void *ctx, const rec_params *p)
{
    (void)ctx;
    (void)p;
    ee_writes++;
    busy_polls = 30;
    return 1;
}

static const rec_console_io io = {tx, ee_write, NULL};

/* One 1 ms wake-up of the AVR main: a byte leaves the UART, the console continues. */
static void poll_once(rec_console *c, fw_sim *s)
{
    if (r_head != r_tail && n_out + 1 < sizeof out)
        out[n_out++] = ring[r_tail++ % RING];
    out[n_out] = 0;
    piece = 0;
    rec_console_poll(c, &s->p, &s->st, &io);
    if (piece > max_piece) max_piece = piece;
    if (piece && line_len && line_len <= 60) /* ended inside a line: only a long one may */
        cut_short++;
}

static void say(rec_console *c, fw_sim *s, const char *line)
{
    for (; *line; line++)
        rec_console_feed(c, &s->p, &s->st, (uint8_t)*line, &io);
}

/* Polls (and runs the core every 20 polls, so values change under the answer) until the
 * console is idle and the ring empty. */
static void drain(rec_console *c, fw_sim *s, int max)
{
    int i;
    for (i = 0; i < max && (rec_console_busy(c) || r_head != r_tail); i++) {
        poll_once(c, s);
        if (i % 20 == 19) fw_sim_run(s, 20);
    }
    assert_false(rec_console_busy(c));
}

static void setup_console(rec_console *c, fw_sim *s)
{
    fw_sim_init(s, 1000);
    fw_sim_run(s, 2000);
    rec_console_init(c);
    rec_console_async(c, room, ee_busy);
    r_head = r_tail = 0;
    n_out = 0;
    out[0] = 0;
    max_piece = 0;
    line_len = 0;
    cut_short = 0;
}

static void test_list_complete(void **u)
{
    fw_sim s;
    rec_console c;
    char name[64];
    uint8_t i;
    (void)u;
    setup_console(&c, &s);
    say(&c, &s, "list\r\n");
    assert_true(rec_console_busy(&c));
    assert_int_equal(n_out, 0); /* nothing at once: it goes out through the polls */
    drain(&c, &s, 20000);
    for (i = 0; i < rec_param_n(); i++) { /* every parameter, in order */
        const rec_param_info *r = rec_param_table(i);
        snprintf(name, sizeof name, "%s = ", r->name);
        assert_non_null(strstr(out, name));
    }
    assert_non_null(strstr(out, "boot_ms = 1000 ms [0..10000]\r\nadc_vref_mv = 5000 mV"));
    assert_true(max_piece <= RING - 1);
}

/* Status lines go out whole: the acceleration moves between polls, no line is a mix. */
static void test_status_whole_lines(void **u)
{
    fw_sim s;
    rec_console c;
    int k, lines = 0;
    const char *p;
    (void)u;
    setup_console(&c, &s);
    for (k = 0; k < 20; k++) {
        s.acc_g[0] = (k % 2) ? 0.5 : -0.25;
        say(&c, &s, "status\r\n");
        drain(&c, &s, 5000);
    }
    for (p = out; (p = strstr(p, "\r\nacc ")) != NULL; p++) {
        const char *e = strstr(p + 2, "\r\n");
        assert_non_null(e);
        assert_non_null(strstr(p, " mg counts "));
        assert_true(strstr(p, " mg counts ") < e);
        lines++;
    }
    assert_true(lines >= 19);
    assert_int_equal(cut_short, 0); /* no status line in pieces: values cannot mix */
    assert_non_null(strstr(out, "state disarmed trigger none"));
    assert_non_null(strstr(out, "ground 0 cm sink"));
}

/* hold: nothing runs and nothing is produced; a second line waits for the first answer. */
static void test_hold_and_queue(void **u)
{
    fw_sim s;
    rec_console c;
    int i;
    (void)u;
    setup_console(&c, &s);
    c.hold = 1;
    say(&c, &s, "get boot_ms\r\nget land_ms\r\n");
    for (i = 0; i < 50; i++)
        poll_once(&c, &s);
    assert_int_equal(n_out, 0);
    assert_true(rec_console_busy(&c));
    c.hold = 0;
    drain(&c, &s, 5000);
    assert_non_null(strstr(out, "boot_ms = 1000 ms"));
    assert_null(strstr(out, "land_ms")); /* cut while the first waited: dropped, not garbled */
    assert_null(strstr(out, "unknown"));
    /* a second line while the first answer goes out: both answered */
    n_out = 0;
    say(&c, &s, "list\r\n");
    poll_once(&c, &s);
    say(&c, &s, "get land_ms\r\n");
    drain(&c, &s, 20000);
    assert_non_null(strstr(out, "servo_travel_ms"));
    assert_non_null(strstr(strstr(out, "servo_travel_ms"), "land_ms = 10000 ms"));
}

static void test_save_waits(void **u)
{
    fw_sim s;
    rec_console c;
    int i;
    (void)u;
    setup_console(&c, &s);
    say(&c, &s, "save\r\n");
    assert_int_equal(ee_writes, 1);
    for (i = 0; i < 25; i++)
        poll_once(&c, &s);
    assert_null(strstr(out, "ok saved")); /* the EEPROM still busy */
    drain(&c, &s, 5000);
    assert_non_null(strstr(out, "ok saved"));
    /* a save abandoned on the way (the set reloaded after a stray write) is not "ok" */
    n_out = 0;
    save_fails = 1;
    say(&c, &s, "save\r\n");
    drain(&c, &s, 5000);
    save_fails = 0;
    assert_non_null(strstr(out, "err: save failed"));
    assert_null(strstr(out, "ok saved"));
}

static void test_armed_status_disarm(void **u)
{
    fw_sim s;
    rec_console c;
    (void)u;
    setup_console(&c, &s);
    fw_sim_arm_by_throw(&s);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    say(&c, &s, "status\r\n");
    drain(&c, &s, 5000);
    assert_non_null(strstr(out, "state armed"));
    n_out = 0;
    say(&c, &s, "set boot_ms 1200\r\n");
    drain(&c, &s, 5000);
    assert_non_null(strstr(out, "refused"));
    assert_int_equal(s.p.boot_ms, 1000);
    n_out = 0;
    say(&c, &s, "disarm\r\n"); /* thrown: flying */
    drain(&c, &s, 5000);
    assert_non_null(strstr(out, "refused: flying"));
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_list_complete),
        cmocka_unit_test(test_status_whole_lines),
        cmocka_unit_test(test_hold_and_queue),
        cmocka_unit_test(test_save_waits),
        cmocka_unit_test(test_armed_status_disarm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
