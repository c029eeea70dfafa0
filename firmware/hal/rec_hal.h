/* Hardware abstraction of the recovery board (Arduino Nano, ATmega328P @ 16 MHz).
 * Pin map (CONTRACT.md): A0 battery/4, A1..A3 accelerometer X/Y/Z, D0 GPS RX 9600 baud,
 * D2 RC pulse (INT0), D7 relay (active high), D9 servo (OC1A, 50 Hz), D13 LED. */
#ifndef REC_HAL_H
#define REC_HAL_H

#include <stdint.h>

/* An RC pulse older than this is reported as 0 (no pulse), ms. */
#define REC_HAL_RC_TIMEOUT_MS 100

/* ADC channel of the recovery battery divider (A6: analog-only pin of the Nano). */
#define REC_HAL_ADC_RBAT 6

/* Sets up Timer0 (1 kHz millisecond tick), ADC, UART0 (RX interrupt, TX polled), Timer1
 * servo PWM, INT0 pulse capture, relay and LED outputs (relay at `relay`, servo at servo_us:
 * after a reset in flight both are re-asserted before interrupts start), and enables
 * interrupts. Does not touch the watchdog. */
void rec_hal_init(uint16_t servo_us, uint8_t relay);

/* Reset cause (MCUSR bits: 1 power-on, 2 external, 4 brown-out, 8 watchdog) as read before
 * MCUSR was cleared at start-up. */
uint8_t rec_hal_reset_flags(void);

/* Count of the internal 1.1 V bandgap against the AVcc reference (for AVcc = 1.1 V * 1024 /
 * count); 0 if not measurable. */
uint16_t rec_hal_adc_bandgap(void);

/* Sends one byte on UART0 TX (9600 baud, polled; kicks the watchdog while waiting). */
void rec_hal_uart_putc(char c);

/* Writes n bytes to EEPROM at addr (only bytes that differ). */
void rec_hal_eeprom_write(uint16_t addr, const void *src, uint16_t n);

/* Milliseconds since rec_hal_init (wraps at 2^32). */
uint32_t rec_hal_millis(void);

/* One 10-bit conversion of channel ch (0..3 = A0..A3), AVcc reference, counts. */
uint16_t rec_hal_adc_read(uint8_t ch);

/* Next received GPS byte from the UART0 ring buffer, or -1 if it is empty (never blocks). */
int16_t rec_hal_uart_getc(void);

/* Last RC pulse width on D2, us; 0 if none within REC_HAL_RC_TIMEOUT_MS of now_ms. */
uint16_t rec_hal_rc_pulse_us(uint32_t now_ms);

/* D4 arming input (internal pull-up, active low): 1 when the autopilot's armed output or the
 * arming plug pulls it to ground, 0 when open (disarmed; a broken wire reads disarmed). */
uint8_t rec_hal_arm_input(void);

/* D7 relay: 1 = energised (motors cut). */
void rec_hal_set_relay(uint8_t on);

/* D9 servo pulse width, us (clamped 500..2500), applied at the next 20 ms frame. */
void rec_hal_set_servo_us(uint16_t us);

/* D13 LED: 1 = on. */
void rec_hal_set_led(uint8_t on);

/* Reads n bytes of EEPROM from addr into dst. */
void rec_hal_eeprom_read(void *dst, uint16_t addr, uint16_t n);

/* Watchdog: enable (about 250 ms) and kick. */
void rec_hal_watchdog_enable(void);
void rec_hal_watchdog_kick(void);

/* Idle until the next interrupt (millisecond tick or UART byte). */
void rec_hal_idle(void);

#endif
