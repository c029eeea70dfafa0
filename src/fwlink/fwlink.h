/* chutesim firmware-in-the-loop link: one pin-level interface for SIL and PIL.
 *
 * The simulator sees the recovery firmware only through its pins (ARCHITECTURE.md):
 * ADC millivolts on A0..A3 and A6, GPS NMEA bytes into D0 (UART0 RX, 9600 baud), the operator's RC
 * pulse on D2, and reads back the relay level on D7, the servo pulse width on D9 and the LED
 * on D13. Both kinds present exactly this interface:
 *  - CS_FW_SIL: the portable core (rec_core) called every REC_LOOP_MS of simulated time with
 *    the ADC counts the ATmega328P would convert (10 bit, 5 V AVcc reference,
 *    counts = floor(mv * 1024 / 5000) clamped to 0..1023), UART bytes fed at their 9600-baud
 *    byte times, and the RC pulse width as rec_inputs.rc_pulse_us.
 *  - CS_FW_PIL: simavr runs the AVR image (build/firmware/recovery.elf) in lockstep: mV into
 *    the ADC IRQs, bytes into UART0 (flow control + byte time), a real 50 Hz pulse train on
 *    D2, relay from D7 pin changes, servo pulse width measured from D9 (PB1) edges in cycles.
 *    The trigger name and event log are read from the firmware's own RAM (ELF symbol
 *    `state`, AVR struct layout).
 * Both firmware clocks start at 0 at t = 0; a single cs_fw is not thread safe. */
#ifndef CS_FWLINK_H
#define CS_FWLINK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cs_fw cs_fw; /* opaque */

typedef enum { CS_FW_SIL = 0, CS_FW_PIL = 1 } cs_fw_kind;

/* One entry of the firmware's own event log (names from rec_state_name / rec_cause_name). */
typedef struct {
    uint32_t time_ms;  /* firmware millisecond clock of the update that logged it */
    int from, to;      /* rec_state_id before / after (equal for non-transition events) */
    int cause;         /* rec_cause */
    const char *from_name, *to_name, *cause_name; /* static strings */
    double t_s;        /* simulated time of the event: time_ms plus the start of the firmware
                          clock it was logged on (the clock restarts at 0 after cs_fw_reset) */
} cs_fw_event;

/* Creates a firmware instance with all pins idle (ADC 0 mV, no UART bytes, no RC pulse).
 * elf_path is used by PIL only (NULL: build/firmware/recovery.elf relative to the working
 * directory, or $CHUTESIM_FW_ELF). Returns NULL with a message in err on failure. */
cs_fw *cs_fw_create(cs_fw_kind kind, const char *elf_path, char *err, size_t errsz);

/* Sets one firmware parameter (rec_params.def name) before the firmware runs (simulated time
 * 0): SIL uses it directly, PIL writes the versioned EEPROM image the AVR main loads (as the
 * console's `save` would). The whole set is checked like the firmware does (ranges and
 * combinations). Returns 0, or -1 with a message in err (unknown name, out of range, invalid
 * combination, or the firmware has already run). */
int cs_fw_set_param(cs_fw *fw, const char *name, long value, char *err, size_t errsz);

/* Resets the MCU now with the reset-cause bits `mcusr` (REC_RST_*: 0x02 external, 0x04
 * brown-out, 0x08 watchdog): RAM outside .bss/.data survives (the firmware's .noinit state),
 * I/O registers and the millisecond clock restart, the pins float until the firmware drives
 * them again (~1.35 ms). PIL: avr_reset in simavr; SIL: the same sequence as the AVR main on
 * the core. Returns 0, -1 if mcusr is 0 or not a reset cause. */
int cs_fw_reset(cs_fw *fw, unsigned mcusr);

/* Pin voltage on A0..A3 and A6 (recovery battery) in mV (channels 0..7 accepted; held until
 * changed; sampled by the firmware's ADC). */
void cs_fw_set_adc_mv(cs_fw *fw, int channel, double mv);

/* Queues bytes for D0 (UART0 RX); they are delivered one per 9600-baud byte time
 * (10 bits = 1.0417 ms), starting no earlier than the current simulated time. */
void cs_fw_uart_rx(cs_fw *fw, const uint8_t *bytes, size_t n);

/* Operator's RC channel pulse width on D2, us (<= 0: no pulses; 50 Hz frames). */
void cs_fw_set_rc_pulse_us(cs_fw *fw, double us);

/* Arming input on D4 (pull-up, active low): active = 1 drives the pin to 0 V (the
 * autopilot's armed output, or the arming plug, shorts it), 0 leaves it open (pulled high:
 * disarmed). Held until changed; the firmware debounces it (rec_params.arm_in_ms). */
void cs_fw_set_arm_input(cs_fw *fw, int active);

/* Runs the firmware up to simulated time t_s (monotonic; earlier times are a no-op).
 * Returns 0 on success, -1 if the firmware crashed / stopped (PIL). */
int cs_fw_advance_to(cs_fw *fw, double t_s);

/* Pin outputs: D7 relay level (1 = motors cut), D9 servo pulse width in us (last complete
 * pulse; the closed width before the first), D13 LED level. Any pointer may be NULL. */
void cs_fw_read_outputs(const cs_fw *fw, int *relay, double *servo_pulse_us, int *led);

/* The first trigger: "battery"|"freefall"|"geofence"|"operator"|"gps_loss"|"none". */
const char *cs_fw_trigger(const cs_fw *fw);

/* Copies up to max events (oldest first) of the firmware's event ring; returns the number
 * stored in the ring (may exceed max). */
int cs_fw_events(const cs_fw *fw, cs_fw_event *out, int max);

/* Simulated MCU time run so far, s. */
double cs_fw_mcu_seconds(const cs_fw *fw);

/* "sil" or "pil". */
const char *cs_fw_kind_name(const cs_fw *fw);

void cs_fw_destroy(cs_fw *fw);

/* ADC conversion of the ATmega328P with a 5 V reference: floor(mv * 1024 / 5000) in 0..1023. */
uint16_t cs_fw_adc_counts(double mv);

/* --- PIL only (simavr): measurements and test access. The bootloader is set by the
 * environment: CHUTESIM_FW_BOOTLOADER=image.hex puts that image into flash at its address with
 * BOOTRST (reset and watchdog reset start it; with it, a cs_fw_reset with 0x08 runs the
 * watchdog timeout as the chip does: interrupt, reset 16 ms later, bootloader). --- */

/* Figures the AVR main keeps in RAM (rec_stats) and the painted stack. */
typedef struct {
    double loop_busy_max_us;   /* longest loop body (ADC sampling to watchdog kick) */
    double loop_period_max_us; /* longest interval between two loop starts */
    double service_max_us;     /* longest console / EEPROM service between loops */
    unsigned loops;            /* loops run (saturates at 65535) */
    unsigned stack_peak_bytes; /* stack high-water mark (painted bytes overwritten) */
    unsigned stack_free_bytes; /* painted bytes never reached */
    int canary_ok;             /* the stack canary above .noinit is intact */
} cs_fw_pil_stat;

/* Fills *out; -1 for SIL or an image without rec_stats / __heap_start. */
int cs_fw_pil_stats(const cs_fw *fw, cs_fw_pil_stat *out);

/* Copies n bytes of the firmware's RAM at ELF symbol `symbol` (e.g. "params"); 0 or -1. */
int cs_fw_pil_read_ram(const cs_fw *fw, const char *symbol, void *dst, size_t n);

/* Overwrites n bytes of the firmware's RAM at symbol + offset (fault injection); 0 or -1. */
int cs_fw_pil_write_ram(cs_fw *fw, const char *symbol, size_t offset, const void *src, size_t n);

/* Moves up to max bytes the firmware sent on UART0 TX (console answers) into buf. */
size_t cs_fw_pil_uart_tx(cs_fw *fw, char *buf, size_t max);

/* Start address of the bootloader in flash, 0 without one. */
uint32_t cs_fw_pil_bootloader(const cs_fw *fw);

#ifdef __cplusplus
}
#endif

#endif
