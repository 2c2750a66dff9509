/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: what a port speaks, told from its first bytes
 * (shared/spec/devices.md, "Telling the devices apart").
 *
 * devdetect_guess() runs every parser this program has over the same
 * bytes (protocol v1 binary frames and $IMU/$INF lines, WitMotion
 * packets, x-IMU3 ASCII and binary messages and JSON lines) and counts
 * what each decodes. A device is recognised when its parser decoded at
 * least DEVDETECT_MIN_MESSAGES messages and covers most of the bytes, and
 * no other parser comes close: every parser accepts a little by chance
 * (an 8-bit WitMotion checksum holds for one garbage packet in 256), none
 * decodes a stream of another device. Protocol v1 binary frames carry a
 * CRC-16, so DEVDETECT_MIN_CRC_FRAMES of them are enough.
 *
 * Pure: one call over one buffer, no state, no allocation; never reads
 * past n. The caller keeps the bytes of the first 0.5 s (or more) and
 * decides what NEED_MORE means after the 3 s of the spec.
 */
#ifndef SWL_IO_DEVDETECT_H
#define SWL_IO_DEVDETECT_H

#include <stddef.h>
#include <stdint.h>

#define DEVDETECT_MIN_MESSAGES 4
#define DEVDETECT_MIN_CRC_FRAMES 2 /* protocol v1 binary frames: CRC-16 checked */
#define DEVDETECT_ENOUGH_BYTES 4096 /* this much and nothing known: UNKNOWN */

enum devdetect_kind {
	DEVDETECT_NONE = 0,
	DEVDETECT_SWINGLAB,  /* protocol v1 (frames and/or $ lines) */
	DEVDETECT_WITMOTION,
	DEVDETECT_XIMU3,
	DEVDETECT_KINDS
};

enum devdetect_status {
	DEVDETECT_NEED_MORE = 0, /* not enough evidence yet */
	DEVDETECT_FOUND = 1,     /* result->kind says what */
	DEVDETECT_UNKNOWN = 2,   /* DEVDETECT_ENOUGH_BYTES and nothing known */
};

typedef struct devdetect_result {
	int status;                       /* enum devdetect_status */
	int kind;                         /* enum devdetect_kind (FOUND) */
	double confidence;                /* share of the bytes the winner decoded, 0..1 */
	long messages[DEVDETECT_KINDS];   /* valid messages per kind */
	size_t valid_bytes[DEVDETECT_KINDS];
	int ascii;                        /* SWINGLAB/XIMU3: text lines seen */
	int binary;                       /* SWINGLAB/XIMU3: binary messages seen */
	long crc_frames;                  /* protocol v1 binary frames (CRC-16) */
} devdetect_result;

/* Look at [buf, buf + n) and fill *r. Returns r->status. */
int devdetect_guess(const uint8_t *buf, size_t n, devdetect_result *r);

/* The device family's name as the recording's node line writes it
 * ("swinglab", "witmotion", "ximu3"); "unknown" for NONE. Static. */
const char *devdetect_kind_name(int kind);

/* Parse a family name (the --device values; "auto" is NONE). Returns the
 * kind, or -1 when the name is none of them. */
int devdetect_kind_from_name(const char *name);

#endif
