/* Serial console of the recovery firmware (9600 baud on the GPS UART: lines that do not
 * start with '$' are commands, NMEA sentences go to the GPS parser). Portable C11; the
 * parameter names live in flash on the AVR (REC_ROM). See firmware/README.md. */
#ifndef REC_CONSOLE_H
#define REC_CONSOLE_H

#include <stdint.h>

#include "recovery.h"

#ifdef __cplusplus
extern "C" {
#endif

#define REC_CONSOLE_LINE 32 /* longest command line, bytes */

/* Output and storage callbacks supplied by the HAL. */
typedef struct {
    void (*tx)(void *ctx, char c);                   /* one byte out (called only with room) */
    uint8_t (*ee_write)(void *ctx, const rec_params *p); /* store (or start storing) *p; 1 = ok */
    void *ctx;
} rec_console_io;

/* Free TX bytes; or for ee_busy 1 while a save started by ee_write runs, 2 when it was
 * abandoned, 0 when done (rec_console_async). */
typedef uint8_t (*rec_console_query)(void *ctx);

typedef struct {
    char line[REC_CONSOLE_LINE];
    uint8_t len;
    uint8_t skip; /* the current line is NMEA ('$') or over-long: ignored */
    uint8_t pend; /* a complete command line waits for the answer in progress */
    uint8_t job;  /* answer in progress (0 = none) */
    uint8_t k;    /* its next output line */
    uint8_t sent; /* characters of that line already sent */
    uint8_t pi, pn; /* parameter lines of the answer: first index, count */
    const char *msg; /* REC_ROM head line of the answer (list: the name of line k) */
    const char *unit; /* list: the unit of line k */
    rec_console_query room, ee_busy; /* rec_console_async; NULL after rec_console_init */
    uint8_t hold; /* set by the caller: no command run, no output line produced now (a
                     command's checks take ~2 ms: right after a loop, not just before one) */
} rec_console;

/* Resets the line buffer and drops an answer in progress. Without rec_console_async every
 * answer is produced at once inside rec_console_feed (host tests). */
void rec_console_init(rec_console *c);

/* After rec_console_init: answers go out a line (or the part of one that fits) at a time
 * through rec_console_poll while room(ctx) reports free TX bytes, so the caller's loop never
 * waits for the UART; "ok saved" waits until ee_busy(ctx) (may be NULL) reports 0 ("err:
 * save failed" for 2). */
void rec_console_async(rec_console *c, rec_console_query room, rec_console_query ee_busy);

/* Feeds one received byte; on CR or LF runs the command line:
 *   help | list | get NAME | set NAME VALUE | save | defaults | log | status | cal | disarm
 * While ARMED or later only status and disarm are accepted (the others are refused). A line
 * that completes while an answer is still going out waits for it. Returns 1 when the
 * parameters were changed (set, defaults, cal). */
uint8_t rec_console_feed(rec_console *c, rec_params *p, rec_state *st, uint8_t byte,
                         const rec_console_io *io);

/* Continues the answer in progress (at most one output line per call, only when at least
 * REC_CONSOLE_MIN_ROOM bytes are free), then a waiting command line. Returns 1 when the
 * parameters were changed. */
uint8_t rec_console_poll(rec_console *c, rec_params *p, rec_state *st, const rec_console_io *io);

/* 1 while an answer is in progress or a command line waits. */
uint8_t rec_console_busy(const rec_console *c);

#define REC_CONSOLE_MIN_ROOM 16 /* free TX bytes before a line is (re)started */

/* Index of a parameter by name, -1 if unknown. */
int16_t rec_param_index(const char *name);


#ifdef __cplusplus
}
#endif

#endif
