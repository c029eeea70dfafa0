/* fw_ee: the A/B parameter banks of rec_ee on a host EEPROM model (1 KiB, erased 0xFF).
 * A save cut after any number of its byte writes (reset or power loss; the byte in progress
 * torn to 0xFF or left as it was) loads the previous set; a completed save loads the new
 * one; the sequence number wraps; a corrupted newer bank falls back to the older one; blank
 * and wrong-version banks give the defaults and say why. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "rec_ee.h"

static uint8_t eeprom[1024];

static void rd(void *dst, uint16_t addr, uint16_t n)
{
    memcpy(dst, eeprom + addr, n);
}

/* Runs a save of *p, stopping after `cut` byte writes (-1: to the end); the write in
 * progress at the cut is torn to 0xFF when `tear`. Returns the writes done. */
static int save(rec_ee *e, const rec_params *p, int cut, int tear)
{
    uint16_t a;
    uint8_t v;
    int n = 0;
    rec_ee_begin(e, p);
    while (rec_ee_next(e, p, &a, &v)) {
        assert_true(a < sizeof eeprom);
        if (eeprom[a] == v) continue; /* the AVR main skips unchanged bytes */
        if (n == cut) {
            if (tear) eeprom[a] = 0xFF;
            return n;
        }
        eeprom[a] = v;
        n++;
    }
    return n;
}

static void set_a(rec_params *p, uint16_t boot)
{
    rec_params_default(p);
    p->boot_ms = boot;
}

static void test_blank_and_first_save(void **u)
{
    rec_ee e;
    rec_params p, q;
    (void)u;
    memset(eeprom, 0xFF, sizeof eeprom);
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_BLANK);
    rec_params_default(&p);
    assert_int_equal(rec_params_checksum(&p), rec_params_checksum(&q)); /* defaults */
    set_a(&p, 1234);
    assert_true(save(&e, &p, -1, 0) > 0);
    assert_int_equal(e.bank, 0);
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
    assert_int_equal(q.boot_ms, 1234);
    assert_int_equal(e.bank, 0);
    assert_int_equal(e.seq, 1);
    /* the next save goes to bank B and wins */
    set_a(&p, 2345);
    save(&e, &p, -1, 0);
    assert_int_equal(e.bank, 1);
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
    assert_int_equal(q.boot_ms, 2345);
    assert_int_equal(e.bank, 1);
    assert_int_equal(e.seq, 2);
}

/* Every cut point of the third save (into bank A, over the first set): the second set is
 * loaded until the save completes, then the third; torn or not. */
static void test_cut_anywhere(void **u)
{
    rec_ee e;
    rec_params p, q;
    int total, cut, tear;
    (void)u;
    for (tear = 0; tear < 2; tear++) {
        memset(eeprom, 0xFF, sizeof eeprom);
        rec_ee_load(&e, &q, rd);
        set_a(&p, 1111);
        save(&e, &p, -1, 0);
        set_a(&p, 2222);
        save(&e, &p, -1, 0);
        {
            uint8_t snap[sizeof eeprom];
            memcpy(snap, eeprom, sizeof snap);
            rec_ee_load(&e, &q, rd);
            set_a(&p, 3333);
            p.ff_height_cm = 300;
            total = save(&e, &p, -1, 0);
            assert_true(total > 4);
            for (cut = 0; cut < total; cut++) {
                memcpy(eeprom, snap, sizeof eeprom);
                rec_ee_load(&e, &q, rd);
                assert_int_equal(save(&e, &p, cut, tear), cut);
                assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
                assert_int_equal(q.boot_ms, 2222); /* the previous set, never a mix */
                assert_int_equal(q.ff_height_cm, 150);
                /* and a save after the reboot completes normally */
                save(&e, &p, -1, 0);
                assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
                assert_int_equal(q.boot_ms, 3333);
            }
        }
    }
}

/* The sequence number wraps (255 -> 0 is newer); a corrupted newer bank falls back. */
static void test_seq_wrap_and_fallback(void **u)
{
    rec_ee e;
    rec_params p, q;
    int i;
    (void)u;
    memset(eeprom, 0xFF, sizeof eeprom);
    rec_ee_load(&e, &q, rd);
    for (i = 0; i < 300; i++) {
        set_a(&p, (uint16_t)(i % 5000));
        save(&e, &p, -1, 0);
        assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
        assert_int_equal(q.boot_ms, i % 5000);
        assert_int_equal(e.seq, (uint8_t)(i + 1));
    }
    /* flip a parameter byte of the newer bank: its checksum fails, the older set loads */
    eeprom[(e.bank ? REC_EE_BANK_B : REC_EE_BANK_A) + sizeof(rec_ee_header)] ^= 0x40U;
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
    assert_int_equal(q.boot_ms, 298);
    /* both broken: defaults, with the newer bank's reason */
    eeprom[(e.bank ? REC_EE_BANK_B : REC_EE_BANK_A) + sizeof(rec_ee_header)] ^= 0x40U;
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_SUM_BAD);
    rec_params_default(&p);
    assert_int_equal(rec_params_checksum(&p), rec_params_checksum(&q));
}

/* A newer bank whose sequence byte and its complement disagree (a torn or stray write to
 * them, which the bank checksum does not cover) is not used: the older set loads (mutant
 * E3 of scripts/mutants.txt). */
static void test_seq_pair_checked(void **u)
{
    rec_ee e;
    rec_params p, q;
    uint16_t seq_off = (uint16_t)(sizeof(rec_ee_header) + sizeof(rec_params) + 2U);
    (void)u;
    memset(eeprom, 0xFF, sizeof eeprom);
    rec_ee_load(&e, &q, rd);
    set_a(&p, 111);
    save(&e, &p, -1, 0);
    set_a(&p, 222);
    save(&e, &p, -1, 0);
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
    assert_int_equal(q.boot_ms, 222);
    eeprom[(e.bank ? REC_EE_BANK_B : REC_EE_BANK_A) + seq_off + 1U] ^= 0x01U; /* ~seq */
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_OK);
    assert_int_equal(q.boot_ms, 111);
}

/* An image of another layout version (an old firmware's) is not used. */
static void test_other_version(void **u)
{
    rec_ee e;
    rec_params p, q;
    (void)u;
    memset(eeprom, 0xFF, sizeof eeprom);
    rec_ee_load(&e, &q, rd);
    set_a(&p, 777);
    save(&e, &p, -1, 0);
    eeprom[REC_EE_BANK_A + 2] = (uint8_t)(REC_EE_VERSION - 1U);
    assert_int_equal(rec_ee_load(&e, &q, rd), REC_EE_VERSION_BAD);
    assert_int_equal(q.boot_ms, 1000);
    assert_int_equal(e.bank, 0xFF);
    assert_true(REC_EE_BANK_LEN <= REC_EE_BANK_B);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_blank_and_first_save),
        cmocka_unit_test(test_cut_anywhere),
        cmocka_unit_test(test_seq_wrap_and_fallback),
        cmocka_unit_test(test_seq_pair_checked),
        cmocka_unit_test(test_other_version),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
