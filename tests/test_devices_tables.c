/* SPDX-License-Identifier: MIT */
/* Unit tests: the device tables (io/device.h) of WitMotion and x-IMU3,
 * found by name, fed the documented packets (tests/test_devices.h), the
 * configuration bytes they send on open, and the device and model keys
 * of a recording's node line. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/base/sample.h"
#include "io/device.h"
#include "io/recording.h"
#include "tests/test_devices.h"

/* Take every sample event dev's state has into ev[got..cap-1]. */
static int take_events(const device_ops *dev, void *st, device_event *ev, int got, int cap)
{
	device_event e;
	while (dev->next(st, &e))
		if (e.kind == DEVICE_EV_SAMPLE && got < cap)
			ev[got++] = e;
	return got;
}

/* Feed b to dev's state byte by byte (a packet split across every read),
 * arrival 5 ms per 44 bytes, and count its sample events into ev; then
 * end the stream when end is set. */
static int feed_all(const device_ops *dev, void *st, const uint8_t *p, size_t n, device_event *ev, int cap,
		    int end)
{
	int got = 0;
	for (size_t i = 0; i < n; i++) {
		if (dev->arrival)
			dev->arrival(st, 100.0 + (double)i / 44 * 0.005);
		ck_assert_uint_eq(dev->feed(st, p + i, 1), 1);
		got = take_events(dev, st, ev, got, cap);
	}
	if (end) {
		dev->end(st);
		got = take_events(dev, st, ev, got, cap);
	}
	return got;
}

START_TEST(test_tables_by_name)
{
	ck_assert_ptr_eq(device_by_name("witmotion"), &device_witmotion);
	ck_assert_ptr_eq(device_by_name("ximu3"), &device_ximu3);
	ck_assert_ptr_null(device_by_name("xsens"));
	ck_assert_str_eq(device_names(), "swinglab, witmotion, ximu3");
	ck_assert_int_eq(device_witmotion.one_sensor, 1);
	ck_assert_int_eq(device_ximu3.one_sensor, 1);
}
END_TEST

/* The documented packets through the table: one sample per period, SI
 * units, the sensor's clock; a bad checksum drops its whole period. */
START_TEST(test_witmotion_table_samples)
{
	const device_ops *d = &device_witmotion;
	void *st = d->create();
	ck_assert_ptr_nonnull(st);
	bytes b = {0};
	put(&b, wit_time, 11), put(&b, wit_acc, 11), put(&b, wit_gyro, 11), put(&b, wit_mag, 11);
	put(&b, wit_time2, 11), put(&b, wit_acc, 11), put(&b, wit_gyro, 11), put(&b, wit_mag, 11);
	uint8_t bad[11];
	memcpy(bad, wit_acc, 11);
	bad[10] ^= 1; /* checksum off by one: the period is lost */
	put(&b, wit_time, 11), put(&b, bad, 11), put(&b, wit_gyro, 11), put(&b, wit_mag, 11);
	put(&b, wit_time2, 11), put(&b, wit_acc, 11), put(&b, wit_gyro, 11), put(&b, wit_mag, 11);
	device_event ev[8];
	int n = feed_all(d, st, b.p, b.n, ev, 8, 1);
	device_counters c;
	d->counters(st, &c);
	ck_assert_int_ge(n, 1);
	ck_assert_uint_ge(c.checksum_errors, 1);
	ck_assert_uint_eq(c.samples, (uint64_t)n);
	ck_assert_int_eq(ev[0].node, 1);
	ck_assert_int_eq(ev[0].has_clock, 1);
	ck_assert_double_eq_tol(ev[0].sample.acc[2], 2048.0 / 32768 * 16 * G, 1e-9);
	ck_assert_double_eq_tol(ev[0].sample.gyro[0], 16.0 / 32768 * 2000 * DEG, 1e-9);
	ck_assert_double_eq_tol(ev[0].sample.mag[0], 36.0, 1e-9);
	device_node nd;
	ck_assert_int_eq(d->node(st, 1, &nd), 1);
	ck_assert_int_eq(d->node(st, 2, &nd), 0);
	ck_assert_int_eq(d->node(st, 1, &nd), 1);
	ck_assert_double_eq(nd.info.acc_range_g, 16);
	ck_assert_double_eq(nd.info.gyro_range_dps, 2000);
	ck_assert_int_eq(nd.info.has_mag, 1);
	ck_assert_str_eq(nd.model, ""); /* a WitMotion names no model: none is made up */
	d->destroy(st);
	free(b.p);
}
END_TEST

/* A host that switches the time packet on mid-stream moves the sensor
 * from arrival times to its own clock: node time stays one line. */
START_TEST(test_witmotion_table_clock_switch)
{
	const device_ops *d = &device_witmotion;
	void *st = d->create();
	bytes b = {0};
	for (int k = 0; k < 40; k++)
		put(&b, wit_acc, 11), put(&b, wit_gyro, 11), put(&b, wit_mag, 11);
	for (int k = 0; k < 20; k++)
		put(&b, k % 2 ? wit_time2 : wit_time, 11), put(&b, wit_acc, 11), put(&b, wit_gyro, 11),
			put(&b, wit_mag, 11);
	device_event ev[64];
	int n = feed_all(d, st, b.p, b.n, ev, 64, 0);
	ck_assert_int_ge(n, 50);
	int switched = 0;
	for (int i = 1; i < n; i++) {
		double dt = (double)(ev[i].node_t_us - ev[i - 1].node_t_us) * 1e-6;
		ck_assert_double_lt(fabs(dt), 0.1); /* no jump of the sensor's day time (12:34) */
		switched += ev[i].has_clock && !ev[i - 1].has_clock;
	}
	ck_assert_int_eq(switched, 1);
	d->destroy(st);
	free(b.p);
}
END_TEST

/* devices.md: unlock, the fastest rate the line carries, time +
 * acceleration + rate + field; never save; nothing with configure = 0. */
START_TEST(test_witmotion_open_bytes)
{
	uint8_t out[DEVICE_OPEN_BYTES_MAX];
	const uint8_t at_115200[] = {0xFF, 0xAA, 0x69, 0x88, 0xB5, 0xFF, 0xAA, 0x03, 0x0B, 0x00,
				     0xFF, 0xAA, 0x02, 0x17, 0x00};
	ck_assert_uint_eq(device_witmotion.open_bytes(1, 115200, out, sizeof out), sizeof at_115200);
	ck_assert_mem_eq(out, at_115200, sizeof at_115200);
	ck_assert_uint_eq(device_witmotion.open_bytes(1, 921600, out, sizeof out), 15);
	ck_assert_int_eq(out[8], 0x0B); /* 200 Hz: the sensor's fastest */
	ck_assert_uint_eq(device_witmotion.open_bytes(1, 57600, out, sizeof out), 15);
	ck_assert_int_eq(out[8], 0x09); /* 100 Hz: 44 bytes a period fit 57600 baud */
	ck_assert_uint_eq(device_witmotion.open_bytes(1, 9600, out, sizeof out), 15);
	ck_assert_int_eq(out[8], 0x06); /* 10 Hz */
	for (size_t i = 0; i + 5 <= 15; i += 5)
		ck_assert_int_ne(out[i + 2], 0x00); /* register 0 is save: never sent */
	ck_assert_uint_eq(device_witmotion.open_bytes(0, 115200, out, sizeof out), 0);
	ck_assert_uint_eq(device_witmotion.open_bytes(1, 115200, out, 10), 0);
}
END_TEST

/* The manual's inertial messages (ASCII and binary) through the table;
 * its open bytes are a ping, none with configure = 0. */
START_TEST(test_ximu3_table)
{
	const device_ops *d = &device_ximu3;
	void *st = d->create();
	ck_assert_ptr_nonnull(st);
	ck_assert_ptr_null(d->arrival); /* its own microsecond clock */
	bytes b = {0};
	put_str(&b, xi_ascii_inertial);
	put_str(&b, "I,2000000,0.0000,0.0000,0.0000,0.0000,0.0000,1.0000\r\n");
	put_str(&b, "I,1500000,0.0000,0.0000,0.0000,0.0000,0.0000,1.0000\r\n"); /* time back: dropped */
	put_str(&b, "I,3000000,nan,0.0000,0.0000,0.0000,0.0000,1.0000\r\n");    /* not finite: dropped */
	device_event ev[8];
	int n = feed_all(d, st, b.p, b.n, ev, 8, 1);
	ck_assert_int_eq(n, 2);
	ck_assert_int_eq(ev[0].node_t_us, 1000000);
	ck_assert_int_eq(ev[1].node_t_us, 2000000);
	ck_assert_int_eq(ev[0].has_clock, 1);
	ck_assert_double_eq_tol(ev[0].sample.acc[2], G, 1e-9);
	device_counters c;
	d->counters(st, &c);
	ck_assert_uint_eq(c.dropped, 2);
	ck_assert_uint_eq(c.samples, 2);
	device_node nd;
	ck_assert_int_eq(d->node(st, 1, &nd), 1);
	ck_assert_double_eq(nd.info.acc_range_g, 24);
	ck_assert_int_eq(nd.info.has_mag, 0); /* no field message yet */
	ck_assert_double_eq_tol(nd.rate_hz, 1.0, 1e-9);
	d->destroy(st);
	uint8_t out[DEVICE_OPEN_BYTES_MAX];
	size_t k = device_ximu3.open_bytes(1, 115200, out, sizeof out);
	ck_assert_uint_eq(k, strlen("{\"ping\":null}\n"));
	ck_assert_mem_eq(out, "{\"ping\":null}\n", k);
	ck_assert_uint_eq(device_ximu3.open_bytes(0, 115200, out, sizeof out), 0);
	free(b.p);
}
END_TEST

/* recording-format.md: a node line's device and model keys, written and
 * read back; a file without them reads as before. */
START_TEST(test_node_line_device_keys)
{
	char path[] = "/tmp/swl-devkeys-XXXXXX";
	int fd = mkstemp(path);
	ck_assert_int_ge(fd, 0);
	FILE *f = fdopen(fd, "w");
	fputs("# swinglab-recording 1\n# rate_hz 200\n"
	      "# node 1 lead_wrist acc_range_g 16 gyro_range_dps 2000 mag 1 device witmotion model BWT901CL\n"
	      "# node 2 club acc_range_g 24 gyro_range_dps 2000 mag 1 rate_hz 400 device ximu3\n"
	      "# node 3 thorax acc_range_g 8 gyro_range_dps 1000 mag 0\n"
	      "t_s,node,ax,ay,az,gx,gy,gz,mx,my,mz\n"
	      "0.000,1,0,0,9.8,0,0,0,1,2,3\n0.000,2,0,0,9.8,0,0,0,1,2,3\n0.000,3,0,0,9.8,0,0,0,,,\n",
	      f);
	fclose(f);
	recording *rec = NULL;
	char err[512];
	ck_assert_int_eq(recording_load(path, &rec, err, sizeof err), 0);
	const swl_node_info *a = swl_session_node(&rec->session, 1), *c = swl_session_node(&rec->session, 2),
			    *v = swl_session_node(&rec->session, 3);
	ck_assert_str_eq(a->device, "witmotion");
	ck_assert_str_eq(a->model, "BWT901CL");
	ck_assert_str_eq(c->device, "ximu3");
	ck_assert_str_eq(c->model, "");
	ck_assert_double_eq(c->rate_hz, 400);
	ck_assert_str_eq(v->device, "");
	ck_assert_int_eq(rec->n_samples, 3);
	ck_assert_int_eq(rec->stats.bad_lines, 0);
	recording_free(rec);
	unlink(path);
}
END_TEST

TCase *devices_tables_tcase(void)
{
	TCase *tc = tcase_create("tables");
	tcase_add_test(tc, test_tables_by_name);
	tcase_add_test(tc, test_witmotion_table_samples);
	tcase_add_test(tc, test_witmotion_table_clock_switch);
	tcase_add_test(tc, test_witmotion_open_bytes);
	tcase_add_test(tc, test_ximu3_table);
	tcase_add_test(tc, test_node_line_device_keys);
	return tc;
}
