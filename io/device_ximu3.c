/* SPDX-License-Identifier: MIT */
/* swinglab io: x-IMU3 as a device parser (see device.h): the ximu3_stream
 * of io/ximu3.h behind the device table (shared/spec/devices.md). */
#include <config.h>

#include <stdio.h>
#include <string.h>

#include "io/device.h"
#include "io/ximu3.h"

/* 8 KiB: a read's worth of binary messages at 400 Hz with room for the
 * longest message twice over. */
#define XI_RING 8192

static void *xi_create(void) { return ximu3_stream_new(XI_RING, 1, XIMU3_MAG_UT_PER_AU); }
static void xi_destroy(void *st) { ximu3_stream_free(st); }
static size_t xi_room(const void *st) { return ximu3_stream_room(st); }
static size_t xi_feed(void *st, const uint8_t *p, size_t n) { return ximu3_stream_feed(st, p, n); }
static void xi_end(void *st) { ximu3_stream_end(st); }
static void xi_reset(void *st) { ximu3_stream_reset_bytes(st); }

static int xi_next(void *st, device_event *ev)
{
	ximu3_event xe;
	if (!ximu3_stream_next(st, &xe))
		return 0;
	memset(ev, 0, sizeof *ev);
	ev->kind = DEVICE_EV_SAMPLE;
	ev->node = 1;
	ev->sample = xe.sample;
	ev->node_t_us = xe.node_t_us; /* the device's microsecond clock */
	ev->has_clock = 1;
	return 1;
}

static void xi_counters(const void *st, device_counters *c)
{
	const ximu3_counters *xc = ximu3_stream_counters(st);
	memset(c, 0, sizeof *c);
	c->bytes = xc->bytes;
	c->packets = xc->messages;
	c->samples = xc->samples;
	c->garbage_bytes = xc->garbage_bytes;
	/* No checksum and no sequence number: a lost message cannot be
	 * told from one never sent, so lost_samples stays 0 and what the
	 * drop rules caught is counted as dropped. */
	c->dropped = xc->bad_parse + xc->bad_fields + xc->bad_value + xc->time_back + xc->long_lines;
	c->skipped = xc->other;
}

static int xi_node(const void *st, uint8_t id, device_node *out)
{
	const ximu3_counters *xc = ximu3_stream_counters(st);
	if (id != 1 || xc->messages == 0)
		return 0;
	device_node_one_sensor(out, XIMU3_ACC_RANGE_G, XIMU3_GYRO_RANGE_DPS, xc->samples, 0);
	/* The field comes at a fraction of the inertial rate: a node has a
	 * magnetometer once one field message arrived. */
	out->info.has_mag = xc->mag > 0;
	out->rate_hz = ximu3_stream_rate_hz(st);
	const ximu3_ping *id3 = ximu3_stream_identity(st);
	if (id3) {
		/* A name longer than the model field is cut, not refused. */
		size_t n = strnlen(id3->device_name, sizeof out->model - 1);
		memcpy(out->model, id3->device_name, n);
		out->model[n] = '\0';
	}
	return 1;
}

/* A ping: the device answers with its name and serial number and changes
 * nothing (devices.md: commands identify, never change, unless asked).
 * Left out with configure = 0, which promises the sensor nothing at all. */
static size_t xi_open_bytes(int configure, int baud, uint8_t *out, size_t cap)
{
	(void)baud;
	if (!configure)
		return 0;
	char cmd[32];
	int n = ximu3_command(cmd, sizeof cmd, "ping");
	if (n < 0 || (size_t)n > cap)
		return 0;
	memcpy(out, cmd, (size_t)n);
	return (size_t)n;
}

const device_ops device_ximu3 = {
	.name = "ximu3",
	.one_sensor = 1,
	.create = xi_create,
	.destroy = xi_destroy,
	.room = xi_room,
	.feed = xi_feed,
	.next = xi_next,
	.end = xi_end,
	.reset = xi_reset,
	.counters = xi_counters,
	.node = xi_node,
	.open_bytes = xi_open_bytes,
};
