/* cs_pil_bench: PIL speed. Runs the AVR firmware in simavr for 20 s of MCU time in 1 ms
 * lockstep steps with realistic pin inputs (5 Hz GGA + RMC at 9600 baud, 50 Hz RC pulses at
 * 1000 us, battery 12.0 V, level accelerometer) and prints
 *   pil: N s MCU time in T s wall = R x real time
 * Usage: cs_pil_bench [ELF] [seconds] */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fwlink.h"
#include "nmea_writer.h"

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    char err[256];
    const char *elf = argc > 1 ? argv[1] : NULL;
    double dur = argc > 2 ? atof(argv[2]) : 20.0, t0, t1, next_fix = 0.0;
    static cs_nmea_writer w;
    uint8_t bytes[512];
    char s[CS_NMEA_MAX_SENTENCE];
    long k, steps;
    int relay, led;
    double servo;
    cs_fw *fw = cs_fw_create(CS_FW_PIL, elf, err, sizeof err);
    if (!fw) {
        fprintf(stderr, "cs_pil_bench: %s\n", err);
        return 1;
    }
    cs_nmea_writer_init(&w, 9600);
    cs_fw_set_adc_mv(fw, 0, 12000.0 / 4.0);
    cs_fw_set_adc_mv(fw, 1, 2500.0);
    cs_fw_set_adc_mv(fw, 2, 2500.0);
    cs_fw_set_adc_mv(fw, 3, 2500.0 + 5000.0 / 6.0);
    cs_fw_set_rc_pulse_us(fw, 1000.0);
    steps = (long)(dur * 1000.0 + 0.5);
    t0 = wall_s();
    for (k = 1; k <= steps; k++) {
        double t = k * 1e-3;
        size_t n;
        if (t >= next_fix) {
            cs_nmea_fix f = {43200.0 + t, 1, 9, 0.9, 47.3977, 8.5456, 410.0 + 0.5 * (k % 2), 48.0,
                             0.0, 0.0, 1, 6, 2024};
            n = cs_nmea_gga(s, sizeof s, &f);
            cs_nmea_writer_put(&w, t, s, n);
            n = cs_nmea_rmc(s, sizeof s, &f);
            cs_nmea_writer_put(&w, t, s, n);
            next_fix += 0.2;
        }
        n = cs_nmea_writer_pull(&w, t, bytes, sizeof bytes);
        cs_fw_uart_rx(fw, bytes, n);
        if (cs_fw_advance_to(fw, t) != 0) {
            fprintf(stderr, "cs_pil_bench: firmware stopped at t = %.3f s\n", t);
            cs_fw_destroy(fw);
            return 1;
        }
    }
    t1 = wall_s();
    cs_fw_read_outputs(fw, &relay, &servo, &led);
    printf("pil: %.1f s MCU time in %.3f s wall = %.1f x real time\n", cs_fw_mcu_seconds(fw),
           t1 - t0, cs_fw_mcu_seconds(fw) / (t1 - t0));
    fprintf(stderr, "outputs: relay %d servo %.1f us led %d trigger %s\n", relay, servo, led,
            cs_fw_trigger(fw));
    cs_fw_destroy(fw);
    return 0;
}
