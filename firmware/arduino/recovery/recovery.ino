/* chutesim recovery firmware for the Arduino IDE (Arduino Nano, ATmega328P @ 16 MHz).
 * The same portable core as the CMake/avr-gcc build (firmware/core), copied into src/core
 * by firmware/arduino/sync_core.sh (the IDE only compiles files inside the sketch folder).
 * Pins: A0 battery/4, A1..A3 accelerometer X/Y/Z, D0 GPS (9600 baud NMEA), D2 RC channel,
 * D7 relay (active high), D9 servo, D13 LED. See firmware/README.md. */
#include <EEPROM.h>
#include <Servo.h>
#include <avr/wdt.h>

#include "src/core/recovery.h"

static const uint8_t PIN_RC = 2;     /* INT0 */
static const uint8_t PIN_RELAY = 7;  /* active high: cuts main motor power */
static const uint8_t PIN_SERVO = 9;  /* Servo library: Timer1, 50 Hz */
static const uint8_t PIN_LED = 13;
static const uint16_t RC_TIMEOUT_MS = 100;
static const uint16_t EE_MAGIC = 0x5243; /* same EEPROM layout as firmware/avr/main.c */

static rec_params params;
static rec_state state;
static Servo servo;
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

/* Parameters from EEPROM (magic, rec_params, checksum) when valid, else the defaults. */
static void load_params()
{
    uint16_t magic = 0, sum = 0;
    EEPROM.get(0, magic);
    EEPROM.get(sizeof magic, params);
    EEPROM.get(sizeof magic + sizeof params, sum);
    if (magic != EE_MAGIC || sum != rec_params_checksum(&params) ||
        rec_params_validate(&params) != -1)
        rec_params_default(&params);
}

void setup()
{
    MCUSR = 0;
    wdt_disable();
    digitalWrite(PIN_RELAY, LOW);
    pinMode(PIN_RELAY, OUTPUT);
    pinMode(PIN_LED, OUTPUT);
    pinMode(PIN_RC, INPUT);
    load_params();
    servo_us = params.servo_closed_us;
    servo.attach(PIN_SERVO);
    servo.writeMicroseconds(servo_us);
    Serial.begin(9600);
    attachInterrupt(digitalPinToInterrupt(PIN_RC), rc_isr, CHANGE);
    rec_init(&params, &state);
    next_ms = millis();
    wdt_enable(WDTO_250MS);
}

void loop()
{
    rec_inputs in;
    rec_outputs out;
    while (Serial.available() > 0) /* never blocks: runs the same without a GPS */
        rec_gps_feed_byte(&state, (uint8_t)Serial.read());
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
    in.rc_pulse_us = rc_pulse_us(in.now_ms);
    rec_update(&params, &state, &in, &out);
    digitalWrite(PIN_RELAY, out.relay ? HIGH : LOW);
    if (out.servo_pulse_us != servo_us) {
        servo_us = out.servo_pulse_us;
        servo.writeMicroseconds(servo_us);
    }
    digitalWrite(PIN_LED, out.led ? HIGH : LOW);
    wdt_reset();
}
