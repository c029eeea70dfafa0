/* Recovery firmware main for the ATmega328P: a plain fixed-rate loop (REC_LOOP_MS from the
 * Timer0 millisecond clock) around the portable core. No blocking wait on the UART: runs
 * the same with or without a GPS. */
#include "rec_hal.h"
#include "recovery.h"

#include <avr/io.h>
#include <avr/wdt.h>

#if defined(__has_include)
#if __has_include(<avr_mcu_section.h>)
#include <avr_mcu_section.h>
AVR_MCU(F_CPU, "atmega328p");       /* tells simavr the chip and clock */
AVR_MCU_VOLTAGES(5000, 5000, 5000); /* Vcc, AVcc, Aref in mV: ADC IRQs need AVcc */
#endif
#endif

/* EEPROM layout: magic, rec_params, checksum (Fletcher-16 of the fields). */
#define REC_EE_MAGIC 0x5243U /* "RC" */
#define REC_EE_ADDR 0U

static rec_params params;
static rec_state state;

/* The watchdog survives a reset on this chip: turn it off before anything else. */
void rec_wdt_off_early(void) __attribute__((naked, used, section(".init3")));
void rec_wdt_off_early(void)
{
    MCUSR = 0;
    wdt_disable();
}

/* Parameters from EEPROM when the magic, checksum and ranges are good, else defaults. */
static void load_params(rec_params *p)
{
    uint16_t magic = 0, sum = 0;
    rec_hal_eeprom_read(&magic, REC_EE_ADDR, sizeof magic);
    rec_hal_eeprom_read(p, REC_EE_ADDR + sizeof magic, sizeof *p);
    rec_hal_eeprom_read(&sum, REC_EE_ADDR + sizeof magic + sizeof *p, sizeof sum);
    if (magic != REC_EE_MAGIC || sum != rec_params_checksum(p) || rec_params_validate(p) != -1)
        rec_params_default(p);
}

int main(void)
{
    rec_inputs in;
    rec_outputs out;
    uint32_t next;
    uint8_t ch;
    int16_t c;

    load_params(&params);
    rec_hal_init(params.servo_closed_us);
    rec_init(&params, &state);
    rec_hal_watchdog_enable();
    next = rec_hal_millis();
    for (;;) {
        while ((c = rec_hal_uart_getc()) >= 0)
            rec_gps_feed_byte(&state, (uint8_t)c);
        in.now_ms = rec_hal_millis();
        if ((int32_t)(in.now_ms - next) < 0) {
            rec_hal_idle();
            continue;
        }
        next += REC_LOOP_MS;
        if ((int32_t)(in.now_ms - next) >= 0) /* overran a whole period: resynchronise */
            next = in.now_ms + REC_LOOP_MS;
        for (ch = 0; ch < 4; ch++)
            in.adc[ch] = rec_hal_adc_read(ch);
        in.rc_pulse_us = rec_hal_rc_pulse_us(in.now_ms);
        rec_update(&params, &state, &in, &out);
        rec_hal_set_relay(out.relay);
        rec_hal_set_servo_us(out.servo_pulse_us);
        rec_hal_set_led(out.led);
        rec_hal_watchdog_kick();
    }
}
