/* Parameters in EEPROM, safe against a reset or power loss during a save: two banks (A at
 * REC_EE_BANK_A, B at REC_EE_BANK_B), each {rec_ee_header, rec_params, Fletcher-16 (as
 * rec_params_to_ee), seq, ~seq}. A save writes the bank not in use, one byte at a time
 * without waiting (rec_ee_next): first its magic is erased, then the body, then the magic
 * last; loading takes the valid bank with the newer sequence number. See firmware/README.md. */
#ifndef REC_EE_H
#define REC_EE_H

#include <stdint.h>

#include "recovery.h"

#ifdef __cplusplus
extern "C" {
#endif

#define REC_EE_BANK_A 0U
#define REC_EE_BANK_B 256U
#define REC_EE_BANK_LEN ((uint16_t)(sizeof(rec_ee_header) + sizeof(rec_params) + 4U))

/* Bank in use and the save in progress. */
typedef struct {
    uint8_t bank;   /* bank loaded or last saved: 0 = A, 1 = B, 0xFF = none */
    uint8_t seq;    /* its sequence number */
    uint8_t saving; /* a save is in progress */
    uint8_t i;      /* next byte of the save (write order, not address order) */
    uint16_t sum;   /* rec_params_to_ee checksum of the set being saved */
    uint8_t aborted; /* the last save was abandoned (rec_ee_load during it) */
} rec_ee;

/* Reads n EEPROM bytes at addr into dst (the HAL's rec_hal_eeprom_read). */
typedef void (*rec_ee_read_fn)(void *dst, uint16_t addr, uint16_t n);

/* Loads the newest valid bank into *p (defaults if none); returns REC_EE_OK or the reason
 * of the newest bank (REC_EE_BLANK when neither holds a record) for rec_note_ee. A save in
 * progress is abandoned (aborted = 1; its bank stays invalid). */
uint8_t rec_ee_load(rec_ee *e, rec_params *p, rec_ee_read_fn rd);

/* Starts a save of *p into the other bank (aborts one in progress). */
void rec_ee_begin(rec_ee *e, const rec_params *p);

/* Next byte of the save in progress: 1 with *addr and *v to write (*p must not change until
 * the save ends), 0 when there is none (done: the bank becomes the one in use). */
uint8_t rec_ee_next(rec_ee *e, const rec_params *p, uint16_t *addr, uint8_t *v);

#ifdef __cplusplus
}
#endif

#endif
