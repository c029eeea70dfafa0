/* ATmega328P implementation of rec_hal.h (register level, no Arduino core). */
#include "rec_hal.h"

#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#define UART_RING 64  /* power of two; 9600 baud = 960 B/s, drained every loop */
#define TX_RING 64    /* power of two; refilled by the console at every wake-up (1 kHz) */
#define WDT_MARK 0x57A9U /* .noinit marker written by the watchdog interrupt */
#define T1_TOP 39999U /* 16 MHz / 8 / 40000 = 50 Hz, 0.5 us per tick */

static volatile uint32_t ms_ticks;
static volatile uint8_t uart_buf[UART_RING];
static volatile uint8_t uart_head, uart_tail;
static volatile uint8_t tx_buf[TX_RING];
static volatile uint8_t tx_head, tx_tail;
static volatile uint32_t rc_rise_us;
static volatile uint16_t rc_width_us;
static volatile uint8_t rc_have_rise, rc_seen;
static volatile uint32_t rc_last_ms;
static uint16_t servo_ticks; /* value last written to OCR1A */
static uint8_t relay_last;   /* level last written to D7 */

/* Timer0 compare A: 1 kHz millisecond clock. */
ISR(TIMER0_COMPA_vect)
{
    ms_ticks++;
}

/* UART0 receive: push into the ring, drop the byte when full. */
ISR(USART_RX_vect)
{
    uint8_t c = UDR0;
    uint8_t next = (uint8_t)((uart_head + 1U) & (UART_RING - 1U));
    if (next != uart_tail) {
        uart_buf[uart_head] = c;
        uart_head = next;
    }
}

/* UART0 data register empty: next byte of the TX ring, the interrupt off when it is empty. */
ISR(USART_UDRE_vect)
{
    uint8_t t = tx_tail;
    if (t == tx_head) {
        UCSR0B &= (uint8_t) ~(1 << UDRIE0);
        return;
    }
    UDR0 = tx_buf[t];
    tx_tail = (uint8_t)((t + 1U) & (TX_RING - 1U));
}

/* ADC conversion complete: only wakes the CPU from idle sleep (rec_hal_adc_read). */
EMPTY_INTERRUPT(ADC_vect);

/* Microseconds from the Timer0 millisecond clock (4 us resolution); call with interrupts
 * off. A pending compare flag with a small count means the tick ISR has not run yet. */
static uint32_t micros_locked(void)
{
    uint8_t t = TCNT0;
    uint32_t m = ms_ticks;
    if ((TIFR0 & (1 << OCF0A)) && t < 125U) m++;
    return m * 1000UL + (uint32_t)t * 4U;
}

/* INT0 (D2): alternates between rising and falling edge sensing (no pin read, so the
 * edge is known even if the ISR is late); width from the Timer0 microsecond clock, so
 * Timer1 is left alone for the servo PWM. */
ISR(INT0_vect)
{
    uint32_t t = micros_locked();
    uint8_t rising = (EICRA & (1 << ISC00)) != 0;
    EIMSK &= (uint8_t) ~(1 << INT0); /* datasheet: change ISC with INT0 off, clear INTF0 */
    if (rising) {
        rc_rise_us = t;
        rc_have_rise = 1;
        EICRA = (1 << ISC01); /* next: falling edge */
    } else {
        uint32_t d = t - rc_rise_us;
        if (rc_have_rise && d < 20000UL) {
            rc_width_us = (uint16_t)d;
            rc_last_ms = ms_ticks;
            rc_seen = 1;
        }
        rc_have_rise = 0;
        EICRA = (1 << ISC01) | (1 << ISC00); /* next: rising edge */
    }
    EIFR = (1 << INTF0);
    EIMSK |= (1 << INT0);
}

/* Reset cause. A bootloader may clear MCUSR before it starts the application: Optiboot 6 and
 * later hand the flags over in r2 (saved in .init0, before the C start-up touches the
 * registers); Optiboot 4.4 (the Arduino / Debian image) passes nothing, so a watchdog
 * timeout is also recorded by the watchdog interrupt itself in a .noinit marker. */
static uint8_t boot_r2 __attribute__((section(".noinit")));
static uint8_t mcusr_copy __attribute__((section(".noinit")));
static uint16_t wdt_mark __attribute__((section(".noinit")));
extern uint8_t __heap_start; /* first byte after .noinit: the stack canary, then the stack */

void rec_boot_r2(void) __attribute__((naked, used, section(".init0")));
void rec_boot_r2(void)
{
    __asm__ __volatile__("sts %0, r2" : "=m"(boot_r2));
}

/* .init3 (stack pointer set, RAM not yet initialised): MCUSR, the hand-over, the marker;
 * the watchdog off (it stays on after a watchdog reset); the canary and the stack paint. */
void rec_wdt_off_early(void) __attribute__((naked, used, section(".init3")));
void rec_wdt_off_early(void)
{
    uint8_t m = MCUSR, *p;
    MCUSR = 0;
    wdt_disable();
    if (!m) {
        uint8_t major = pgm_read_byte(0x7FFFU); /* Optiboot version word, major (0xFF: none) */
        if (major >= 6U && major != 0xFFU) m = boot_r2;
        if (wdt_mark == WDT_MARK) m |= (1 << WDRF);
    }
    wdt_mark = 0;
    mcusr_copy = (uint8_t)(m & 0x0FU);
    p = &__heap_start;
    p[0] = 'R';
    p[1] = 'E';
    p[2] = 'C';
    p[3] = '!';
    for (p += REC_HAL_CANARY_LEN; p < (uint8_t *)SP - 1; p++) /* paint for the high-water mark */
        *p = REC_HAL_STACK_PAINT;
}

uint8_t rec_hal_reset_flags(void)
{
    return mcusr_copy;
}

uint8_t rec_hal_canary_ok(void)
{
    const uint8_t *p = &__heap_start;
    return p[0] == 'R' && p[1] == 'E' && p[2] == 'C' && p[3] == '!';
}

/* Watchdog timeout (interrupt and reset mode): leave the marker, then reset within 16 ms. */
ISR(WDT_vect, ISR_NAKED)
{
    __asm__ __volatile__("clr __zero_reg__");
    wdt_mark = WDT_MARK;
    WDTCSR = (1 << WDCE) | (1 << WDE);
    WDTCSR = (1 << WDE); /* reset only, 16 ms */
    wdt_reset();         /* restart the count at the new period (simavr 1.6 needs it too) */
    for (;;) {
    }
}

/* Timer1 count for a pulse width: 0 = no pulses, else clamped to 500..2500 us. */
static uint16_t servo_count(uint16_t us)
{
    if (!us) return 0;
    if (us < 500U) us = 500U;
    if (us > 2500U) us = 2500U;
    return (uint16_t)(us * 2U);
}

void rec_hal_init(uint16_t servo_us, uint8_t relay)
{
    cli();
    /* outputs: relay D7 (PD7) as saved, LED D13 (PB5), servo D9 (PB1) */
    relay_last = relay ? 1U : 0U;
    if (relay)
        PORTD |= (1 << PD7);
    else
        PORTD &= (uint8_t) ~(1 << PD7);
    DDRD |= (1 << PD7);
    DDRB |= (1 << PB5) | (1 << PB1);
    /* D2 input with pull-up off (receiver drives it) */
    DDRD &= (uint8_t) ~(1 << PD2);
    /* D4 arming input with the internal pull-up: open = high = disarmed */
    DDRD &= (uint8_t) ~(1 << PD4);
    PORTD |= (1 << PD4);

    /* Timer0: CTC, /64, OCR0A = 249 -> 1 kHz */
    TCCR0A = (1 << WGM01);
    TCCR0B = (1 << CS01) | (1 << CS00);
    OCR0A = 249;
    TIMSK0 = (1 << OCIE0A);

    /* Timer1: fast PWM mode 14 (TOP = ICR1), /8, non-inverting OC1A; TOP and compare are
     * written before the clock is started */
    TCCR1B = 0;
    ICR1 = T1_TOP;
    servo_ticks = servo_count(servo_us);
    OCR1A = servo_ticks; /* rec_hal_set_servo_us writes on change only */
    TCNT1 = 0;
    TCCR1A = servo_ticks ? (uint8_t)((1 << COM1A1) | (1 << WGM11)) : (uint8_t)(1 << WGM11);
    TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11);

    /* ADC: AVcc reference, /128 (125 kHz), A0..A3 digital inputs disabled */
    ADMUX = (1 << REFS0);
    ADCSRA = (1 << ADEN) | (1 << ADPS2) | (1 << ADPS1) | (1 << ADPS0);
    DIDR0 = (1 << ADC0D) | (1 << ADC1D) | (1 << ADC2D) | (1 << ADC3D);

    /* UART0: 9600 8N1, double speed (UBRR = 207, error 0.2 %), receive interrupt */
    UCSR0A = (1 << U2X0);
    UBRR0 = 207;
    UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
    UCSR0B = (1 << RXEN0) | (1 << RXCIE0) | (1 << TXEN0);

    /* INT0 on the rising edge first */
    EICRA = (1 << ISC01) | (1 << ISC00);
    EIFR = (1 << INTF0);
    EIMSK = (1 << INT0);
    sei();
}

uint32_t rec_hal_millis(void)
{
    uint32_t t;
    uint8_t s = SREG;
    cli();
    t = ms_ticks;
    SREG = s;
    return t;
}

/* One conversion, the CPU idle until it completes (13 ADC clocks = 104 us; the ADC interrupt
 * or the millisecond tick wakes it; sei + sleep cannot miss the interrupt). */
static uint16_t adc_convert(void)
{
    ADCSRA |= (1 << ADSC) | (1 << ADIE);
    set_sleep_mode(SLEEP_MODE_IDLE);
    for (;;) {
        cli();
        if (!(ADCSRA & (1 << ADSC))) break;
        sleep_enable();
        sei();
        sleep_cpu();
        sleep_disable();
    }
    sei();
    return ADC;
}

uint16_t rec_hal_adc_read(uint8_t ch)
{
    ADMUX = (uint8_t)((1 << REFS0) | (ch & 0x07U));
    return adc_convert();
}

int16_t rec_hal_uart_getc(void)
{
    uint8_t c;
    if (uart_tail == uart_head) return -1;
    c = uart_buf[uart_tail];
    uart_tail = (uint8_t)((uart_tail + 1U) & (UART_RING - 1U));
    return c;
}

uint8_t rec_hal_uart_avail(void)
{
    return uart_tail != uart_head;
}

uint8_t rec_hal_arm_input(void)
{
    return (PIND & (1 << PD4)) ? 0U : 1U;
}

uint16_t rec_hal_rc_pulse_us(uint32_t now_ms)
{
    uint16_t w;
    uint32_t last;
    uint8_t seen, s = SREG;
    cli();
    w = rc_width_us;
    last = rc_last_ms;
    seen = rc_seen;
    SREG = s;
    if (!seen || (uint32_t)(now_ms - last) > REC_HAL_RC_TIMEOUT_MS) return 0;
    return w;
}

/* Port writes on change only: fewer read-modify-writes of PORTB/PORTD, which also keeps
 * simavr (1.6) from re-raising the OC1A pin from the PORTB latch on every LED write. */
void rec_hal_set_relay(uint8_t on)
{
    uint8_t last = relay_last;
    on = on ? 1U : 0U;
    if (on == last) return;
    relay_last = on;
    if (on)
        PORTD |= (1 << PD7);
    else
        PORTD &= (uint8_t) ~(1 << PD7);
}

void rec_hal_set_servo_us(uint16_t us)
{
    uint16_t ticks = servo_count(us);
    uint8_t s = SREG;
    if (ticks == servo_ticks)
        return; /* write on change only (OCR1A is double-buffered to BOTTOM anyway) */
    servo_ticks = ticks;
    cli(); /* 16-bit register write uses the shared TEMP register */
    if (!ticks) {
        TCCR1A = (1 << WGM11); /* OC1A disconnected: D9 stays low (PORTB1 = 0), Timer1 runs on */
        SREG = s;
        return;
    }
    OCR1A = ticks;
    TCCR1A = (1 << COM1A1) | (1 << WGM11);
    /* Pausing the Timer1 clock for a few cycles is harmless on the chip (TCNT1 holds, the
     * frame is a few cycles longer, once per change); simavr 1.6 only recomputes its OC1A
     * compare when the clock is (re)started, so this makes the simulated D9 waveform follow
     * OCR1A in PIL. */
    {
        uint8_t b = TCCR1B;
        TCCR1B = 0;
        TCCR1B = b;
    }
    SREG = s;
}

void rec_hal_set_led(uint8_t on)
{
    static uint8_t last;
    on = on ? 1U : 0U;
    if (on == last) return;
    last = on;
    if (on)
        PORTB |= (1 << PB5);
    else
        PORTB &= (uint8_t) ~(1 << PB5);
}

void rec_hal_eeprom_read(void *dst, uint16_t addr, uint16_t n)
{
    eeprom_read_block(dst, (const void *)(uintptr_t)addr, n);
}

uint8_t rec_hal_ee_busy(void)
{
    return (EECR & (1 << EEPE)) != 0;
}

void rec_hal_ee_put(uint16_t addr, uint8_t v)
{
    uint8_t s = SREG;
    EEAR = addr;
    EEDR = v;
    cli(); /* EEMPE then EEPE within 4 cycles */
    EECR = (1 << EEMPE);
    EECR |= (1 << EEPE);
    SREG = s;
}

uint8_t rec_hal_ee_get(uint16_t addr)
{
    return eeprom_read_byte((const uint8_t *)(uintptr_t)addr);
}

uint16_t rec_hal_adc_bandgap(void)
{
    uint8_t i;
    ADMUX = (uint8_t)((1 << REFS0) | 0x0EU); /* AVcc reference, channel 14 = 1.1 V bandgap */
    for (i = 0; i < 2; i++) /* the first conversion after the switch settles the mux */
        (void)adc_convert();
    return ADC;
}

uint8_t rec_hal_uart_putc(char c)
{
    uint8_t h = tx_head, n = (uint8_t)((h + 1U) & (TX_RING - 1U));
    if (n == tx_tail) return 0;
    tx_buf[h] = (uint8_t)c;
    tx_head = n;
    {
        uint8_t s = SREG;
        cli(); /* read-modify-write of UCSR0B, which the ISR also changes */
        UCSR0B |= (1 << UDRIE0);
        SREG = s;
    }
    return 1;
}

uint8_t rec_hal_uart_tx_room(void)
{
    return (uint8_t)((tx_tail - tx_head - 1U) & (TX_RING - 1U));
}

uint32_t rec_hal_micros(void)
{
    uint32_t t;
    uint8_t s = SREG;
    cli();
    t = micros_locked();
    SREG = s;
    return t;
}

uint16_t rec_hal_ticks(void)
{
    uint16_t t;
    uint8_t s = SREG;
    cli();
    t = TCNT1;
    SREG = s;
    return t;
}

void rec_hal_watchdog_enable(void)
{
    /* interrupt and reset mode, 250 ms: the interrupt leaves the marker (rec_hal_reset_flags) */
    uint8_t s = SREG;
    cli();
    wdt_reset();
    WDTCSR = (1 << WDCE) | (1 << WDE);
    WDTCSR = (1 << WDIE) | (1 << WDE) | (1 << WDP2);
    SREG = s;
}

void rec_hal_watchdog_kick(void)
{
    wdt_reset();
}

void rec_hal_idle(void)
{
    set_sleep_mode(SLEEP_MODE_IDLE);
    sleep_mode();
}

void rec_hal_wait(uint32_t until_ms)
{
    set_sleep_mode(SLEEP_MODE_IDLE);
    for (;;) {
        cli(); /* checked with interrupts off; sei + sleep cannot miss the next one */
        if ((int32_t)(ms_ticks - until_ms) >= 0 || uart_head != uart_tail) break;
        sleep_enable();
        sei();
        sleep_cpu();
        sleep_disable();
    }
    sei();
}
