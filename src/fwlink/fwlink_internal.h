/* Private to src/fwlink: the common state of SIL and PIL and the PIL back end. */
#ifndef CS_FWLINK_INTERNAL_H
#define CS_FWLINK_INTERNAL_H

#include "fwlink.h"
#include "recovery.h"

#define CS_FW_BAUD 9600.0
#define CS_FW_BYTE_S (10.0 / CS_FW_BAUD) /* 8N1: start + 8 data + stop bits */
#define CS_FW_RC_FRAME_S 0.020  /* RC receiver frame (50 Hz) */
#define CS_FW_RC_PHASE_S 0.0005 /* first RC frame starts 0.5 ms after power-on (SIL and PIL) */
#define CS_FW_SERVO_FRAME_S 0.020  /* Timer1 servo frame (50 Hz) */
#define CS_FW_CLOCK_START_S 0.00135 /* the AVR's ms clock starts 1.35 ms after power-on (rec_hal_init after the EEPROM check and reset-state restore; measured in PIL) */
#define CS_FW_SERVO_PHASE_S 0.00135 /* Timer1 starts 1.35 ms after power-on (measured in PIL: EEPROM image check and reset-state restore run first) */
#define CS_FW_RC_TIMEOUT_S 0.100   /* REC_HAL_RC_TIMEOUT_MS */

typedef struct {
    uint8_t b;
    double t_s; /* time the byte's stop bit ends on the line */
} cs_fw_byte;

typedef struct cs_fw_pil cs_fw_pil;

struct cs_fw {
    cs_fw_kind kind;
    double t_s;        /* simulated time reached */
    double adc_mv[4];  /* pin voltages A0..A3 */
    double rc_us;      /* operator pulse width, <= 0 none */
    cs_fw_byte *q;     /* UART RX queue (ring) */
    size_t q_head, q_len, q_cap;
    double line_free_s; /* end of the last queued byte on the line */
    /* SIL */
    rec_params p;
    rec_state st;
    rec_outputs out;
    uint64_t next_loop_ms;
    double rc_frame_s;     /* next RC frame start on D2 */
    double rc_pend_end_s;  /* end of the pulse in progress (< 0: none) */
    double rc_pend_us;     /* its width */
    double rc_meas_us;     /* last complete pulse, as the HAL captured it */
    double rc_meas_end_s;  /* time it ended (< 0: never) */
    double servo_pin_us;   /* servo width on the D9 pin (SIL: applied at frame starts) */
    double servo_cmd_us;   /* width the firmware last commanded */
    double servo_frame_s;  /* next servo PWM frame start (BOTTOM of Timer1) */
    /* PIL */
    cs_fw_pil *pil;
};

/* UART queue helpers (fwlink.c). */
int cs_fw_q_peek(const cs_fw *fw, cs_fw_byte *b);
void cs_fw_q_pop(cs_fw *fw);

/* PIL back end (fwlink_pil.c). */
cs_fw_pil *cs_fw_pil_create(cs_fw *fw, const char *elf_path, char *err, size_t errsz);
void cs_fw_pil_destroy(cs_fw_pil *pil);
void cs_fw_pil_set_adc(cs_fw_pil *pil, int ch, double mv);
void cs_fw_pil_uart_kick(cs_fw_pil *pil);
int cs_fw_pil_advance(cs_fw_pil *pil, double t_s);
void cs_fw_pil_outputs(const cs_fw_pil *pil, int *relay, double *servo_us, int *led);
double cs_fw_pil_seconds(const cs_fw_pil *pil);
/* Copies the firmware's rec_state fields that the link reports out of AVR RAM. */
int cs_fw_pil_first_cause(const cs_fw_pil *pil);
int cs_fw_pil_events(const cs_fw_pil *pil, cs_fw_event *out, int max);

#include "fwlink_layout_decl.h"

#endif
