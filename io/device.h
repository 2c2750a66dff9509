/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: the device-parser interface. Every kind of sensor a live
 * port can speak (shared/spec/devices.md) is one small table of functions
 * over a state it owns: bytes in, samples out, counters, node state, and
 * the bytes the host sends when it opens the port (a WitMotion's
 * configuration; nothing for protocol v1). io/live.c reads a port through
 * one such table, so a new device family is a new table here, not a new
 * live path.
 *
 * Three implementations: protocol v1 (io/protocol.h,
 * io/device_swinglab.c), the WitMotion serial protocol (io/witmotion.h,
 * io/device_witmotion.c) and x-IMU3 (io/ximu3.h, io/device_ximu3.c). The
 * tables are found by the name of --device and the recording's node key
 * `device` ("swinglab", "witmotion", "ximu3"), or by the family that
 * io/devdetect.h recognised from a port's bytes (device_by_name() of
 * devdetect_kind_name()).
 *
 * Node ids: a device with ids of its own (protocol v1: a hub of many
 * nodes) reports them; a one-sensor device (one_sensor = 1) reports node
 * 1 for its sensor and the multi-port session (io/livesession.h) gives it
 * a session id. Time: an event's node_t_us is the device's own clock
 * (unwrapped, microseconds) where it has one; a device without a clock
 * reports smoothed arrival times on the same scale (has_clock = 0): it
 * needs the host time of the bytes it is fed (device_ops.arrival).
 *
 * Ownership: the state is created by create() and freed by destroy().
 * Nothing here blocks or prints; a table is a constant.
 */
#ifndef SWL_IO_DEVICE_H
#define SWL_IO_DEVICE_H

#include <stddef.h>
#include <stdint.h>

#include "core/base/sample.h"

#define DEVICE_NAME_LEN 16
#define DEVICE_MODEL_LEN 32
#define DEVICE_OPEN_BYTES_MAX 64 /* the longest open sequence a device sends */

/* What device_ops.next() delivers. */
enum device_event_kind {
	DEVICE_EV_SAMPLE = 1, /* sample filled (t unset: use node_t_us) */
	DEVICE_EV_NODE,       /* a node was heard or its state changed */
};

typedef struct device_event {
	int kind;          /* enum device_event_kind */
	uint8_t node;      /* the device's node id (1 for one-sensor devices) */
	swl_sample sample; /* SI units; sample.node == node */
	int64_t node_t_us; /* the device clock, unwrapped, us */
	int has_clock;     /* 1: node_t_us is the sensor's own clock */
} device_event;

/* The counters every device keeps (devices.md "What every device gets").
 * A device maps its own onto these; protocol v1 keeps more of its own
 * (io/protocol.h protocol_counters). */
typedef struct device_counters {
	uint64_t bytes;           /* bytes fed */
	uint64_t packets;         /* frames / packets / lines that parsed */
	uint64_t samples;         /* samples delivered */
	uint64_t checksum_errors; /* bad CRCs and checksums */
	uint64_t garbage_bytes;   /* bytes that delivered nothing */
	uint64_t lost_samples;    /* samples known to be lost (seq gaps, lost packets) */
	uint64_t skipped;         /* valid messages of kinds not used */
	/* Messages dropped by a device's own rules where it has no checksum
	 * (x-IMU3: did not parse, wrong field count, not finite, time back,
	 * too long): its whole error detection. */
	uint64_t dropped;
} device_counters;

/* What the device knows of one node. */
typedef struct device_node {
	swl_node_info info;   /* ranges, magnetometer, placement (if the node says) */
	int info_seen;        /* the node has described itself (INFO, $INF, ...) */
	long samples, lost;
	char model[DEVICE_MODEL_LEN]; /* as the device names itself, "" if unknown */
	double rate_hz;       /* the output rate received, Hz (0: not measured yet) */
} device_node;

typedef struct device_ops {
	const char *name; /* "swinglab": --device, the node key `device` */
	int one_sensor;   /* 1: one sensor per port, no ids of its own */
	/* A fresh parser state, or NULL when out of memory. */
	void *(*create)(void);
	void (*destroy)(void *st);
	/* How many bytes feed() takes now (its buffer's room): a caller
	 * reads no more than this from the port, so nothing is dropped. */
	size_t (*room)(const void *st);
	/* Take up to n bytes; returns how many were taken. */
	size_t (*feed)(void *st, const uint8_t *p, size_t n);
	/* The host time (s, io/live.h live_now) at which the bytes fed next
	 * arrived, for a device whose time is its arrival times (WitMotion
	 * without its time packet); NULL for devices with a clock of their
	 * own. */
	void (*arrival)(void *st, double now_s);
	/* The next event from the bytes fed so far: 1 and *ev, or 0. */
	int (*next)(void *st, device_event *ev);
	/* The port went away: what is buffered is complete or never will be
	 * (an incomplete start is garbage); the next bytes are a new stream. */
	void (*end)(void *st);
	/* Drop the bytes still pending after end() and draining next() (a
	 * partial packet of the old connection must not be glued to the
	 * new one; they count as garbage). Counters and node state stay. */
	void (*reset)(void *st);
	void (*counters)(const void *st, device_counters *c);
	/* The state of node id: 1 and *out, or 0 if never heard. */
	int (*node)(const void *st, uint8_t id, device_node *out);
	/* The bytes to send when the port opens (configure = 0: none, leave
	 * the sensor as it is), at baud; returns their count (<= cap). */
	size_t (*open_bytes)(int configure, int baud, uint8_t *out, size_t cap);
} device_ops;

/* Protocol v1 (io/device_swinglab.c). Its state is a protocol_stream
 * (io/protocol.h), for callers that show v1's own counters. */
extern const device_ops device_swinglab;
/* The WitMotion serial protocol (io/device_witmotion.c): one sensor, its
 * state a witmotion_stream. Open bytes: unlock, the fastest rate the baud
 * carries (200 Hz at 115200 and above), time + acceleration + rate +
 * field; never a save to flash. */
extern const device_ops device_witmotion;
/* x-IMU3 (io/device_ximu3.c): one sensor, its state an ximu3_stream.
 * Open bytes: a ping, which identifies the device and changes nothing. */
extern const device_ops device_ximu3;

/* The node state of a one-sensor device's only node (id 1) with the
 * fixed full scales of its make and what it delivered so far: the rest
 * (magnetometer, rate, model) is the caller's to fill. */
void device_node_one_sensor(device_node *out, double acc_range_g, double gyro_range_dps, uint64_t samples,
			    uint64_t lost);

/* The table for a --device name ("swinglab", "witmotion", "ximu3"), or
 * NULL if none. "auto" gives NULL too: recognition from the bytes is the
 * caller's (io/live.c with io/devdetect.h). */
const device_ops *device_by_name(const char *name);

/* The names device_by_name() knows, for messages: "swinglab, witmotion,
 * ximu3". */
const char *device_names(void);

#endif
