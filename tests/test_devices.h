/* SPDX-License-Identifier: MIT */
/* Unit tests, shared by tests/test_devices*.c: the device parsers of
 * shared/spec/devices.md (io/witmotion, io/ximu3) and the recogniser
 * (io/devdetect), over real byte streams.
 *
 * The anchor packets are written out byte by byte from the makers'
 * documents, not produced by code of ours:
 *  - WitMotion: "WT901 Datasheet v20-0702", section 5.1 "Output data
 *    format" (5.1.1 time 0x50, 5.1.2 acceleration 0x51, 5.1.3 angular
 *    velocity 0x52, 5.1.5 magnetic 0x54): 0x55, type, the words low byte
 *    first, SUM = low byte of the sum of the ten bytes before it. The
 *    document gives layouts and formulas, not sample packets; the values
 *    below are ours, each sum added by hand in the comment beside it (the
 *    field 360/105/122 is the example of the WT901BLECL manual, 6.2).
 *  - x-IMU3: "x-IMU3 User Manual v0.11" (April 6, 2022), 8.2.2 inertial
 *    and 8.2.3 magnetometer messages, ASCII and binary examples verbatim;
 *    8.2.1 byte stuffing (END 0x0A, ESC 0xDB, ESC END 0xDC, ESC ESC
 *    0xDD); 8.1.8/8.1.9 the ping command and its response example.
 * Longer streams (many periods, faults) are built by the test helpers
 * of test_devices_witmotion.c, which are checked against the anchor
 * bytes first. */
#ifndef SWL_TEST_DEVICES_H
#define SWL_TEST_DEVICES_H

#include <check.h>
#include <stddef.h>
#include <stdint.h>

#include "core/base/sample.h"
#include "tests/testbytes.h"

#define G SWL_GRAVITY
#define DEG (M_PI / 180.0)

/* ---- documented packets (static: each test file uses some) ------------ */

/* 0x50 time: 2020-07-02 12:34:56.789 (ms 789 = 0x0315).
 * 55+50+14+07+02+0C+22+38+15+03 = 0x140 -> 40 */
static const uint8_t wit_time[11] = {0x55, 0x50, 0x14, 0x07, 0x02, 0x0C, 0x22, 0x38, 0x15, 0x03, 0x40};
/* 0x51 acceleration: ax 0, ay 0, az 0x0800 (1 g = 2048/32768*16), T 0x09C4 (25.00 C).
 * 55+51+00+00+00+00+00+08+C4+09 = 0x17B -> 7B */
static const uint8_t wit_acc[11] = {0x55, 0x51, 0x00, 0x00, 0x00, 0x00, 0x00, 0x08, 0xC4, 0x09, 0x7B};
/* 0x52 angular rate: wx 0x0010 (16/32768*2000 deg/s), wy 0xFFF0 (-16), wz 0.
 * 55+52+10+00+F0+FF+00+00+C4+09 = 0x373 -> 73 */
static const uint8_t wit_gyro[11] = {0x55, 0x52, 0x10, 0x00, 0xF0, 0xFF, 0x00, 0x00, 0xC4, 0x09, 0x73};
/* 0x54 field: 360, 105, 122 counts.
 * 55+54+68+01+69+00+7A+00+C4+09 = 0x2C2 -> C2 */
static const uint8_t wit_mag[11] = {0x55, 0x54, 0x68, 0x01, 0x69, 0x00, 0x7A, 0x00, 0xC4, 0x09, 0xC2};
/* The next period's time, 12:34:56.794 (ms 0x031A): 0x145 -> 45 */
static const uint8_t wit_time2[11] = {0x55, 0x50, 0x14, 0x07, 0x02, 0x0C, 0x22, 0x38, 0x1A, 0x03, 0x45};
/* Acceleration with ax at full scale 0x7FFF: 0x17B + FF + 7F = 0x2F9 -> F9 */
static const uint8_t wit_acc_sat[11] = {0x55, 0x51, 0xFF, 0x7F, 0x00, 0x00, 0x00, 0x08, 0xC4, 0x09, 0xF9};

/* x-IMU3 manual 8.2.2: timestamp 1 s, gyroscope 0 0 0, accelerometer 0 0 1. */
static const char xi_ascii_inertial[] = "I,1000000,0.0000,0.0000,0.0000,0.0000,0.0000,1.0000\r\n";
static const uint8_t xi_bin_inertial[] = {
	0xC9, 0x40, 0x42, 0x0F, 0x00, 0x00, 0x00, 0x00, 0x00,
	0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
	0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3F,
	0x0A};
/* 8.2.3: timestamp 1 s, magnetometer 1 0 0. */
static const char xi_ascii_mag[] = "M,1000000,1.0000,0.0000,0.0000\r\n";
static const uint8_t xi_bin_mag[] = {
	0xCD, 0x40, 0x42, 0x0F, 0x00, 0x00, 0x00, 0x00, 0x00,
	0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0A};
/* 8.1.9: the ping response example (the manual prints it spread out and
 * notes "the actual JSON will not include any whitespace"). */
static const char xi_ping[] =
	"{\"ping\":{\"interface\":\"USB\",\"deviceName\":\"x-IMU3\",\"serialNumber\":\"0123-4567-89AB-CDEF\"}}";

typedef struct driver {
	void *stream;
	size_t (*feed)(void *s, const uint8_t *p, size_t n, double t);
	int (*next)(void *s, void *ev);
	void (*end)(void *s);
	char *events; /* cap events of ev_size bytes; *n of them filled */
	size_t ev_size;
	int cap, *n;
} driver;

static inline void drive(const driver *d, const bytes *b, size_t chunk, int end)
{
	size_t i = 0;
	if (chunk == 0)
		chunk = b->n ? b->n : 1;
	while (i < b->n) {
		size_t m = b->n - i < chunk ? b->n - i : chunk;
		size_t fed = 0;
		while (fed < m) {
			fed += d->feed(d->stream, b->p + i + fed, m - fed, (double)(i + fed) * 1e-5);
			while (*d->n < d->cap && d->next(d->stream, d->events + (size_t)*d->n * d->ev_size) == 1)
				(*d->n)++;
		}
		i += m;
	}
	if (end) {
		d->end(d->stream);
		while (*d->n < d->cap && d->next(d->stream, d->events + (size_t)*d->n * d->ev_size) == 1)
			(*d->n)++;
	}
}

/* The test cases of each file, for the one suite of test_devices.c. */
TCase *devices_witmotion_tcase(void);
TCase *devices_ximu3_tcase(void);
TCase *devices_tables_tcase(void);

#endif
