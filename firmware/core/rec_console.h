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
    void (*tx)(void *ctx, char c);                   /* one byte out (blocking is fine) */
    uint8_t (*ee_write)(void *ctx, const rec_params *p); /* store *p with header and sum; 1 = ok */
    void *ctx;
} rec_console_io;

typedef struct {
    char line[REC_CONSOLE_LINE];
    uint8_t len;
    uint8_t skip; /* the current line is NMEA ('$') or over-long: ignored */
} rec_console;

void rec_console_init(rec_console *c);

/* Feeds one received byte; on CR or LF runs the command line:
 *   help | list | get NAME | set NAME VALUE | save | defaults | log | status | cal
 * Every command is refused unless the state is BOOT or DISARMED (output blocks the loop). */
void rec_console_feed(rec_console *c, rec_params *p, rec_state *st, uint8_t byte,
                      const rec_console_io *io);

/* Index of a parameter by name, -1 if unknown. */
int16_t rec_param_index(const char *name);


#ifdef __cplusplus
}
#endif

#endif
