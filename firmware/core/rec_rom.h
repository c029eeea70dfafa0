/* Constant tables and strings in flash on the AVR (PROGMEM), plain memory on the host.
 * Strings returned by rec_state_name, rec_cause_name, rec_trigger_name and rec_params_error
 * are REC_ROM strings: on the AVR read them with rec_rom_byte. */
#ifndef REC_ROM_H
#define REC_ROM_H

#include <stdint.h>

#ifdef __AVR__
#include <avr/pgmspace.h>
#define REC_ROM PROGMEM
#define REC_STR(s) PSTR(s)
#define rec_rom_byte(a) ((char)pgm_read_byte(a))
#define rec_rom_u8(a) ((uint8_t)pgm_read_byte(a))
#define rec_rom_u16(a) ((uint16_t)pgm_read_word(a))
#else
#define REC_ROM
#define REC_STR(s) (s)
#define rec_rom_byte(a) (*(a))
#define rec_rom_u8(a) (*(a))
#define rec_rom_u16(a) (*(a))
#endif

/* Start of the i-th string of a table of NUL-terminated strings ("a\0b\0c"). */
static inline const char *rec_rom_str(const char *t, uint8_t i)
{
    while (i) {
        if (!rec_rom_byte(t)) i--;
        t++;
    }
    return t;
}

#endif
