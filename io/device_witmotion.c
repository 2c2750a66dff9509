/* SPDX-License-Identifier: MIT */
/* swinglab io: the WitMotion serial protocol as a device parser (see
 * device.h): the witmotion_stream of io/witmotion.h behind the device
 * table, and the configuration a host sends on open
 * (shared/spec/devices.md). */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "io/device.h"
#include "io/witmotion.h"

/* 4 KiB holds 90 periods of time + acceleration + rate + field. */
#define WIT_RING 4096
/* Bytes of one period of time, acceleration, rate and field (4 packets),
 * and the bits a byte takes on an 8N1 line. */
#define WIT_PERIOD_BYTES (4 * WITMOTION_PACKET_LEN)
#define WIT_BITS_PER_BYTE 10
/* Leave this share of the line free: a link at its very limit drops
 * bytes whenever the sensor's clock runs a little fast. */
#define WIT_LINE_USE 0.9

/* What a sensor at one output rate needs of its line, fastest first. */
static const int wit_rates[] = {200, 125, 100, 50, 20, 10};

/* The time a WitMotion gives is in one of two domains: its own
 * millisecond clock (time packet on) or smoothed arrival times (off). A
 * host that configures the sensor switches it from one to the other
 * mid-stream; node time must stay one line for io/live.c, whose node
 * offset (the smallest arrival delay) would otherwise re-anchor, and
 * samples already mapped would be mapped again with the new domain's
 * offset. So a new domain starts where its first sample arrived: an upper
 * bound of its offset, which the smallest-delay rule then lowers. */
enum { WIT_DOMAIN_NONE = -1, WIT_DOMAIN_ARRIVAL = 0, WIT_DOMAIN_SENSOR = 1 };

typedef struct wit_state {
	witmotion_stream *ws;
	double arrival; /* host time of the bytes fed next */
	int domain;     /* of the last sample */
	int64_t shift_us; /* added to the stream's node time in this domain */
} wit_state;

static void *wit_create(void)
{
	wit_state *st = calloc(1, sizeof *st);
	if (!st)
		return NULL;
	/* The rate asked on open is a hint only: the sensor may have been
	 * left alone (configure=no), so the smoother learns its own. */
	st->domain = WIT_DOMAIN_NONE;
	st->ws = witmotion_stream_new(WIT_RING, 1, 0);
	if (!st->ws) {
		free(st);
		return NULL;
	}
	return st;
}

static void wit_destroy(void *p)
{
	wit_state *st = p;
	if (!st)
		return;
	witmotion_stream_free(st->ws);
	free(st);
}

static size_t wit_room(const void *p) { return witmotion_stream_room(((const wit_state *)p)->ws); }
static void wit_arrival(void *p, double now_s) { ((wit_state *)p)->arrival = now_s; }
static void wit_end(void *p) { witmotion_stream_end(((wit_state *)p)->ws); }
static void wit_reset(void *p) { witmotion_stream_reset_bytes(((wit_state *)p)->ws); }

static size_t wit_feed(void *p, const uint8_t *b, size_t n)
{
	wit_state *st = p;
	return witmotion_stream_feed(st->ws, b, n, st->arrival);
}

static int wit_next(void *p, device_event *ev)
{
	wit_state *st = p;
	witmotion_event we;
	if (!witmotion_stream_next(st->ws, &we))
		return 0;
	int domain = we.sensor_clock ? WIT_DOMAIN_SENSOR : WIT_DOMAIN_ARRIVAL;
	if (domain != st->domain) {
		st->shift_us = st->domain == WIT_DOMAIN_NONE ? 0 : llround(st->arrival * 1e6) - we.node_t_us;
		st->domain = domain;
	}
	memset(ev, 0, sizeof *ev);
	ev->kind = DEVICE_EV_SAMPLE;
	ev->node = 1;
	ev->sample = we.sample;
	ev->node_t_us = we.node_t_us + st->shift_us;
	ev->sample.t = (double)ev->node_t_us * 1e-6;
	ev->has_clock = we.sensor_clock;
	return 1;
}

static void wit_counters(const void *p, device_counters *c)
{
	const witmotion_counters *wc = witmotion_stream_counters(((const wit_state *)p)->ws);
	memset(c, 0, sizeof *c);
	c->bytes = wc->bytes;
	c->packets = wc->packets;
	c->samples = wc->samples;
	c->checksum_errors = wc->checksum_errors;
	c->garbage_bytes = wc->garbage_bytes;
	c->lost_samples = wc->lost_samples;
	c->skipped = wc->unknown_types + wc->unused_packets;
	/* A time packet with a field out of range drops its period: that is
	 * the sensor's own rule, not a checksum. */
	c->dropped = wc->bad_time;
}

static int wit_node(const void *p, uint8_t id, device_node *out)
{
	const witmotion_stream *ws = ((const wit_state *)p)->ws;
	const witmotion_counters *wc = witmotion_stream_counters(ws);
	if (id != 1 || wc->packets == 0)
		return 0;
	/* The output scaling is fixed (devices.md "Ranges"). */
	device_node_one_sensor(out, WITMOTION_ACC_RANGE_G, WITMOTION_GYRO_RANGE_DPS, wc->samples, wc->lost_samples);
	unsigned content = witmotion_stream_content(ws);
	/* Until a whole period says, the field is assumed, as protocol v1
	 * assumes one until INFO. */
	out->info.has_mag = content == 0 || (content & (1u << (WITMOTION_TYPE_MAG - WITMOTION_TYPE_TIME))) != 0;
	out->rate_hz = witmotion_stream_rate_hz(ws);
	/* A WitMotion does not name its model over the serial protocol:
	 * model stays "" rather than a guess. */
	return 1;
}

/* The fastest rate whose period of time, acceleration, rate and field
 * fits the line (200 Hz at 115200 baud and above). */
static int wit_rate_for_baud(int baud)
{
	for (size_t i = 0; i < sizeof wit_rates / sizeof wit_rates[0]; i++)
		if ((double)wit_rates[i] * WIT_PERIOD_BYTES * WIT_BITS_PER_BYTE <= WIT_LINE_USE * baud)
			return wit_rates[i];
	return wit_rates[sizeof wit_rates / sizeof wit_rates[0] - 1];
}

/* Unlock, rate, content: all three inside the unlock's 10 s, so one
 * write. Never the save command: it rewrites the sensor's flash, which
 * only a user's explicit request may do. */
static size_t wit_open_bytes(int configure, int baud, uint8_t *out, size_t cap)
{
	if (!configure || cap < 3 * WITMOTION_CMD_LEN)
		return 0;
	witmotion_cmd_unlock(out);
	witmotion_cmd_rate(out + WITMOTION_CMD_LEN, wit_rate_for_baud(baud));
	witmotion_cmd_content(out + 2 * WITMOTION_CMD_LEN, WITMOTION_CONTENT_SWINGLAB);
	return 3 * WITMOTION_CMD_LEN;
}

const device_ops device_witmotion = {
	.name = "witmotion",
	.one_sensor = 1,
	.create = wit_create,
	.destroy = wit_destroy,
	.room = wit_room,
	.feed = wit_feed,
	.arrival = wit_arrival,
	.next = wit_next,
	.end = wit_end,
	.reset = wit_reset,
	.counters = wit_counters,
	.node = wit_node,
	.open_bytes = wit_open_bytes,
};
