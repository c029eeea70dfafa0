/* Recovery firmware main for the ATmega328P: a plain fixed-rate loop (REC_LOOP_MS from the
 * Timer0 millisecond clock) around the portable core. No blocking wait on the UART: runs
 * the same with or without a GPS. Lines on the same UART that are not NMEA are console
 * commands (firmware/README.md). */
#include "rec_console.h"
#include "rec_hal.h"
#include "recovery.h"

#include <avr/io.h>

#if defined(__has_include)
#if __has_include(<avr_mcu_section.h>)
#include <avr_mcu_section.h>
AVR_MCU(F_CPU, "atmega328p");       /* tells simavr the chip and clock */
AVR_MCU_VOLTAGES(5000, 5000, 5000); /* Vcc, AVcc, Aref in mV: ADC IRQs need AVcc */
#endif
#endif

/* Fuses for flashing with an ISP programmer (avrdude -U efuse:w:0xFC:m ...): brown-out at
 * 4.3 V (BODLEVEL = 100; 16 MHz needs more than the board's default 2.7 V), Nano bootloader
 * high fuse, external crystal. The Arduino bootloader cannot write fuses: see README. */
FUSES = {.low = 0xFF, .high = 0xDA, .extended = 0xFC};

static rec_params params;
static rec_state state;
static rec_console console;
/* Survives a reset (not cleared by the C start-up): magic + checksum decide if valid. */
static rec_keep keep __attribute__((section(".noinit")));

static void con_tx(void *ctx, char c)
{
    (void)ctx;
    rec_hal_uart_putc(c);
}

static uint8_t con_save(void *ctx, const rec_params *p)
{
    rec_ee_header h;
    uint16_t sum;
    (void)ctx;
    rec_params_to_ee(p, &h, &sum);
    rec_hal_eeprom_write(0, &h, sizeof h);
    rec_hal_eeprom_write(REC_EE_PARAMS_ADDR, p, sizeof *p);
    rec_hal_eeprom_write(REC_EE_SUM_ADDR, &sum, sizeof sum);
    return 1;
}

static const rec_console_io con_io = {con_tx, con_save, 0};

int main(void)
{
    rec_ee_header h;
    rec_inputs in;
    rec_outputs out;
    uint32_t next;
    uint16_t sum = 0;
    uint8_t ch, ee;
    int16_t c;

    /* parameters: versioned EEPROM image, defaults (logged, LED code 3) when invalid */
    rec_hal_eeprom_read(&h, 0, sizeof h);
    rec_hal_eeprom_read(&params, REC_EE_PARAMS_ADDR, sizeof params);
    rec_hal_eeprom_read(&sum, REC_EE_SUM_ADDR, sizeof sum);
    ee = rec_params_from_ee(&params, &h, sum);
    rec_init(&params, &state);
    /* a reset in flight: state, relay and servo back before the first loop */
    rec_keep_restore(&params, &state, &keep, rec_hal_reset_flags(), 0);
    rec_note_ee(&state, 0, ee);
    rec_outputs_now(&params, &state, &out);
    rec_hal_init(out.servo_pulse_us, out.relay);
    rec_console_init(&console);
    rec_hal_watchdog_enable();
    next = rec_hal_millis();
    for (;;) {
        while ((c = rec_hal_uart_getc()) >= 0) {
            rec_gps_feed_byte(&state, (uint8_t)c);
            rec_console_feed(&console, &params, &state, (uint8_t)c, &con_io);
        }
        in.now_ms = rec_hal_millis();
        if ((int32_t)(in.now_ms - next) < 0) {
            rec_hal_idle();
            continue;
        }
        next += REC_LOOP_MS;
        if ((int32_t)(in.now_ms - next) >= 0) /* overran a whole period: resynchronise */
            next = in.now_ms + REC_LOOP_MS;
        for (ch = 0; ch < 4; ch++) /* A0..A3 first: their sampling instants as before */
            in.adc[ch] = rec_hal_adc_read(ch);
        /* A6: the recovery battery, converted only when monitored (104 us) */
        in.adc_rbat = params.rbat_enable ? rec_hal_adc_read(REC_HAL_ADC_RBAT) : 0U;
        in.adc_bg = rec_hal_adc_bandgap();
        in.rc_pulse_us = rec_hal_rc_pulse_us(in.now_ms);
        in.arm_in = rec_hal_arm_input();
        rec_update(&params, &state, &in, &out);
        rec_hal_set_relay(out.relay);
        rec_hal_set_servo_us(out.servo_pulse_us);
        rec_hal_set_led(out.led);
        rec_keep_save(&state, &keep);
        rec_hal_watchdog_kick();
    }
}
