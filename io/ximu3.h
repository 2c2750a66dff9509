/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: the x-IMU3 (x-io Technologies) communication protocol,
 * data messages and the JSON commands (shared/spec/devices.md; x-IMU3
 * User Manual, section 8 "Communication protocol").
 *
 * Every message ends with a line feed (0x0A) that never occurs inside
 * one:
 *  - ASCII data messages are CSV lines "I,timestamp_us,v1,...\r\n": the
 *    first field a capital letter naming the kind, the second the
 *    timestamp in microseconds.
 *  - Binary data messages are 0x80 + that letter, the timestamp as a
 *    64-bit little-endian unsigned integer, little-endian 32-bit floats,
 *    and the terminating 0x0A; inside, 0x0A is sent as DB DC and 0xDB as
 *    DB DD (SLIP byte stuffing with END = 0x0A, manual 8.2.1).
 *  - Commands and their responses are one-key JSON objects on a line
 *    ({"ping":null}).
 * Kinds read: I inertial (gyroscope xyz deg/s, accelerometer xyz g), M
 * magnetometer (xyz, a.u.), H high-g accelerometer (xyz g). The others
 * (quaternions, temperature, battery, notifications, ...) are skipped and
 * counted.
 *
 * Messages carry no checksum: a message that does not parse, has the
 * wrong number of fields, a value that is not finite, or a timestamp that
 * goes back is dropped and counted; that is the whole error detection.
 *
 * Two layers, as io/protocol.h:
 *  - ximu3_parse(): pure, over a byte span: VALID / INVALID / NEED_MORE,
 *    never reads past the span, never allocates.
 *  - ximu3_stream: a fixed ring (allocated at _new) fed in chunks; it
 *    merges the slower magnetometer (a sample carries the latest field
 *    not older than one field period, else none) and fills the main
 *    accelerometer's saturated axes from the high-g reading of the same
 *    instant, and counts everything.
 *
 * And the encoders a simulated x-IMU3 (io/nodesim) writes with, the
 * one-key command builder and the ping response parser.
 *
 * Ownership: an ximu3_stream is owned by the caller (ximu3_stream_free).
 * Nothing here blocks or prints.
 */
#ifndef SWL_IO_XIMU3_H
#define SWL_IO_XIMU3_H

#include <stddef.h>
#include <stdint.h>

#include "core/base/sample.h"

#define XIMU3_END 0x0A
#define XIMU3_ESC 0xDB
#define XIMU3_ESC_END 0xDC
#define XIMU3_ESC_ESC 0xDD
#define XIMU3_MSG_MAX 512       /* longest message, line feed included */
/* Full scales: x-IMU3 User Manual v1.7, 3.3.1 and 3.3.2 (accelerometer
 * +-24 g, 16-bit, 732 ug); a reading there is saturated. */
#define XIMU3_ACC_RANGE_G 24.0
#define XIMU3_GYRO_RANGE_DPS 2000.0
/* The magnetometer's unit: "1 a.u. is equal to the magnitude of the
 * ambient magnetic field during calibration, approximately 50 uT" (3.3.3,
 * note 2): a scale for ximu3_stream_new when uT are wanted. */
#define XIMU3_MAG_UT_PER_AU 50.0
#define XIMU3_TEXT_MAX 96       /* ping response strings, NUL included */

enum ximu3_result {
	XIMU3_INVALID = -1,  /* *consumed bytes are dropped: see msg->error */
	XIMU3_NEED_MORE = 0, /* nothing consumed; give more bytes */
	XIMU3_VALID = 1,     /* *consumed bytes were one message */
};

enum ximu3_kind {
	XIMU3_MSG_INERTIAL = 1, /* I: v[0..2] gyroscope deg/s, v[3..5] accelerometer g */
	XIMU3_MSG_MAG,          /* M: v[0..2] a.u. */
	XIMU3_MSG_HIGHG,        /* H: v[0..2] g */
	XIMU3_MSG_OTHER,        /* another data message (skipped) */
	XIMU3_MSG_JSON,         /* a command or response line: msg->text */
};

enum ximu3_error {
	XIMU3_ERR_GARBAGE = 1, /* a line that starts no message (line consumed) */
	XIMU3_ERR_PARSE,       /* a field that is not a number, bad byte stuffing */
	XIMU3_ERR_FIELDS,      /* wrong number of fields / binary length */
	XIMU3_ERR_VALUE,       /* a value that is not finite */
	XIMU3_ERR_LONG,        /* XIMU3_MSG_MAX bytes without a line feed */
};

typedef struct ximu3_msg {
	int kind;            /* enum ximu3_kind (VALID) */
	int error;           /* enum ximu3_error (INVALID) */
	int binary;          /* 1 for a binary message */
	char letter;         /* 'I', 'M', 'H', ... (data messages) */
	uint64_t t_us;       /* device timestamp, us (data messages) */
	double v[6];         /* values, see enum ximu3_kind */
	size_t text_off;     /* JSON: the line, '{' on, within the parsed span */
	size_t text_len;     /* JSON: its length without the line end */
} ximu3_msg;

/* Parse the message at the start of [buf, buf + n). Returns VALID with
 * *msg filled, INVALID with msg->error set, or NEED_MORE; *consumed is
 * the number of bytes to drop (>= 1 for VALID/INVALID, 0 for NEED_MORE),
 * always through the line feed that ends the message (a bad message
 * costs only itself). Pure; never reads past n. */
int ximu3_parse(const uint8_t *buf, size_t n, ximu3_msg *msg, size_t *consumed);

/* ---- encoding, for simulated sensors (io/nodesim) ---------------------- */

/* A data message of kind letter ('I', 'M', 'H') at t_us with its nv
 * values (6 for I, 3 for M and H), as the device sends it: ASCII
 * "I,t,v1,...\r\n" with four decimals (LC_NUMERIC must be "C", as it is
 * in this program), or binary 0x80 + letter, the timestamp and
 * little-endian floats, byte-stuffed, with the terminating line feed.
 * Returns the length, or SWL_ERR_ARG when cap is too small or nv wrong. */
int ximu3_encode_ascii(char *out, size_t cap, char letter, uint64_t t_us, const double *v, int nv);
int ximu3_encode_binary(uint8_t *out, size_t cap, char letter, uint64_t t_us, const double *v, int nv);

/* Write the one-key command {"key":null} and its line feed into out (cap
 * bytes, NUL-terminated). key: letters only ("ping", "strobe"). Returns
 * the length without the NUL, or SWL_ERR_ARG (bad key, too small). */
int ximu3_command(char *out, size_t cap, const char *key);

/* What a ping response says about the device. */
typedef struct ximu3_ping {
	char interface[XIMU3_TEXT_MAX];      /* "USB", "Bluetooth", ... */
	char device_name[XIMU3_TEXT_MAX];    /* "x-IMU3" */
	char serial_number[XIMU3_TEXT_MAX];  /* "0123-4567-89AB-CDEF" */
} ximu3_ping;

/* Parse a ping response line (n bytes, without the line end), e.g.
 * {"ping":{"interface":"USB","deviceName":"x-IMU3","serialNumber":"0123"}}.
 * Whitespace between tokens is allowed, keys in any order, unknown keys
 * of string value ignored. Returns 0, or SWL_ERR_DATA (not a ping
 * response, a string too long, a key missing). Pure. */
int ximu3_ping_parse(const char *line, size_t n, ximu3_ping *out);

/* ---- stateful stream ------------------------------------------------------ */

typedef struct ximu3_counters {
	uint64_t bytes;         /* bytes fed */
	uint64_t messages;      /* valid messages of every kind */
	uint64_t samples;       /* samples delivered */
	uint64_t bad_parse;     /* dropped: did not parse */
	uint64_t bad_fields;    /* dropped: wrong number of fields */
	uint64_t bad_value;     /* dropped: a value not finite */
	uint64_t time_back;     /* dropped: timestamp not after the last of its kind */
	uint64_t long_lines;    /* dropped: over XIMU3_MSG_MAX bytes */
	uint64_t garbage_bytes; /* bytes of every dropped message and line */
	uint64_t other;         /* valid data messages of other kinds (skipped) */
	uint64_t json;          /* command responses */
	uint64_t mag;           /* magnetometer messages */
	uint64_t highg;         /* high-g messages */
	uint64_t highg_fills;   /* accelerometer axes filled from high-g */
} ximu3_counters;

/* A delivered sample: sample.t is node_t_us in s (the device clock). */
typedef struct ximu3_event {
	swl_sample sample;
	int64_t node_t_us;
} ximu3_event;

typedef struct ximu3_stream ximu3_stream;

/* Create a stream for the sensor the host calls node (1..255) with a
 * ring of ring_size bytes (>= 2 * XIMU3_MSG_MAX). mag_ut_per_unit scales
 * the magnetometer's a.u. to uT (> 0: XIMU3_MAG_UT_PER_AU for uT, 1 keeps
 * the device's numbers).
 * Returns NULL when out of memory or an argument is out of range. */
ximu3_stream *ximu3_stream_new(size_t ring_size, uint8_t node, double mag_ut_per_unit);
void ximu3_stream_free(ximu3_stream *xs);

/* Copy up to n bytes in; returns how many were taken (fewer when full:
 * call ximu3_stream_next until it returns 0, then feed the rest). */
size_t ximu3_stream_feed(ximu3_stream *xs, const uint8_t *p, size_t n);

/* How many bytes ximu3_stream_feed would take now. */
size_t ximu3_stream_room(const ximu3_stream *xs);

/* Parse what the ring holds. Returns 1 with *ev filled for each sample,
 * 0 when it needs more bytes. An inertial sample with a saturated axis
 * waits for the high-g message of its instant (or the next inertial one)
 * before it is delivered. */
int ximu3_stream_next(ximu3_stream *xs, ximu3_event *ev);

/* The byte stream ended: a partial message is garbage and a sample
 * waiting for its high-g reading is delivered as it is. */
void ximu3_stream_end(ximu3_stream *xs);

/* Drop the pending bytes (reconnect): they count as garbage. */
void ximu3_stream_reset_bytes(ximu3_stream *xs);

const ximu3_counters *ximu3_stream_counters(const ximu3_stream *xs);

/* The last ping response seen, or NULL. */
const ximu3_ping *ximu3_stream_identity(const ximu3_stream *xs);

/* The magnetometer's period as measured, us (0 until two messages). */
double ximu3_stream_mag_period_us(const ximu3_stream *xs);

/* The inertial messages' rate as measured from their timestamps, Hz (0
 * until two). */
double ximu3_stream_rate_hz(const ximu3_stream *xs);

#endif
