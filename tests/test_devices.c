/* SPDX-License-Identifier: MIT */
/* Unit tests: the device parsers of shared/spec/devices.md. This file
 * holds the suite and the recogniser's tests (io/devdetect); the parsers'
 * are in test_devices_witmotion.c and test_devices_ximu3.c, the anchor
 * packets from the makers' documents in test_devices.h. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/rng.h"
#include "core/base/sample.h"
#include "io/devdetect.h"
#include "io/protocol.h"
#include "tests/test_devices.h"
#include "tests/testutil.h"

/* ---- recognition ----------------------------------------------------------------- */

static int guess(const bytes *b, devdetect_result *r) { return devdetect_guess(b->p, b->n, r); }

START_TEST(test_detect_each_device)
{
	devdetect_result r;
	bytes b = {0};
	/* protocol v1 binary frames (its own encoder: protocol v1 is ours) */
	for (int k = 0; k < 20; k++) {
		uint8_t f[64];
		int16_t raw[9] = {(int16_t)k, 0, 2048, 0, 0, 0, 1, 2, 3};
		put(&b, f, protocol_encode_sample(f, 1, (uint16_t)k, (uint32_t)k * 1000, raw));
	}
	ck_assert_int_eq(guess(&b, &r), DEVDETECT_FOUND);
	ck_assert_int_eq(r.kind, DEVDETECT_SWINGLAB);
	ck_assert_int_eq(r.binary, 1);
	ck_assert_double_gt(r.confidence, 0.95);
	/* $IMU lines (node-protocol.md) */
	b.n = 0;
	for (int k = 0; k < 10; k++)
		put_str(&b, "$IMU,2,10,0,0,9.81,0,0,0\r\n");
	ck_assert_int_eq(guess(&b, &r), DEVDETECT_FOUND);
	ck_assert_int_eq(r.kind, DEVDETECT_SWINGLAB);
	ck_assert_int_eq(r.ascii, 1);
	/* WitMotion: the documented packets, joined mid-packet */
	b.n = 0;
	put(&b, wit_gyro + 4, 7);
	for (int k = 0; k < 3; k++) {
		put(&b, wit_time, 11); put(&b, wit_acc, 11); put(&b, wit_gyro, 11); put(&b, wit_mag, 11);
	}
	ck_assert_int_eq(guess(&b, &r), DEVDETECT_FOUND);
	ck_assert_int_eq(r.kind, DEVDETECT_WITMOTION);
	ck_assert_int_eq(r.messages[DEVDETECT_WITMOTION], 12);
	/* x-IMU3 ASCII and binary, joined mid-line */
	b.n = 0;
	put_str(&b, "0000,0.0000\r\n");
	for (int k = 0; k < 4; k++) {
		put_str(&b, xi_ascii_inertial);
		put_str(&b, xi_ascii_mag);
	}
	ck_assert_int_eq(guess(&b, &r), DEVDETECT_FOUND);
	ck_assert_int_eq(r.kind, DEVDETECT_XIMU3);
	ck_assert_int_eq(r.ascii, 1);
	b.n = 0;
	for (int k = 0; k < 4; k++) {
		put(&b, xi_bin_inertial, sizeof xi_bin_inertial);
		put(&b, xi_bin_mag, sizeof xi_bin_mag);
	}
	ck_assert_int_eq(guess(&b, &r), DEVDETECT_FOUND);
	ck_assert_int_eq(r.kind, DEVDETECT_XIMU3);
	ck_assert_int_eq(r.binary, 1);
	free(b.p);
}
END_TEST

START_TEST(test_detect_garbage_and_short)
{
	devdetect_result r;
	bytes b = {0};
	/* too few bytes to tell: one WitMotion packet */
	put(&b, wit_acc, 11);
	ck_assert_int_eq(guess(&b, &r), DEVDETECT_NEED_MORE);
	/* random bytes: many seeds, never a device */
	swl_rng rng;
	swl_rng_seed(&rng, 7);
	for (int seed = 0; seed < 50; seed++) {
		b.n = 0;
		for (int i = 0; i < DEVDETECT_ENOUGH_BYTES; i++) {
			uint8_t x = (uint8_t)swl_rng_next(&rng);
			put(&b, &x, 1);
		}
		ck_assert_int_eq(guess(&b, &r), DEVDETECT_UNKNOWN);
		ck_assert_int_eq(r.kind, DEVDETECT_NONE);
	}
	/* text that is not a device: a shell prompt and a modem's noise */
	b.n = 0;
	for (int i = 0; i < 300; i++)
		put_str(&b, "login: AT+OK\r\n");
	ck_assert_int_eq(guess(&b, &r), DEVDETECT_UNKNOWN);
	ck_assert_str_eq(devdetect_kind_name(DEVDETECT_XIMU3), "ximu3");
	ck_assert_int_eq(devdetect_kind_from_name("witmotion"), DEVDETECT_WITMOTION);
	ck_assert_int_eq(devdetect_kind_from_name("auto"), DEVDETECT_NONE);
	ck_assert_int_eq(devdetect_kind_from_name("xsens"), -1);
	free(b.p);
}
END_TEST

static Suite *devices_suite(void)
{
	Suite *s = suite_create("devices");
	suite_add_tcase(s, devices_witmotion_tcase());
	suite_add_tcase(s, devices_ximu3_tcase());
	suite_add_tcase(s, devices_tables_tcase());
	TCase *d = tcase_create("devdetect");
	tcase_add_test(d, test_detect_each_device);
	tcase_add_test(d, test_detect_garbage_and_short);
	suite_add_tcase(s, d);
	return s;
}

SWL_TEST_MAIN(devices_suite)
