/* SPDX-License-Identifier: MIT */
/* swinglab io: device recognition from bytes (see devdetect.h). */
#include <config.h>

#include <string.h>

#include "io/devdetect.h"
#include "io/protocol.h"
#include "io/witmotion.h"
#include "io/ximu3.h"

/* The winner must cover this share of the bytes... */
#define MIN_COVER 0.5
/* ...and decode this many times the messages of the runner-up. */
#define MARGIN 4

/* One parser step at the start of [p, p + n): returns 1 for a message
 * that counts as evidence of the device, 0 for bytes that do not, -1 when
 * the parser needs more; *used is what it consumed, and *flags gets 1 for
 * a text message, 2 for a binary one. */
typedef int (*scan_step)(const uint8_t *p, size_t n, size_t *used, int *flags);

static int step_swinglab(const uint8_t *p, size_t n, size_t *used, int *flags)
{
	protocol_msg m;
	int res = protocol_parse(p, n, &m, used);
	if (res != PROTOCOL_VALID)
		return res == PROTOCOL_NEED_MORE ? -1 : 0;
	*flags |= m.kind >= PROTOCOL_MSG_ASCII_IMU ? 1 : 2;
	return 1;
}

static int step_witmotion(const uint8_t *p, size_t n, size_t *used, int *flags)
{
	witmotion_packet pk;
	int res = witmotion_parse(p, n, &pk, used);
	if (res != WITMOTION_VALID)
		return res == WITMOTION_NEED_MORE ? -1 : 0;
	*flags |= 2;
	/* Only the output types of a period count as evidence. */
	return pk.type >= WITMOTION_TYPE_TIME && pk.type <= 0x5F;
}

static int step_ximu3(const uint8_t *p, size_t n, size_t *used, int *flags)
{
	ximu3_msg m;
	int res = ximu3_parse(p, n, &m, used);
	if (res != XIMU3_VALID)
		return res == XIMU3_NEED_MORE ? -1 : 0;
	*flags |= m.kind != XIMU3_MSG_JSON && m.binary ? 2 : 1;
	return 1;
}

/* Run one parser over the whole buffer; returns the flags it saw. */
static int scan(const uint8_t *buf, size_t n, scan_step step, int kind, devdetect_result *r)
{
	int flags = 0;
	size_t off = 0;
	while (off < n) {
		size_t used = 0;
		int f = 0;
		int res = step(buf + off, n - off, &used, &f);
		flags |= f;
		if (res < 0 || used == 0)
			break;
		if (res > 0) {
			r->messages[kind]++;
			r->valid_bytes[kind] += used;
			if (kind == DEVDETECT_SWINGLAB && (f & 2))
				r->crc_frames++;
		}
		off += used;
	}
	return flags;
}

int devdetect_guess(const uint8_t *buf, size_t n, devdetect_result *r)
{
	memset(r, 0, sizeof *r);
	int flags[DEVDETECT_KINDS] = {0};
	flags[DEVDETECT_SWINGLAB] = scan(buf, n, step_swinglab, DEVDETECT_SWINGLAB, r);
	flags[DEVDETECT_WITMOTION] = scan(buf, n, step_witmotion, DEVDETECT_WITMOTION, r);
	flags[DEVDETECT_XIMU3] = scan(buf, n, step_ximu3, DEVDETECT_XIMU3, r);
	int best = DEVDETECT_NONE;
	long second = 0;
	for (int k = DEVDETECT_SWINGLAB; k < DEVDETECT_KINDS; k++) {
		if (best == DEVDETECT_NONE || r->messages[k] > r->messages[best]) {
			if (best != DEVDETECT_NONE)
				second = r->messages[best];
			best = k;
		} else if (r->messages[k] > second) {
			second = r->messages[k];
		}
	}
	double cover = n ? (double)r->valid_bytes[best] / (double)n : 0;
	/* A CRC-16 holds for one garbage frame in 65536, an 8-bit sum or a
	 * CSV line for far more: protocol v1 binary frames are evidence
	 * sooner (a node that has sent its INFO and a first sample). */
	long need = best == DEVDETECT_SWINGLAB && r->crc_frames >= DEVDETECT_MIN_CRC_FRAMES
			    ? DEVDETECT_MIN_CRC_FRAMES
			    : DEVDETECT_MIN_MESSAGES;
	if (r->messages[best] >= need && cover >= MIN_COVER &&
	    r->messages[best] >= MARGIN * second) {
		r->status = DEVDETECT_FOUND;
		r->kind = best;
		r->confidence = cover;
		r->ascii = flags[best] & 1;
		r->binary = flags[best] >> 1 & 1;
		return r->status;
	}
	r->status = n >= DEVDETECT_ENOUGH_BYTES ? DEVDETECT_UNKNOWN : DEVDETECT_NEED_MORE;
	return r->status;
}

static const char *const kind_names[DEVDETECT_KINDS] = {"unknown", "swinglab", "witmotion", "ximu3"};

const char *devdetect_kind_name(int kind)
{
	return kind > DEVDETECT_NONE && kind < DEVDETECT_KINDS ? kind_names[kind] : kind_names[0];
}

int devdetect_kind_from_name(const char *name)
{
	if (!strcmp(name, "auto"))
		return DEVDETECT_NONE;
	for (int k = DEVDETECT_SWINGLAB; k < DEVDETECT_KINDS; k++)
		if (!strcmp(name, kind_names[k]))
			return k;
	return -1;
}
