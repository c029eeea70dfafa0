/* chutesim recovery firmware for the Arduino IDE (Arduino Nano, ATmega328P @ 16 MHz).
 * The same portable core as the CMake/avr-gcc build (firmware/core), copied into src/core
 * by firmware/arduino/sync_core.sh or the CMake target arduino_sync_core (the IDE only
 * compiles files inside the sketch folder); CMake warns at configure time and the test
 * fw_arduino_core_fresh fails when the copy is stale.
 * Pins: A0 battery/4, A1..A3 accelerometer X/Y/Z, D0 GPS (9600 baud NMEA), D2 RC channel,
 * D4 arming input (pull-up, active low), D7 relay (active high), D9 servo, D13 LED. See firmware/README.md. */
#include <EEPROM.h>
#include <avr/wdt.h>

#include "src/core/rec_console.h"
#include "src/core/recovery.h"

static const uint8_t PIN_RC = 2;     /* INT0 */
static const uint8_t PIN_ARM = 4;    /* arming input, pull-up, active low */
static const uint8_t PIN_RELAY = 7;  /* active high: cuts main motor power */
static const uint8_t PIN_SERVO = 9;  /* OC1A: Timer1 50 Hz PWM, driven directly */
static const uint8_t PIN_LED = 13;
static const uint16_t RC_TIMEOUT_MS = 100;

static rec_params params;
static rec_state state;
static rec_console console;
static rec_keep keep __attribute__((section(".noinit"))); /* survives a reset */
static uint8_t mcusr_copy __attribute__((section(".noinit")));

/* MCUSR before the core's start-up code runs (the bootloader may clear it: see README). */
void mcusr_early(void) __attribute__((naked, used, section(".init3")));
void mcusr_early(void)
{
    mcusr_copy = MCUSR;
    MCUSR = 0;
    wdt_disable();
}

static void con_tx(void *ctx, char c)
{
    (void)ctx;
    wdt_reset();
    Serial.write(c);
}

static uint8_t con_save(void *ctx, const rec_params *p)
{
    rec_ee_header h;
    uint16_t sum;
    (void)ctx;
    rec_params_to_ee(p, &h, &sum);
    EEPROM.put(0, h);
    EEPROM.put(REC_EE_PARAMS_ADDR, *p);
    EEPROM.put(REC_EE_SUM_ADDR, sum);
    return 1;
}

static const rec_console_io con_io = {con_tx, con_save, 0};

/* D9 servo on Timer1 directly, as firmware/avr/hal_avr.c: fast PWM mode 14, TOP = 39999 at
 * /8 (50 Hz, 0.5 us per tick), clamped to the parameter range 500..2500 us. The Servo
 * library is not used: it clamps to 544..2400 us (and Debian's Arduino core lacks it). */
static void servo_begin(uint16_t us)
{
    pinMode(PIN_SERVO, OUTPUT);
    TCCR1B = 0;
    ICR1 = 39999U;
    OCR1A = (uint16_t)(us * 2U);
    TCNT1 = 0;
    TCCR1A = (1 << COM1A1) | (1 << WGM11);
    TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11);
}

static void servo_write_us(uint16_t us)
{
    if (us < 500U) us = 500U;
    if (us > 2500U) us = 2500U;
    noInterrupts();
    OCR1A = (uint16_t)(us * 2U);
    {
        uint8_t b = TCCR1B; /* simavr 1.6 recomputes OC1A on a clock restart (see hal_avr.c) */
        TCCR1B = 0;
        TCCR1B = b;
    }
    interrupts();
}

/* The 1.1 V bandgap against AVcc (analogRead cannot select channel 14). */
static uint16_t bandgap_count()
{
    uint8_t i;
    ADMUX = (uint8_t)((1 << REFS0) | 0x0E);
    for (i = 0; i < 2; i++) {
        ADCSRA |= (1 << ADSC);
        while (ADCSRA & (1 << ADSC)) {
        }
    }
    return ADC;
}
static uint16_t servo_us;
static uint32_t next_ms;

static volatile uint32_t rc_rise_us, rc_last_ms;
static volatile uint16_t rc_width_us;
static volatile uint8_t rc_seen;

/* D2 change: pulse width from micros() (4 us resolution). */
static void rc_isr()
{
    uint32_t t = micros();
    if (digitalRead(PIN_RC)) {
        rc_rise_us = t;
    } else {
        uint32_t d = t - rc_rise_us;
        if (d < 20000UL) {
            rc_width_us = (uint16_t)d;
            rc_last_ms = millis();
            rc_seen = 1;
        }
    }
}

static uint16_t rc_pulse_us(uint32_t now)
{
    uint16_t w;
    uint32_t last;
    uint8_t seen;
    noInterrupts();
    w = rc_width_us;
    last = rc_last_ms;
    seen = rc_seen;
    interrupts();
    if (!seen || (uint32_t)(now - last) > RC_TIMEOUT_MS)
        return 0;
    return w;
}

void setup()
{
    rec_ee_header h;
    rec_outputs out;
    uint16_t sum = 0;
    uint8_t ee;
    /* same versioned EEPROM layout as firmware/avr/main.c */
    EEPROM.get(0, h);
    EEPROM.get(REC_EE_PARAMS_ADDR, params);
    EEPROM.get(REC_EE_SUM_ADDR, sum);
    ee = rec_params_from_ee(&params, &h, sum);
    rec_init(&params, &state);
    rec_keep_restore(&params, &state, &keep, mcusr_copy & 0x0F, 0);
    rec_note_ee(&state, 0, ee);
    rec_outputs_now(&params, &state, &out);
    digitalWrite(PIN_RELAY, out.relay ? HIGH : LOW); /* re-asserted after a reset */
    pinMode(PIN_RELAY, OUTPUT);
    pinMode(PIN_LED, OUTPUT);
    pinMode(PIN_RC, INPUT);
    pinMode(PIN_ARM, INPUT_PULLUP); /* open = disarmed */
    servo_us = out.servo_pulse_us;
    servo_begin(servo_us);
    Serial.begin(9600);
    attachInterrupt(digitalPinToInterrupt(PIN_RC), rc_isr, CHANGE);
    rec_console_init(&console);
    next_ms = millis();
    wdt_enable(WDTO_250MS);
}

void loop()
{
    rec_inputs in;
    rec_outputs out;
    while (Serial.available() > 0) { /* never blocks: runs the same without a GPS */
        uint8_t c = (uint8_t)Serial.read();
        rec_gps_feed_byte(&state, c);
        rec_console_feed(&console, &params, &state, c, &con_io);
    }
    in.now_ms = millis();
    if ((int32_t)(in.now_ms - next_ms) < 0)
        return;
    next_ms += REC_LOOP_MS;
    if ((int32_t)(in.now_ms - next_ms) >= 0)
        next_ms = in.now_ms + REC_LOOP_MS;
    in.adc[REC_ADC_BATT] = analogRead(A0);
    in.adc[REC_ADC_ACC_X] = analogRead(A1);
    in.adc[REC_ADC_ACC_Y] = analogRead(A2);
    in.adc[REC_ADC_ACC_Z] = analogRead(A3);
    in.adc_rbat = params.rbat_enable ? analogRead(A6) : 0; /* recovery battery (optional) */
    in.adc_bg = bandgap_count();
    in.rc_pulse_us = rc_pulse_us(in.now_ms);
    in.arm_in = digitalRead(PIN_ARM) == LOW ? 1 : 0;
    rec_update(&params, &state, &in, &out);
    digitalWrite(PIN_RELAY, out.relay ? HIGH : LOW);
    if (out.servo_pulse_us != servo_us) {
        servo_us = out.servo_pulse_us;
        servo_write_us(servo_us);
    }
    digitalWrite(PIN_LED, out.led ? HIGH : LOW);
    rec_keep_save(&state, &keep);
    wdt_reset();
}
