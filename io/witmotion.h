/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: the WitMotion standard serial protocol (WT901, WT901C,
 * BWT901CL, HWT905; shared/spec/devices.md).
 *
 * Every output packet is 11 bytes: 0x55, a type byte, four signed 16-bit
 * little-endian words and a checksum, the low byte of the sum of the ten
 * bytes before it. One output period sends its packets in a fixed,
 * ascending type order (0x50 time, 0x51 acceleration, 0x52 angular rate,
 * 0x53 angles, 0x54 field, 0x59 quaternion; only the enabled ones).
 *
 * Three layers:
 *  - witmotion_parse(): a pure function over a byte span, like
 *    protocol_parse(): VALID (one packet with a good checksum), INVALID
 *    (garbage up to the next 0x55, or a bad checksum: then ONE byte is
 *    consumed, so that a real packet starting inside the fake one is
 *    found) or NEED_MORE. Never reads past the span, never allocates.
 *  - witmotion_clock: the arrival-time smoother for sensors whose time
 *    packet is off: fed with the host time of each period, it returns a
 *    uniformly spaced time at the sensor's steady period, estimated
 *    online. Pure arithmetic, no clock reads.
 *  - witmotion_stream: a fixed ring (allocated at _new) that takes
 *    arbitrary chunks with their arrival time, assembles one sample per
 *    output period and counts everything. A sample is the acceleration,
 *    angular rate and (when the sensor sends it) field of ONE period;
 *    when a packet of the period was lost, the sample is dropped and
 *    counted as lost, never completed from another period.
 *
 * And the host-to-sensor configuration commands (5 bytes FF AA REG LO HI);
 * for simulated sensors (io/nodesim), the encoders and what a sensor does
 * with those commands (witmotion_sim_config).
 *
 * Ownership: a witmotion_stream is owned by the caller
 * (witmotion_stream_free). Nothing here blocks, prints or reads a clock.
 */
#ifndef SWL_IO_WITMOTION_H
#define SWL_IO_WITMOTION_H

#include <stddef.h>
#include <stdint.h>

#include "core/base/sample.h"

#define WITMOTION_SYNC 0x55
#define WITMOTION_PACKET_LEN 11
#define WITMOTION_CMD_LEN 5
#define WITMOTION_TYPE_TIME 0x50
#define WITMOTION_TYPE_ACC 0x51
#define WITMOTION_TYPE_GYRO 0x52
#define WITMOTION_TYPE_ANGLE 0x53
#define WITMOTION_TYPE_MAG 0x54
#define WITMOTION_TYPE_QUAT 0x59
#define WITMOTION_ACC_RANGE_G 16.0     /* fixed output scaling */
#define WITMOTION_GYRO_RANGE_DPS 2000.0
#define WITMOTION_MAG_UT_PER_COUNT 0.1 /* unless a calibration fits a scale */

/* Content register bits (register 0x02). */
#define WITMOTION_CONTENT_TIME (1u << 0)
#define WITMOTION_CONTENT_ACC (1u << 1)
#define WITMOTION_CONTENT_GYRO (1u << 2)
#define WITMOTION_CONTENT_ANGLE (1u << 3)
#define WITMOTION_CONTENT_MAG (1u << 4)
/* time + acceleration + rate + field: FF AA 02 17 00 */
#define WITMOTION_CONTENT_SWINGLAB 0x17u

enum witmotion_result {
	WITMOTION_INVALID = -1,  /* *consumed bytes are no packet: see pk->error */
	WITMOTION_NEED_MORE = 0, /* nothing consumed; give more bytes */
	WITMOTION_VALID = 1,     /* *consumed (11) bytes were one packet */
};

enum witmotion_error {
	WITMOTION_ERR_GARBAGE = 1, /* bytes before the next 0x55 (all consumed) */
	WITMOTION_ERR_CHECKSUM,    /* 0x55 and 10 bytes, wrong sum (1 byte consumed) */
};

typedef struct witmotion_packet {
	uint8_t type;      /* 0x50.. (VALID) */
	uint8_t data[8];   /* the eight payload bytes, as sent */
	int16_t v[4];      /* the payload as four little-endian int16 words */
	int error;         /* enum witmotion_error (INVALID) */
} witmotion_packet;

/* The checksum of a packet: low byte of the sum of p[0..9]. */
uint8_t witmotion_checksum(const uint8_t *p);

/* Parse the bytes at the start of [buf, buf + n). Returns VALID with *pk
 * filled, INVALID with pk->error set, or NEED_MORE; *consumed is the
 * number of bytes to drop (>= 1 for VALID/INVALID, 0 for NEED_MORE).
 * Garbage runs are consumed in one INVALID result up to the next 0x55.
 * Pure; never reads past n. */
int witmotion_parse(const uint8_t *buf, size_t n, witmotion_packet *pk, size_t *consumed);

/* The sensor's clock from a time packet (0x50: year-2000, month, day,
 * hour, minute, second, milliseconds LE16), in ms since midnight of its
 * day (0..86399999). Returns SWL_ERR_DATA (negative) for a field out of
 * range (hour > 23, minute/second > 59, ms > 999). */
long witmotion_time_ms(const witmotion_packet *pk);

/* ---- configuration (host to sensor) ------------------------------------ */

/* Each writes the 5-byte command into out and returns 5, or SWL_ERR_ARG.
 * Unlock must precede the others (it holds about 10 s). Save rewrites the
 * sensor's flash: send it only when the user asked for it. */
int witmotion_cmd_unlock(uint8_t out[WITMOTION_CMD_LEN]);        /* FF AA 69 88 B5 */
int witmotion_cmd_save(uint8_t out[WITMOTION_CMD_LEN]);          /* FF AA 00 00 00 */
/* Output rate: hz one of 10, 20, 50, 100, 125, 200 (codes 06 07 08 09 0A
 * 0B); other rates are SWL_ERR_ARG. */
int witmotion_cmd_rate(uint8_t out[WITMOTION_CMD_LEN], int hz);
/* Output content: a mask of WITMOTION_CONTENT_* (FF AA 02 LO HI). */
int witmotion_cmd_content(uint8_t out[WITMOTION_CMD_LEN], unsigned content);

/* The rate in Hz of a rate register code (06..0B), 0 for any other. */
int witmotion_rate_from_code(uint8_t code);

/* ---- encoding, for simulated sensors (io/nodesim) ------------------------ */

/* One packet: 0x55, type, v as little-endian words, the checksum. Returns 11. */
size_t witmotion_encode_packet(uint8_t out[WITMOTION_PACKET_LEN], uint8_t type, const int16_t v[4]);

/* One output period of s as a sensor with this content mask
 * (WITMOTION_CONTENT_*) sends it: time (t_ms since midnight, date
 * 2026-01-01), acceleration, rate, angles (zero: we do not fuse here),
 * field, in that order, each enabled one; readings quantised to the
 * fixed scales and clamped (a clamped reading is at full scale, as the
 * sensor's would be); temperature 25 C. out needs room for 5 packets.
 * Returns the bytes written. */
size_t witmotion_encode_period(uint8_t *out, const swl_sample *s, unsigned content, long t_ms);

/* What a simulated sensor does with the bytes a host sends it: FF AA REG
 * LO HI commands, found in any chunking; unlock holds WITMOTION_UNLOCK_S,
 * rate (0x03) and content (0x02) change only while unlocked; save (0x00)
 * is counted (a simulator has no flash); everything else is ignored and
 * counted. Plain value, pure. */
#define WITMOTION_UNLOCK_S 10.0
typedef struct witmotion_sim_config {
	int rate_hz;            /* output rate now */
	unsigned content;       /* WITMOTION_CONTENT_* now */
	double unlocked_until;  /* host s */
	uint8_t cmd[WITMOTION_CMD_LEN];
	int n_cmd;              /* bytes of a command received so far */
	long applied, saves, ignored_locked, ignored_other;
} witmotion_sim_config;

void witmotion_sim_config_init(witmotion_sim_config *c, int rate_hz, unsigned content);

/* Take n bytes the host sent at host time now_s. Returns how many
 * commands changed the rate or the content. */
int witmotion_sim_config_take(witmotion_sim_config *c, const uint8_t *p, size_t n, double now_s);

/* ---- arrival-time smoother --------------------------------------------- */

/* Without the time packet the only clock is the host's arrival times,
 * which carry the link's jitter (USB latency timers, Bluetooth bursts:
 * several periods arrive at once, never early). The smoother fits the
 * line t = offset + period * k over the period index k by least squares
 * with exponential forgetting (about WITMOTION_CLOCK_WINDOW periods), and
 * returns the line's value at each k: uniform spacing, the period
 * estimated online, a late burst spread out. A silence longer than
 * WITMOTION_CLOCK_GAP_S advances k by the periods it spans (a link that
 * dropped); shorter gaps are taken as jitter. Plain value; zero it (or
 * witmotion_clock_reset) to start. */
#define WITMOTION_CLOCK_WINDOW 1000.0
#define WITMOTION_CLOCK_GAP_S 0.25
#define WITMOTION_CLOCK_WARMUP 50 /* samples before the fitted slope is used */
typedef struct witmotion_clock {
	long n;            /* updates so far */
	double t0;         /* first arrival, s: the origin of the sums */
	double k;          /* index of the last period since t0 */
	/* exponentially weighted sums over (x = k - this->k, y = t - t0) */
	double s1, sx, sy, sxx, sxy;
	double period;     /* current estimate, s (0 until known) */
	double last_out;   /* the time returned last, s */
} witmotion_clock;

void witmotion_clock_reset(witmotion_clock *c);

/* Feed the host arrival time (s) of one period's sample; periods is how
 * many output periods passed since the previous call (1, or 1 + samples
 * dropped between; 0 counts as 1). nominal_period_s (> 0) is the period
 * the sensor was asked for, used until the data give their own (pass 0
 * when unknown: then the first two arrivals set it). Returns the smoothed
 * time of this sample, s on the host axis, always later than the one
 * before. */
double witmotion_clock_update(witmotion_clock *c, double arrival_s, unsigned periods,
			      double nominal_period_s);

/* ---- stateful stream ---------------------------------------------------- */

typedef struct witmotion_counters {
	uint64_t bytes;           /* bytes fed */
	uint64_t packets;         /* packets with a good checksum */
	uint64_t samples;         /* samples delivered */
	uint64_t checksum_errors; /* bad checksums (one per rescan that hit a fake 0x55) */
	uint64_t garbage_bytes;   /* bytes in no valid packet */
	uint64_t unknown_types;   /* good packets of a type the protocol lists not (skipped) */
	uint64_t unused_packets;  /* angles (0x53), quaternions (0x59): valid, not used */
	uint64_t lost_samples;    /* periods dropped: a packet lost, or incomplete */
	uint64_t bad_time;        /* time packets with fields out of range (period dropped) */
	uint64_t sync_periods;    /* periods before the first whole one (stream start) */
} witmotion_counters;

/* A delivered sample. sample.t is node_t_us in s. node_t_us is the
 * sensor's millisecond clock (unwrapped over midnight) when it sends the
 * time packet, else the smoothed arrival time (host axis) in us. */
typedef struct witmotion_event {
	swl_sample sample;
	int64_t node_t_us;
	int sensor_clock;      /* 1: node_t_us from the time packet */
	double temperature_c;  /* from the acceleration packet */
} witmotion_event;

typedef struct witmotion_stream witmotion_stream;

/* Create a stream for the sensor that the host calls node (1..255), with
 * a ring of ring_size bytes (>= 256; 4096 is plenty). nominal_rate_hz is
 * the output rate asked of the sensor (0 when unknown), a hint for the
 * arrival-time smoother. Returns NULL when out of memory or node is 0. */
witmotion_stream *witmotion_stream_new(size_t ring_size, uint8_t node, double nominal_rate_hz);
void witmotion_stream_free(witmotion_stream *ws);

/* Copy up to n bytes that arrived at host time arrival_s (s) into the
 * ring; returns how many were taken (fewer when the ring is full: call
 * witmotion_stream_next until it returns 0, then feed the rest). Never
 * allocates. */
size_t witmotion_stream_feed(witmotion_stream *ws, const uint8_t *p, size_t n, double arrival_s);

/* How many bytes witmotion_stream_feed would take now. */
size_t witmotion_stream_room(const witmotion_stream *ws);

/* Parse what the ring holds. Returns 1 with *ev filled for each sample
 * assembled, 0 when it needs more bytes. Everything else is counted. */
int witmotion_stream_next(witmotion_stream *ws, witmotion_event *ev);

/* The byte stream ended (port closed): the partial packet pending is
 * garbage and the open period is closed (delivered when whole, counted
 * lost otherwise) by the next witmotion_stream_next. */
void witmotion_stream_end(witmotion_stream *ws);

/* Drop the pending bytes and the open period (after a reconnect); they
 * count as garbage and the period as lost. Counters stay. */
void witmotion_stream_reset_bytes(witmotion_stream *ws);

const witmotion_counters *witmotion_stream_counters(const witmotion_stream *ws);

/* The packet types one whole period holds (a mask of 1 << (type - 0x50)
 * over 0x50..0x5F), learnt from the data; 0 until the first period. */
unsigned witmotion_stream_content(const witmotion_stream *ws);

/* The output rate received, Hz, from the spacing of the delivered
 * samples (0 until two). */
double witmotion_stream_rate_hz(const witmotion_stream *ws);

#endif
