/* fw_pil_smoke: the AVR image (build/firmware/recovery.elf) under simavr, driven only
 * through its pins as the PIL harness will: ADC on A0..A3 (mV), NMEA bytes into UART0,
 * RC pulses on D2; D7 (relay) and the D9 servo pulse are observed. Checks: boots without a
 * GPS, never deploys on the ground (jolt 2 g / 100 ms, main pack unplugged, operator switch),
 * a throw without GPS does not arm but the operator releases while flying (relay, then the
 * servo cut_delay_ms = 500 ms later; pulses 1000 / 2000 us), a watchdog reset after the
 * deployment re-asserts relay and servo at once (.noinit state), and with GGA + RMC over
 * UART0 a confirmed launch arms and a fly-away trips the geofence.
 *   test_fw_pil ELF [arduino]   (arduino: the sketch's image, no .mmcu section) */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <avr_adc.h>
#include <avr_ioport.h>
#include <avr_timer.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_time.h>

static avr_t *avr;
static uint16_t rc_us = 1000;    /* RC pulse width driven on D2 */
static int relay;                /* last D7 level */
static double relay_on_s = -1.0; /* first time D7 went high */
static uint64_t pb1_rise;        /* cycle of the last D9 rising edge */
static uint16_t pb1_width_us;    /* last measured D9 pulse */
static double servo_open_s = -1.0;
static const char *uart_text; /* NMEA bytes still to send */
static int failures;
static char tx_buf[4096]; /* console output seen on UART0 TX */
static size_t tx_len;
static int rc_high; /* current D2 level */

static double now_s(void)
{
    return (double)avr->cycle / (double)avr->frequency;
}

static void on_relay(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    relay = value != 0;
    if (relay && relay_on_s < 0) relay_on_s = now_s();
}

static void on_pb1(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    if (value) {
        pb1_rise = avr->cycle;
    } else if (pb1_rise) {
        pb1_width_us = (uint16_t)((avr->cycle - pb1_rise) * 1000000ULL / avr->frequency);
        if (pb1_width_us > 1900 && servo_open_s < 0) servo_open_s = now_s();
    }
}

/* OCR1A read from the register file: the servo command even if the pin is not modelled. */
static uint16_t ocr1a_us(void)
{
    return (uint16_t)((avr->data[0x88] | (avr->data[0x89] << 8)) / 2);
}

static void on_tx(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    if (tx_len + 1 < sizeof tx_buf) tx_buf[tx_len++] = (char)value;
    tx_buf[tx_len] = 0;
}

static avr_cycle_count_t rc_edge(struct avr_t *a, avr_cycle_count_t when, void *param)
{
    avr_irq_t *pin = avr_io_getirq(a, AVR_IOCTL_IOPORT_GETIRQ('D'), 2);
    (void)param;
    rc_high = !rc_high;
    avr_raise_irq(pin, (uint32_t)rc_high);
    return when + avr_usec_to_cycles(a, rc_high ? rc_us : 20000U - rc_us);
}

static avr_cycle_count_t uart_byte(struct avr_t *a, avr_cycle_count_t when, void *param)
{
    (void)param;
    if (uart_text && *uart_text) {
        avr_raise_irq(avr_io_getirq(a, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT),
                      (uint8_t)*uart_text);
        uart_text++;
    }
    /* simavr 1.6 moves one UART byte per ~1.14 ms at 9600 baud (11 bit times) and drops
       input beyond its 64-byte FIFO: pace the bytes at 1.2 ms */
    return when + avr_usec_to_cycles(a, 1200);
}

/* simavr's default sleep callback usleep()s to keep real time: run as fast as possible. */
static void no_sleep(struct avr_t *a, avr_cycle_count_t how_long)
{
    (void)a;
    (void)how_long;
}

static uint32_t adc_mv[8]; /* pin voltages as last set */
static int arm_in;         /* D4 as last set */

static void set_adc(int ch, uint32_t mv)
{
    adc_mv[ch] = mv;
    avr_raise_irq(avr_io_getirq(avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + ch), mv);
}

static void run_until(double t_s)
{
    while (now_s() < t_s) {
        int st = avr_run(avr);
        if (st == cpu_Done || st == cpu_Crashed) {
            fprintf(stderr, "fw_pil_smoke: AVR stopped (state %d) at %.3f s\n", st, now_s());
            exit(1);
        }
    }
}

static void expect(int ok, const char *what)
{
    printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) failures++;
}

static elf_firmware_t f;
static int arduino; /* the image is the Arduino sketch's (no .mmcu section) */

/* Frees the simulated board and the loaded image. */
static void shutdown_board(void)
{
    if (avr) {
        avr_terminate(avr);
        free(avr);
        avr = NULL;
    }
    free(f.flash);
    free(f.eeprom);
    memset(&f, 0, sizeof f);
}

/* A fresh simulated board running the ELF, with the pin hooks installed. */
static void boot(const char *elf)
{
    shutdown_board();
    if (elf_read_firmware(elf, &f) != 0) {
        fprintf(stderr, "fw_pil_smoke: cannot read %s\n", elf);
        exit(1);
    }
    avr = avr_make_mcu_by_name(f.mmcu[0] ? f.mmcu : "atmega328p");
    if (avr && !f.frequency) f.frequency = 16000000;
    if (!avr) exit(1);
    avr_init(avr);
    avr_load_firmware(avr, &f);
    if (!avr->frequency) avr->frequency = 16000000;
    avr->sleep = no_sleep;
    if (arduino) { /* no .mmcu section: clock and supplies as the plain image declares them
                      (simavr's default AVcc is 3.3 V) */
        avr->frequency = 16000000;
        avr->vcc = avr->avcc = avr->aref = 5000;
    } else {
        expect(strcmp(f.mmcu, "atmega328p") == 0 && f.frequency == 16000000,
               ".mmcu section names atmega328p at 16 MHz");
    }
    relay = 0;
    relay_on_s = servo_open_s = -1.0;
    pb1_rise = 0;
    pb1_width_us = 0;
    rc_high = 0;
    rc_us = 1000;
    uart_text = NULL;
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('D'), 7), on_relay, NULL);
    /* the OC1A waveform as the timer drives it (simavr 1.6 also re-raises the PB1 pin irq
       from the PORTB latch on unrelated PORTB writes, so the timer's irq is the clean one) */
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_TIMER_GETIRQ('1'), TIMER_IRQ_OUT_COMP + 0),
                            on_pb1, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_tx,
                            NULL);
    tx_len = 0;
    tx_buf[0] = 0;
    avr_cycle_timer_register_usec(avr, 1000, rc_edge, NULL);
    avr_cycle_timer_register_usec(avr, 1100, uart_byte, NULL);
}

/* D4 arming input: 1 = the autopilot's armed output pulls it low; 0 = open (high). The
 * opposite level first: simavr filters a raise of the level it holds. */
static void set_arm(int active)
{
    avr_irq_t *pin = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('D'), 4);
    arm_in = active;
    avr_raise_irq(pin, active ? 1 : 0);
    avr_raise_irq(pin, active ? 0 : 1);
}

/* A reset with the cause `mcusr`: SRAM survives, the I/O registers and every cycle timer of
 * simavr are cleared; the board around the chip goes on (RC frames, the UART line, the ADC
 * and D4 pins). */
static void board_reset(uint8_t mcusr)
{
    int ch;
    avr_reset(avr);
    avr->data[0x54] = mcusr;
    rc_high = 0;
    avr_cycle_timer_register_usec(avr, 1000, rc_edge, NULL);
    avr_cycle_timer_register_usec(avr, 1100, uart_byte, NULL);
    for (ch = 0; ch < 8; ch++)
        set_adc(ch, adc_mv[ch]);
    set_arm(arm_in);
}

/* A configured board: `save` of the defaults over the console (a blank EEPROM refuses to arm
 * and drives no servo pulses), then a power-on reset. Returns the time of the restart. */
static double configure(void)
{
    double t = now_s();
    tx_len = 0;
    uart_text = "\r\nsave\r\n";
    while (!strstr(tx_buf, "ok saved") && now_s() < t + 3.0)
        run_until(now_s() + 0.01);
    expect(strstr(tx_buf, "ok saved") != NULL, "console 'save' of the defaults answers ok saved");
    set_arm(0);
    board_reset(0x01); /* MCUSR: PORF */
    relay = 0;
    relay_on_s = servo_open_s = -1.0;
    return now_s();
}

/* Appends "$body*hh\r\n" to buf. */
static void nmea_append(char *buf, size_t n, const char *body)
{
    unsigned sum = 0;
    const char *b;
    size_t len = strlen(buf);
    for (b = body; *b; b++)
        sum ^= (unsigned char)*b;
    snprintf(buf + len, n - len, "$%s*%02X\r\n", body, sum);
}

/* Phase 2: NMEA through UART0 on the AVR: home fix, then 1 km east -> geofence. */
static void geofence_phase(const char *elf)
{
    static char text[8192];
    int i;
    double t0;
    boot(elf);
    set_arm(0);
    set_adc(0, 3000);
    set_adc(1, 2500);
    set_adc(2, 2500);
    set_adc(3, 3333);
    run_until(1.2);
    t0 = configure();
    text[0] = 0;
    for (i = 0; i < 8; i++) { /* fixes at home after the throw, flying at 10 kn */
        nmea_append(text, sizeof text,
                    "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
        nmea_append(text, sizeof text,
                    "GPRMC,123519,A,4807.038,N,01131.000,E,010.0,084.4,230394,003.1,W");
    }
    for (i = 0; i < 30; i++) { /* then 1 km east (01131.000 -> 01131.806 minutes) */
        nmea_append(text, sizeof text,
                    "GNGGA,123529.00,4807.03800,N,01131.80600,E,1,09,1.0,560.0,M,46.9,M,,");
        nmea_append(text, sizeof text,
                    "GPRMC,123529,A,4807.038,N,01131.806,E,010.0,084.4,230394,003.1,W");
    }
    run_until(t0 + 1.5);
    set_arm(1); /* the autopilot arms */
    run_until(t0 + 2.0);
    set_adc(1, 2500 + 2083); /* throw */
    run_until(t0 + 2.3);
    set_adc(1, 2500);
    uart_text = text; /* ~145 bytes per GGA + RMC at 1.2 ms per byte: one fix per ~175 ms */
    run_until(t0 + 9.0);
    expect(relay == 1, "GGA over UART0: 1 km from home -> geofence, relay on");
    run_until(t0 + 10.0);
    expect(ocr1a_us() == 2000, "geofence: servo open");
    printf("geofence relay at %.3f s\n", relay_on_s);
}

/* Phase 3: a failed accelerometer (X axis open, reading the 0 V rail): the boot self-test
 * fails and the board refuses to arm on a GPS-confirmed throw; the console says so. */
static void failed_acc_phase(const char *elf)
{
    static char text[4096];
    int i;
    boot(elf);
    set_arm(0);
    text[0] = 0;
    for (i = 0; i < 12; i++) {
        nmea_append(text, sizeof text,
                    "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
        nmea_append(text, sizeof text,
                    "GPRMC,123519,A,4807.038,N,01131.000,E,010.0,084.4,230394,003.1,W");
    }
    set_adc(0, 3000);
    set_adc(1, 0); /* X open: 0 V */
    set_adc(2, 2500);
    set_adc(3, 3333);
    run_until(2.0);
    set_arm(1); /* armed input, but the self-test failed: refused */
    set_adc(2, 2500 + 2083); /* throw on Y */
    run_until(2.3);
    set_adc(2, 2500);
    uart_text = text;
    run_until(6.5);
    tx_len = 0;
    uart_text = "\r\nstatus\r\n";
    run_until(7.5);
    printf("console:\n%s", tx_buf);
    expect(relay == 0 && strstr(tx_buf, "state disarmed") != NULL,
           "failed accelerometer: never armed (input active, GPS-confirmed throw)");
    expect(strstr(tx_buf, "faults 0x01") != NULL || strstr(tx_buf, "faults 0x05") != NULL,
           "failed accelerometer: fault bit 1 (LED code 1) reported on the console");
}

int main(int argc, char **argv)
{
    static const char gga[] =
        "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n"
        "$GPRMC,123519,A,4807.038,N,01131.000,E,000.0,084.4,230394,003.1,W*6C\r\n";
    double t0;
    if (argc < 2) {
        fprintf(stderr, "usage: %s recovery.elf [arduino]\n", argv[0]);
        return 2;
    }
    arduino = argc > 2 && strcmp(argv[2], "arduino") == 0;
    boot(argv[1]);
    set_arm(0);

    /* blank EEPROM: defaults, fault 0x04, no servo pulses (a reversed servo is not driven) */
    set_adc(0, 3000);
    set_adc(1, 2500);
    set_adc(2, 2500);
    set_adc(3, 3333);
    run_until(1.2);
    uart_text = "\r\nstatus\r\n"; /* console on the same UART, once it listens */
    run_until(1.6);
    printf("console:\n%s", tx_buf);
    expect(strstr(tx_buf, "state disarmed") != NULL, "console 'status' answers on UART0 TX");
    expect(strstr(tx_buf, "faults 0x04") != NULL, "blank EEPROM: fault 0x04 (defaults in use)");
    expect(pb1_width_us == 0, "blank EEPROM: no servo pulses on D9");
    t0 = configure();

    /* a configured board on the ground: 12.0 V battery (3.0 V on A0), 1 g on Z, no GPS, RC
       switch off, the arming input open */
    run_until(t0 + 1.5);
    tx_len = 0;
    uart_text = "\r\nstatus\r\n";
    run_until(t0 + 3.0);
    printf("console:\n%s", tx_buf);
    expect(strstr(tx_buf, "state disarmed") != NULL && strstr(tx_buf, "faults 0x00") != NULL,
           "configured: disarmed, no fault");
    expect(relay == 0, "no GPS, on the ground, 3 s: relay off");
    expect(ocr1a_us() == 1000, "servo command closed (1000 us)");
    expect(pb1_width_us == 0 || (pb1_width_us >= 990 && pb1_width_us <= 1010),
           "D9 pulse closed (if the pin is modelled)");

    /* operator switch on the ground, disarmed: ignored */
    rc_us = 2000;
    run_until(t0 + 5.0);
    expect(relay == 0, "operator command on the ground: ignored");
    rc_us = 1000;

    /* GPS bytes, a 2 g jolt for 100 ms, the main pack unplugged on the bench: nothing */
    uart_text = gga;
    set_adc(1, 2500 + 1443); /* 1.73 g on X + 1 g on Z = 2 g */
    run_until(t0 + 5.1);
    set_adc(1, 2500);
    set_adc(0, 0);
    run_until(t0 + 9.0);
    set_adc(0, 3000);
    expect(relay == 0, "jolt 2 g / 100 ms, NMEA, main pack unplugged on the ground: relay off");

    /* the autopilot arms (the pack back for 2 s: cells detected again, no battery fault), a
       throw (2.5 g on X for 300 ms, no fresh GPS): flying; the operator command releases */
    run_until(t0 + 11.0);
    set_arm(1);
    run_until(t0 + 11.3); /* arm_in_ms (200 ms) */
    tx_len = 0;
    tx_buf[0] = 0;
    uart_text = "\r\nstatus\r\n";
    run_until(t0 + 11.5);
    expect(strstr(tx_buf, "state armed") != NULL, "arming input active: armed (console status)");
    if (!strstr(tx_buf, "state armed")) printf("console:\n%s", tx_buf);
    set_adc(1, 2500 + 2083);
    run_until(t0 + 11.8);
    set_adc(1, 2500);
    run_until(t0 + 12.0);
    rc_us = 2000;
    run_until(t0 + 14.5);
    expect(relay == 1 && relay_on_s - t0 > 12.45 && relay_on_s - t0 < 12.65,
           "armed and flying, operator 2000 us for 0.5 s: relay on");
    expect(ocr1a_us() == 2000, "servo command open (2000 us)");
    if (pb1_width_us) {
        expect(pb1_width_us >= 1990 && pb1_width_us <= 2010, "D9 pulse open 2000 us");
        expect(servo_open_s - relay_on_s > 0.49 && servo_open_s - relay_on_s < 0.56,
               "servo opens 500 ms after the relay");
    } else {
        printf("note: D9 pin edges not modelled by this simavr; checked OCR1A only\n");
    }
    printf("relay at %.3f s, servo open at %.3f s after the restart, D9 pulse %u us\n",
           relay_on_s - t0, servo_open_s - t0, pb1_width_us);
    /* watchdog reset after the deployment: SRAM survives (.noinit), relay and servo come
       back at once, without the 1 s boot */
    {
        double t_reset;
        rc_us = 1000;
        run_until(t0 + 16.0);
        board_reset(0x08); /* MCUSR: WDRF */
        relay = 0;
        t_reset = now_s();
        expect((avr->data[0x2B] & 0x80) == 0, "reset clears PORTD (the relay would drop)");
        run_until(t_reset + 0.05);
        /* PORTD (0x2B) bit 7: the pin irq may not change if simavr keeps its level */
        expect((avr->data[0x2B] & 0x80) != 0 && (avr->data[0x2A] & 0x80) != 0,
               "watchdog reset after deployment: relay driven on again within 50 ms");
        expect(ocr1a_us() == 2000, "watchdog reset after deployment: servo open at once");
    }
    geofence_phase(argv[1]);
    failed_acc_phase(argv[1]);
    shutdown_board();
    return failures ? 1 : 0;
}
