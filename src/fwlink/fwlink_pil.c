/* PIL back end: simavr runs the AVR image in lockstep with the simulator.
 * Inputs: ADC millivolts into the ADC IRQs, UART bytes into UART0 (at their byte times,
 * holding back on XOFF), a 50 Hz pulse train on D2. Outputs: D7 and D13 levels from pin
 * changes, the servo pulse width measured between D9 (PB1) edges in CPU cycles. The event
 * log and the first trigger are read from the firmware's RAM (ELF symbol `state`). */
#include "fwlink_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "avr_adc.h"
#include "avr_eeprom.h"
#include "avr_ioport.h"
#include "avr_uart.h"
#include "sim_avr.h"
#include "sim_cycle_timers.h"
#include "sim_elf.h"

#define RC_FRAME_S CS_FW_RC_FRAME_S
#define RC_PHASE_S CS_FW_RC_PHASE_S

typedef struct cs_fw_pil cs_fw_pil;
static void pil_destroy(void *be);

struct cs_fw_pil {
    cs_fw *fw;
    avr_t *avr;
    elf_firmware_t elf;
    uint32_t state_addr; /* data-space address of the firmware's rec_state */
    avr_irq_t *adc_irq[CS_FW_ADC_CH], *uart_in, *rc_pin;
    int xoff;            /* UART input FIFO full */
    int uart_pending;    /* a byte timer is registered */
    int relay, led, servo_high;
    avr_cycle_count_t servo_rise;
    double servo_us;
    double sim_fall_us;  /* simavr's own (wrong) falling edge, diagnostic */
    double rc_fall_us;   /* width of the pulse in progress */
    avr_cycle_count_t target;
};

static avr_cycle_count_t s_to_cycles(const cs_fw_pil *pil, double t_s)
{
    return (avr_cycle_count_t)llround(t_s * (double)pil->avr->frequency);
}

/* simavr's chatter ("Loaded ... .text") off stdout; errors to stderr */
static void quiet_logger(avr_t *avr, const int level, const char *fmt, va_list ap)
{
    (void)avr;
    if (level <= LOG_ERROR)
        vfprintf(stderr, fmt, ap);
}

/* --- sleeping must not wait for the wall clock --- */
static void no_sleep(avr_t *avr, avr_cycle_count_t how_long)
{
    (void)avr;
    (void)how_long;
}

/* --- output pins (D7 is read from PORTD & DDRD: after a reset simavr need not raise the
 * pin irq when the firmware drives the same level again) --- */
#define REG_DDRD 0x2A
#define REG_PORTD 0x2B
#define REG_MCUSR 0x54

static void on_led(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    ((cs_fw_pil *)param)->led = value != 0;
}

/* D9 servo. The rising edges (Timer1 BOTTOM) come from simavr's timer, but simavr 1.6 maps
 * Timer1 WGM mode 14 (fast PWM, TOP = ICR1) to its phase-correct model and places the OC1A
 * compare match wrongly (~740 us for OCR1A = 2000 at /8; buserror/simavr issue #579). So the
 * width is taken at each rising edge from the output-compare unit as the chip would apply it:
 * OCR1A (double-buffered, latched at BOTTOM) x the Timer1 prescaler / F_CPU. The falling edge
 * simavr produces is kept only as a diagnostic (sim_fall_us). */
#define REG_TCCR1B 0x81
#define REG_OCR1AL 0x88
#define REG_OCR1AH 0x89
static void on_servo(avr_irq_t *irq, uint32_t value, void *param)
{
    static const unsigned presc[8] = {0, 1, 8, 64, 256, 1024, 0, 0};
    cs_fw_pil *pil = param;
    avr_t *avr = pil->avr;
    (void)irq;
    if (value && !pil->servo_high) {
        unsigned cs = avr->data[REG_TCCR1B] & 7U;
        unsigned ocr = avr->data[REG_OCR1AL] | (unsigned)avr->data[REG_OCR1AH] << 8;
        pil->servo_high = 1;
        pil->servo_rise = avr->cycle;
        if (presc[cs])
            pil->servo_us = (double)ocr * presc[cs] * 1e6 / avr->frequency;
    } else if (!value && pil->servo_high) {
        pil->servo_high = 0;
        pil->sim_fall_us = (double)(avr->cycle - pil->servo_rise) * 1e6 / avr->frequency;
    }
}

/* --- UART flow control and byte pacing --- */
static void on_xon(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    ((cs_fw_pil *)param)->xoff = 0;
}

static void on_xoff(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    ((cs_fw_pil *)param)->xoff = 1;
}

static avr_cycle_count_t uart_timer(avr_t *avr, avr_cycle_count_t when, void *param)
{
    cs_fw_pil *pil = param;
    cs_fw_byte b;
    avr_cycle_count_t next;
    if (!cs_fw_q_peek(pil->fw, &b)) {
        pil->uart_pending = 0;
        return 0;
    }
    if (pil->xoff) /* FIFO full: try again one byte time later */
        return when + s_to_cycles(pil, CS_FW_BYTE_S);
    avr_raise_irq(pil->uart_in, b.b);
    cs_fw_q_pop(pil->fw);
    if (!cs_fw_q_peek(pil->fw, &b)) {
        pil->uart_pending = 0;
        return 0;
    }
    next = s_to_cycles(pil, b.t_s);
    (void)avr;
    return next > when ? next : when + 1;
}

static void pil_uart_kick(void *be)
{
    cs_fw_pil *pil = be;
    cs_fw_byte b;
    avr_cycle_count_t at;
    if (pil->uart_pending || !cs_fw_q_peek(pil->fw, &b))
        return;
    /* raised when its stop bit ends (simavr then takes ~0.2 ms to RXC, measured) */
    at = s_to_cycles(pil, b.t_s);
    pil->uart_pending = 1;
    avr_cycle_timer_register(pil->avr, at > pil->avr->cycle ? at - pil->avr->cycle : 1,
                             uart_timer, pil);
}

/* --- RC pulse train on D2 --- */
static avr_cycle_count_t rc_fall(avr_t *avr, avr_cycle_count_t when, void *param)
{
    cs_fw_pil *pil = param;
    (void)avr;
    (void)when;
    avr_raise_irq(pil->rc_pin, 0);
    return 0;
}

static avr_cycle_count_t rc_frame(avr_t *avr, avr_cycle_count_t when, void *param)
{
    cs_fw_pil *pil = param;
    double us = pil->fw->rc_us;
    if (us > 0.0) {
        if (us > 19000.0)
            us = 19000.0;
        avr_raise_irq(pil->rc_pin, 1);
        avr_cycle_timer_register(avr, (avr_cycle_count_t)llround(us * 1e-6 * avr->frequency),
                                 rc_fall, pil);
    }
    return when + s_to_cycles(pil, RC_FRAME_S);
}

/* --- ADC: simavr converts with 1023 / Vref; pre-compensate to the chip's 1024 / Vref --- */
static void pil_set_adc(void *be, int ch, double mv)
{
    cs_fw_pil *pil = be;
    uint32_t counts = cs_fw_adc_counts(mv);
    /* smallest integer mV that simavr's floor(mv * 1023 / 5000) maps to `counts` */
    uint32_t mv_sim = (counts * 5000U + 1022U) / 1023U;
    avr_raise_irq(pil->adc_irq[ch], mv_sim);
}

/* --- lockstep --- */
static avr_cycle_count_t stop_timer(avr_t *avr, avr_cycle_count_t when, void *param)
{
    (void)avr;
    (void)when;
    (void)param;
    return 0;
}

static int pil_advance(void *be, double t_s)
{
    cs_fw_pil *pil = be;
    avr_t *avr = pil->avr;
    pil->target = s_to_cycles(pil, t_s);
    if (pil->target <= avr->cycle)
        return 0;
    /* a timer at the target wakes a sleeping core exactly there */
    avr_cycle_timer_register(avr, pil->target - avr->cycle, stop_timer, pil);
    while (avr->cycle < pil->target) {
        int s = avr_run(avr);
        if (s == cpu_Done || s == cpu_Crashed) {
            avr_cycle_timer_cancel(avr, stop_timer, pil);
            return -1;
        }
    }
    avr_cycle_timer_cancel(avr, stop_timer, pil);
    return 0;
}

static void pil_outputs(const void *be, int *relay, double *servo_us, int *led)
{
    const cs_fw_pil *pil = be;
    *relay = (pil->avr->data[REG_PORTD] & pil->avr->data[REG_DDRD] & 0x80) != 0;
    *servo_us = pil->servo_us;
    *led = pil->led;
}

static double pil_seconds(const void *be)
{
    const cs_fw_pil *pil = be;
    return (double)pil->avr->cycle / (double)pil->avr->frequency;
}

/* --- the firmware's own event log, from AVR RAM --- */
static const uint8_t *ram(const cs_fw_pil *pil)
{
    return pil->avr->data + pil->state_addr;
}

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static int pil_first_cause(const void *be)
{
    const cs_fw_pil *pil = be;
    return ram(pil)[cs_fw_avr_rec_layout()->first_cause];
}

static int pil_events(const void *be, cs_fw_event *out, int max)
{
    const cs_fw_pil *pil = be;
    const cs_fw_avr_layout *l = cs_fw_avr_rec_layout();
    const uint8_t *st = ram(pil);
    int head = st[l->ev_head], count = st[l->ev_count], i;
    if (count > REC_EVENT_CAP)
        count = REC_EVENT_CAP;
    for (i = 0; i < count && i < max; i++) {
        int idx = (head + REC_EVENT_CAP - count + i) % REC_EVENT_CAP;
        const uint8_t *e = st + l->events + (size_t)idx * l->event_size;
        cs_fw_event_fill(&out[i], rd32(e + l->ev_time_ms), e[l->ev_from], e[l->ev_to],
                         e[l->ev_cause]);
    }
    return count;
}

/* --- create / destroy --- */
static int find_symbol(const elf_firmware_t *elf, const char *name, uint32_t *addr)
{
    uint32_t i;
    for (i = 0; i < elf->symbolcount; i++) {
        if (elf->symbol[i] && strcmp(elf->symbol[i]->symbol, name) == 0) {
            *addr = elf->symbol[i]->addr;
            return 1;
        }
    }
    return 0;
}

static void *pil_create(cs_fw *fw, const char *elf_path, char *err, size_t errsz)
{
    cs_fw_pil *pil;
    const char *path = elf_path;
    uint32_t addr = 0;
    FILE *f;
    int ch;

    if (!path || !path[0])
        path = getenv("CHUTESIM_FW_ELF");
    if (!path || !path[0]) {
        path = "build/firmware/recovery.elf";
#ifdef CS_FW_DEFAULT_ELF
        f = fopen(path, "rb");
        if (f)
            fclose(f);
        else
            path = CS_FW_DEFAULT_ELF; /* the build tree's image */
#endif
    }
    f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errsz, "%s: cannot open the AVR firmware (build target recovery_avr)", path);
        return NULL;
    }
    fclose(f);
    if (cs_fw_elf_check(path, err, errsz)) return NULL; /* before simavr's reader trusts it */
    pil = calloc(1, sizeof *pil);
    if (!pil) {
        snprintf(err, errsz, "fwlink: out of memory");
        return NULL;
    }
    pil->fw = fw;
    avr_global_logger_set(quiet_logger);
    if (elf_read_firmware(path, &pil->elf) != 0) {
        snprintf(err, errsz, "%s: not a readable AVR ELF", path);
        free(pil);
        return NULL;
    }
    if (!pil->elf.mmcu[0] || !pil->elf.frequency) {
        snprintf(err, errsz, "%s: no AVR_MCU section (chip and clock unknown)", path);
        free(pil);
        return NULL;
    }
    if (!find_symbol(&pil->elf, "state", &addr)) {
        snprintf(err, errsz, "%s: symbol 'state' (the firmware's rec_state) not found", path);
        free(pil);
        return NULL;
    }
    pil->state_addr = addr & 0xFFFFU; /* data symbols carry the linker's 0x800000 offset */
    pil->avr = avr_make_mcu_by_name(pil->elf.mmcu);
    if (!pil->avr) {
        snprintf(err, errsz, "%s: simavr does not know the MCU '%s'", path, pil->elf.mmcu);
        free(pil);
        return NULL;
    }
    avr_init(pil->avr);
    pil->avr->log = LOG_ERROR;
    avr_load_firmware(pil->avr, &pil->elf);
    pil->avr->sleep = no_sleep;
    if (pil->state_addr + cs_fw_avr_rec_layout()->state_size > (uint32_t)pil->avr->ramend + 1U) {
        snprintf(err, errsz, "%s: symbol 'state' outside RAM", path);
        pil_destroy(pil);
        return NULL;
    }

    for (ch = 0; ch < CS_FW_ADC_CH; ch++) {
        pil->adc_irq[ch] = avr_io_getirq(pil->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + ch);
        avr_raise_irq(pil->adc_irq[ch], 0);
    }
    pil->uart_in = avr_io_getirq(pil->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(pil->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON),
                            on_xon, pil);
    avr_irq_register_notify(avr_io_getirq(pil->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                            on_xoff, pil);
    pil->rc_pin = avr_io_getirq(pil->avr, AVR_IOCTL_IOPORT_GETIRQ('D'), 2);
    avr_irq_register_notify(avr_io_getirq(pil->avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 5), on_led, pil);
    avr_irq_register_notify(avr_io_getirq(pil->avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 1), on_servo, pil);
    if (!pil->uart_in || !pil->rc_pin || !pil->adc_irq[0]) {
        snprintf(err, errsz, "%s: simavr MCU '%s' lacks UART0 / port D / ADC", path, pil->elf.mmcu);
        pil_destroy(pil);
        return NULL;
    }
    pil->servo_us = fw->servo_closed_us; /* until the first complete pulse */
    avr_cycle_timer_register(pil->avr, s_to_cycles(pil, RC_PHASE_S), rc_frame, pil);
    return pil;
}

/* The EEPROM image the AVR main loads at start-up: header, rec_params in the AVR layout,
 * Fletcher-16 (as rec_params_to_ee computes it on the chip). */
static int pil_set_params(void *be, const rec_params *p)
{
    cs_fw_pil *pil = be;
    uint8_t img[300];
    long vals[160];
    int n = rec_param_n(), i;
    size_t psz;
    uint16_t sum;
    avr_eeprom_desc_t d;
    if (n > (int)(sizeof vals / sizeof vals[0]))
        return -1;
    for (i = 0; i < n; i++)
        vals[i] = rec_param_get(p, (uint8_t)i);
    psz = cs_fw_avr_params_image(vals, n, img + 4, sizeof img - 6);
    if (!psz || psz > 255)
        return -1;
    sum = (uint16_t)(rec_params_checksum(p) ^ ((uint16_t)REC_EE_VERSION << 8) ^ (uint16_t)psz);
    img[0] = (uint8_t)(REC_EE_MAGIC & 0xFFU);
    img[1] = (uint8_t)(REC_EE_MAGIC >> 8);
    img[2] = (uint8_t)REC_EE_VERSION;
    img[3] = (uint8_t)psz;
    img[4 + psz] = (uint8_t)(sum & 0xFFU);
    img[5 + psz] = (uint8_t)(sum >> 8);
    d.ee = img;
    d.offset = 0;
    d.size = (uint32_t)(psz + 6);
    /* simavr 1.6 returns -1 from a successful EEPROM_SET (no res = 0): check by reading back */
    avr_ioctl(pil->avr, AVR_IOCTL_EEPROM_SET, &d);
    {
        uint8_t back[sizeof img];
        avr_eeprom_desc_t g = {back, 0, d.size};
        avr_ioctl(pil->avr, AVR_IOCTL_EEPROM_GET, &g);
        return memcmp(back, img, d.size) == 0 ? 0 : -1;
    }
}

/* avr_reset keeps SRAM (.noinit) and clears the I/O registers and every cycle timer: MCUSR
 * gets the cause, and the board around the chip goes on (RC frames on their schedule, the
 * ADC pins, the UART line). */
static void pil_reset(void *be, uint8_t mcusr, double t_s)
{
    cs_fw_pil *pil = be;
    avr_t *avr = pil->avr;
    double k, at;
    int ch;
    avr_reset(avr);
    avr->data[REG_MCUSR] = mcusr;
    pil->servo_high = 0;
    pil->xoff = 0;
    pil->uart_pending = 0;
    avr_raise_irq(pil->rc_pin, 0); /* a pulse in progress is not captured */
    for (ch = 0; ch < CS_FW_ADC_CH; ch++)
        pil_set_adc(pil, ch, pil->fw->adc_mv[ch]);
    k = ceil((t_s - RC_PHASE_S) / RC_FRAME_S - 1e-9);
    at = RC_PHASE_S + (k > 0 ? k : 0) * RC_FRAME_S;
    {
        avr_cycle_count_t c = s_to_cycles(pil, at);
        avr_cycle_timer_register(avr, c > avr->cycle ? c - avr->cycle : 1, rc_frame, pil);
    }
    pil_uart_kick(pil);
}

static unsigned pil_ev_total(const void *be)
{
    const cs_fw_pil *pil = be;
    const uint8_t *p = ram(pil) + cs_fw_avr_rec_layout()->ev_total;
    return (unsigned)p[0] | (unsigned)p[1] << 8;
}

static void pil_destroy(void *be)
{
    cs_fw_pil *pil = be;
    if (!pil)
        return;
    if (pil->avr) {
        avr_terminate(pil->avr);
        free(pil->avr);
    }
    free(pil->elf.flash);
    free(pil->elf.eeprom);
    free(pil->elf.fuse);
    free(pil->elf.lockbits);
    if (pil->elf.symbol) {
        uint32_t i;
        for (i = 0; i < pil->elf.symbolcount; i++)
            free(pil->elf.symbol[i]);
        free(pil->elf.symbol);
    }
    free(pil);
}

const cs_fw_ops cs_fw_pil_ops = {
    "pil", pil_create, pil_destroy, pil_set_adc, pil_uart_kick, pil_advance, pil_outputs,
    pil_first_cause, pil_events, pil_seconds, pil_set_params, pil_reset, pil_ev_total,
};
