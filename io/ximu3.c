/* SPDX-License-Identifier: MIT */
/* swinglab io: x-IMU3 messages (see ximu3.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/numparse.h"
#include "io/bytering.h"
#include "io/ximu3.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define BIN_HEADER 9 /* type byte and the 64-bit timestamp */

/* The values a data message of this letter carries (-1: not read here). */
static int values_of(char letter)
{
	switch (letter) {
	case 'I': return 6;
	case 'M': return 3;
	case 'H': return 3;
	default: return -1;
	}
}

static int kind_of(char letter)
{
	switch (letter) {
	case 'I': return XIMU3_MSG_INERTIAL;
	case 'M': return XIMU3_MSG_MAG;
	case 'H': return XIMU3_MSG_HIGHG;
	default: return XIMU3_MSG_OTHER;
	}
}

static int fail(ximu3_msg *m, int error)
{
	m->error = error;
	return XIMU3_INVALID;
}

/* Undo the byte stuffing of [p, p + n) into out (room for n). Returns the
 * unstuffed length, or -1 for an escape not followed by DC or DD. */
static long unstuff(const uint8_t *p, size_t n, uint8_t *out)
{
	size_t o = 0;
	for (size_t i = 0; i < n; i++) {
		if (p[i] != XIMU3_ESC) {
			out[o++] = p[i];
			continue;
		}
		if (++i >= n)
			return -1;
		if (p[i] == XIMU3_ESC_END)
			out[o++] = XIMU3_END;
		else if (p[i] == XIMU3_ESC_ESC)
			out[o++] = XIMU3_ESC;
		else
			return -1;
	}
	return (long)o;
}

static int parse_binary(const uint8_t *line, size_t len, ximu3_msg *m)
{
	uint8_t d[XIMU3_MSG_MAX];
	long dl = unstuff(line, len, d);
	m->binary = 1;
	if (dl <= 0)
		return fail(m, XIMU3_ERR_PARSE);
	m->letter = (char)(d[0] - 0x80);
	if (m->letter < 'A' || m->letter > 'Z')
		return fail(m, XIMU3_ERR_GARBAGE);
	if (dl < BIN_HEADER)
		return fail(m, XIMU3_ERR_FIELDS);
	m->t_us = 0;
	for (int i = 7; i >= 0; i--)
		m->t_us = (m->t_us << 8) | d[1 + i];
	m->kind = kind_of(m->letter);
	int nv = values_of(m->letter);
	if (nv < 0)
		return XIMU3_VALID; /* a kind not read here: its layout unchecked */
	if (dl != BIN_HEADER + 4 * nv)
		return fail(m, XIMU3_ERR_FIELDS);
	for (int i = 0; i < nv; i++) {
		const uint8_t *q = d + BIN_HEADER + 4 * i;
		uint32_t u = (uint32_t)q[0] | ((uint32_t)q[1] << 8) | ((uint32_t)q[2] << 16) |
			     ((uint32_t)q[3] << 24);
		float f;
		memcpy(&f, &u, sizeof f);
		if (!isfinite(f))
			return fail(m, XIMU3_ERR_VALUE);
		m->v[i] = f;
	}
	return XIMU3_VALID;
}

static int parse_ascii(const char *line, size_t len, ximu3_msg *m)
{
	const char *end = line + len;
	m->binary = 0;
	m->letter = line[0];
	m->kind = kind_of(m->letter);
	int nv = values_of(m->letter);
	int fields = 1;
	for (const char *p = line; p < end; p++)
		fields += *p == ',';
	if (fields < 2 || (nv >= 0 && fields != 2 + nv))
		return fail(m, XIMU3_ERR_FIELDS);
	const char *f = line + 2;
	const char *comma = memchr(f, ',', (size_t)(end - f));
	const char *fe = comma ? comma : end;
	long t;
	if (swl_parse_long(f, fe, &t) < 0 || t < 0)
		return fail(m, XIMU3_ERR_PARSE);
	m->t_us = (uint64_t)t;
	if (nv < 0)
		return XIMU3_VALID;
	for (int i = 0; i < nv; i++) {
		f = fe + 1;
		comma = memchr(f, ',', (size_t)(end - f));
		fe = comma ? comma : end;
		if (swl_parse_double(f, fe, &m->v[i]) < 0)
			return fail(m, XIMU3_ERR_PARSE);
		if (!isfinite(m->v[i]))
			return fail(m, XIMU3_ERR_VALUE);
	}
	return XIMU3_VALID;
}

int ximu3_parse(const uint8_t *buf, size_t n, ximu3_msg *m, size_t *consumed)
{
	*consumed = 0;
	m->error = 0;
	size_t look = n < XIMU3_MSG_MAX ? n : XIMU3_MSG_MAX;
	const uint8_t *lf = look ? memchr(buf, XIMU3_END, look) : NULL;
	if (!lf) {
		if (n < XIMU3_MSG_MAX)
			return XIMU3_NEED_MORE;
		*consumed = XIMU3_MSG_MAX;
		return fail(m, XIMU3_ERR_LONG);
	}
	size_t len = (size_t)(lf - buf);
	*consumed = len + 1;
	if (len == 0)
		return fail(m, XIMU3_ERR_GARBAGE);
	if (buf[0] >= 0x80)
		return parse_binary(buf, len, m);
	if (buf[len - 1] == '\r')
		len--; /* ASCII lines end CR LF */
	if (buf[0] == '{') {
		m->kind = XIMU3_MSG_JSON;
		m->text_off = 0;
		m->text_len = len;
		return XIMU3_VALID;
	}
	if (len >= 2 && buf[0] >= 'A' && buf[0] <= 'Z' && buf[1] == ',')
		return parse_ascii((const char *)buf, len, m);
	return fail(m, XIMU3_ERR_GARBAGE);
}

/* ---- encoding --------------------------------------------------------------- */

int ximu3_encode_ascii(char *out, size_t cap, char letter, uint64_t t_us, const double *v, int nv)
{
	if (values_of(letter) != nv)
		return SWL_ERR_ARG;
	int n = snprintf(out, cap, "%c,%llu", letter, (unsigned long long)t_us);
	for (int i = 0; i < nv && n >= 0 && (size_t)n < cap; i++)
		n += snprintf(out + n, cap - (size_t)n, ",%.4f", v[i]);
	if (n < 0 || (size_t)n + 2 >= cap)
		return SWL_ERR_ARG;
	memcpy(out + n, "\r\n", 3);
	return n + 2;
}

/* Append byte b to out[*o] stuffed; 0, or -1 when cap is reached. */
static int put_stuffed(uint8_t *out, size_t cap, size_t *o, uint8_t b)
{
	int esc = b == XIMU3_END || b == XIMU3_ESC;
	if (*o + (size_t)esc + 1 > cap)
		return -1;
	if (esc) {
		out[(*o)++] = XIMU3_ESC;
		b = b == XIMU3_END ? XIMU3_ESC_END : XIMU3_ESC_ESC;
	}
	out[(*o)++] = b;
	return 0;
}

int ximu3_encode_binary(uint8_t *out, size_t cap, char letter, uint64_t t_us, const double *v, int nv)
{
	if (values_of(letter) != nv)
		return SWL_ERR_ARG;
	uint8_t raw[BIN_HEADER + 4 * 6];
	size_t n = 0;
	raw[n++] = (uint8_t)(0x80 + letter);
	for (int i = 0; i < 8; i++)
		raw[n++] = (uint8_t)(t_us >> (8 * i));
	for (int i = 0; i < nv; i++) {
		float f = (float)v[i];
		uint32_t u;
		memcpy(&u, &f, sizeof u);
		for (int b = 0; b < 4; b++)
			raw[n++] = (uint8_t)(u >> (8 * b));
	}
	size_t o = 0;
	for (size_t i = 0; i < n; i++)
		if (put_stuffed(out, cap, &o, raw[i]) < 0)
			return SWL_ERR_ARG;
	if (o + 1 > cap)
		return SWL_ERR_ARG;
	out[o++] = XIMU3_END;
	return (int)o;
}

/* ---- commands ----------------------------------------------------------------- */

int ximu3_command(char *out, size_t cap, const char *key)
{
	size_t kl = strlen(key);
	if (kl == 0)
		return SWL_ERR_ARG;
	for (size_t i = 0; i < kl; i++)
		if (!((key[i] >= 'a' && key[i] <= 'z') || (key[i] >= 'A' && key[i] <= 'Z')))
			return SWL_ERR_ARG;
	size_t need = kl + 10; /* {"" :null} and \n */
	if (cap < need + 1)
		return SWL_ERR_ARG;
	memcpy(out, "{\"", 2);
	memcpy(out + 2, key, kl);
	memcpy(out + 2 + kl, "\":null}\n", 9); /* with the NUL */
	return (int)need;
}

/* A tiny reader for the one shape of the ping response: an object whose
 * "ping" holds an object of string values. */
typedef struct jscan {
	const char *p, *end;
} jscan;

static void ws_skip(jscan *j)
{
	while (j->p < j->end && (*j->p == ' ' || *j->p == '\t' || *j->p == '\r' || *j->p == '\n'))
		j->p++;
}

static int expect_char(jscan *j, char c)
{
	ws_skip(j);
	if (j->p >= j->end || *j->p != c)
		return -1;
	j->p++;
	return 0;
}

/* A JSON string into out (cap bytes, NUL-terminated); \u escapes refused. */
static int read_string(jscan *j, char *out, size_t cap)
{
	if (expect_char(j, '"') < 0)
		return -1;
	size_t o = 0;
	while (j->p < j->end && *j->p != '"') {
		char c = *j->p++;
		if ((unsigned char)c < 0x20)
			return -1;
		if (c == '\\') {
			if (j->p >= j->end)
				return -1;
			c = *j->p++;
			switch (c) {
			case '"': case '\\': case '/': break;
			case 'n': c = '\n'; break;
			case 't': c = '\t'; break;
			case 'r': c = '\r'; break;
			case 'b': c = '\b'; break;
			case 'f': c = '\f'; break;
			default: return -1;
			}
		}
		if (o + 1 >= cap)
			return -1;
		out[o++] = c;
	}
	if (j->p >= j->end)
		return -1;
	j->p++; /* the closing quote */
	out[o] = '\0';
	return 0;
}

int ximu3_ping_parse(const char *line, size_t n, ximu3_ping *out)
{
	jscan j = {line, line + n};
	char key[32], val[XIMU3_TEXT_MAX];
	memset(out, 0, sizeof *out);
	if (expect_char(&j, '{') < 0 || read_string(&j, key, sizeof key) < 0 ||
	    strcmp(key, "ping") != 0 || expect_char(&j, ':') < 0 || expect_char(&j, '{') < 0)
		return SWL_ERR_DATA;
	int have = 0;
	for (;;) {
		if (read_string(&j, key, sizeof key) < 0 || expect_char(&j, ':') < 0 ||
		    read_string(&j, val, sizeof val) < 0)
			return SWL_ERR_DATA;
		char *dst = !strcmp(key, "interface") ? out->interface
			    : !strcmp(key, "deviceName") ? out->device_name
			    : !strcmp(key, "serialNumber") ? out->serial_number : NULL;
		if (dst) {
			memcpy(dst, val, strlen(val) + 1);
			have |= dst == out->interface ? 1 : dst == out->device_name ? 2 : 4;
		}
		ws_skip(&j);
		if (j.p < j.end && *j.p == ',') {
			j.p++;
			continue;
		}
		break;
	}
	if (expect_char(&j, '}') < 0 || expect_char(&j, '}') < 0)
		return SWL_ERR_DATA;
	ws_skip(&j);
	if (j.p != j.end || have != 7)
		return SWL_ERR_DATA;
	return 0;
}

/* ---- stream ---------------------------------------------------------------------- */

/* A reading of one kind at one instant. */
typedef struct reading {
	int have;
	int64_t t_us;
	double v[3];
} reading;

struct ximu3_stream {
	bytering ring;
	int ended;
	uint8_t node;
	double mag_scale;
	int have_t[3];         /* I, M, H: for the timestamp order */
	int64_t last_t[3];
	double inertial_period_us, mag_period_us; /* 0 until measured */
	reading mag, mag_prev; /* the two latest fields */
	reading highg;
	int pending;           /* a saturated sample waiting for its high-g */
	ximu3_event pend;
	ximu3_event ready[2];  /* delivered in order by ximu3_stream_next */
	int n_ready;
	int have_identity;
	ximu3_ping identity;
	ximu3_counters c;
};

ximu3_stream *ximu3_stream_new(size_t ring_size, uint8_t node, double mag_ut_per_unit)
{
	if (node == 0 || !(mag_ut_per_unit > 0) || !isfinite(mag_ut_per_unit))
		return NULL;
	if (ring_size < 2 * XIMU3_MSG_MAX)
		ring_size = 2 * XIMU3_MSG_MAX;
	ximu3_stream *xs = calloc(1, sizeof *xs);
	if (!xs)
		return NULL;
	if (bytering_init(&xs->ring, ring_size) < 0) {
		free(xs);
		return NULL;
	}
	xs->node = node;
	xs->mag_scale = mag_ut_per_unit;
	return xs;
}

void ximu3_stream_free(ximu3_stream *xs)
{
	if (!xs)
		return;
	bytering_free(&xs->ring);
	free(xs);
}

size_t ximu3_stream_feed(ximu3_stream *xs, const uint8_t *p, size_t n)
{
	size_t took = bytering_feed(&xs->ring, p, n);
	if (took)
		xs->ended = 0;
	xs->c.bytes += took;
	return took;
}

size_t ximu3_stream_room(const ximu3_stream *xs) { return bytering_room(&xs->ring); }

void ximu3_stream_end(ximu3_stream *xs) { xs->ended = 1; }

void ximu3_stream_reset_bytes(ximu3_stream *xs)
{
	xs->c.garbage_bytes += bytering_clear(&xs->ring);
}

const ximu3_counters *ximu3_stream_counters(const ximu3_stream *xs) { return &xs->c; }
const ximu3_ping *ximu3_stream_identity(const ximu3_stream *xs)
{
	return xs->have_identity ? &xs->identity : NULL;
}
double ximu3_stream_mag_period_us(const ximu3_stream *xs) { return xs->mag_period_us; }

double ximu3_stream_rate_hz(const ximu3_stream *xs)
{
	return xs->inertial_period_us > 0 ? 1e6 / xs->inertial_period_us : 0;
}

/* A running estimate of a message period; gaps (lost messages, a link
 * that dropped) do not stretch it. */
static void track_period(double *period, int64_t dt)
{
	if (dt <= 0)
		return;
	if (*period <= 0)
		*period = (double)dt;
	else if (dt < 3.0 * *period)
		*period += 0.1 * ((double)dt - *period);
}

/* The field a sample at t carries: the latest not after t and not older
 * than one field period (measured; none until it is known). */
static void merge_mag(const ximu3_stream *xs, ximu3_event *ev)
{
	swl_sample *s = &ev->sample;
	const reading *r = NULL;
	if (xs->mag.have && xs->mag.t_us <= ev->node_t_us)
		r = &xs->mag;
	else if (xs->mag_prev.have && xs->mag_prev.t_us <= ev->node_t_us)
		r = &xs->mag_prev;
	if (r && xs->mag_period_us > 0 && (double)(ev->node_t_us - r->t_us) <= xs->mag_period_us) {
		for (int i = 0; i < 3; i++)
			s->mag[i] = r->v[i] * xs->mag_scale;
		return;
	}
	s->flags |= SWL_FLAG_MAG_MISSING;
	for (int i = 0; i < 3; i++)
		s->mag[i] = 0;
}

static void deliver(ximu3_stream *xs, ximu3_event *ev)
{
	merge_mag(xs, ev);
	xs->ready[xs->n_ready++] = *ev;
	xs->c.samples++;
}

/* How far apart a high-g and an inertial timestamp may be and still be
 * the same instant: half an inertial period (the sources have separate
 * sample clocks); the exact timestamp until the period is known. */
static double same_instant_us(const ximu3_stream *xs) { return 0.5 * xs->inertial_period_us; }

/* Fill the saturated accelerometer axes from the high-g reading if it is
 * of the sample's instant. Returns 1 when it was. */
static int fill_highg(ximu3_stream *xs, ximu3_event *ev)
{
	const reading *h = &xs->highg;
	if (!h->have || fabs((double)(h->t_us - ev->node_t_us)) > same_instant_us(xs))
		return 0;
	for (int i = 0; i < 3; i++)
		if (ev->sample.flags & SWL_FLAG_ACC_SAT(i)) {
			ev->sample.acc[i] = h->v[i] * SWL_GRAVITY;
			xs->c.highg_fills++;
		}
	return 1;
}

static int at_full_scale(double v, double range) { return fabs(v) >= range * (1.0 - 1e-4); }

static void take_inertial(ximu3_stream *xs, const ximu3_msg *m)
{
	if (xs->pending) { /* its high-g never came: as it is */
		xs->pending = 0;
		deliver(xs, &xs->pend);
	}
	ximu3_event ev;
	memset(&ev, 0, sizeof ev);
	swl_sample *s = &ev.sample;
	for (int i = 0; i < 3; i++) {
		s->gyro[i] = m->v[i] * M_PI / 180.0;
		s->acc[i] = m->v[3 + i] * SWL_GRAVITY;
		if (at_full_scale(m->v[i], XIMU3_GYRO_RANGE_DPS))
			s->flags |= SWL_FLAG_GYRO_SAT(i);
		if (at_full_scale(m->v[3 + i], XIMU3_ACC_RANGE_G))
			s->flags |= SWL_FLAG_ACC_SAT(i);
	}
	ev.node_t_us = (int64_t)m->t_us;
	s->t = (double)ev.node_t_us * 1e-6;
	s->node = xs->node;
	if (!(s->flags & SWL_FLAG_ACC_SAT_ANY) || fill_highg(xs, &ev)) {
		deliver(xs, &ev);
		return;
	}
	xs->pend = ev;
	xs->pending = 1;
}

static void take_highg(ximu3_stream *xs, const ximu3_msg *m)
{
	xs->highg.have = 1;
	xs->highg.t_us = (int64_t)m->t_us;
	memcpy(xs->highg.v, m->v, sizeof xs->highg.v);
	if (!xs->pending)
		return;
	if (fill_highg(xs, &xs->pend) || xs->highg.t_us > xs->pend.node_t_us) {
		/* Filled, or the high-g clock is past the sample's instant. */
		xs->pending = 0;
		deliver(xs, &xs->pend);
	}
}

static void take_mag(ximu3_stream *xs, const ximu3_msg *m)
{
	if (xs->mag.have)
		track_period(&xs->mag_period_us, (int64_t)m->t_us - xs->mag.t_us);
	xs->mag_prev = xs->mag;
	xs->mag.have = 1;
	xs->mag.t_us = (int64_t)m->t_us;
	memcpy(xs->mag.v, m->v, sizeof xs->mag.v);
}

/* Timestamps of each kind must go forward; returns 0 for one that does not. */
static int in_order(ximu3_stream *xs, const ximu3_msg *m)
{
	int k = m->kind - XIMU3_MSG_INERTIAL; /* 0 I, 1 M, 2 H */
	int64_t t = (int64_t)m->t_us;
	if (m->t_us > (uint64_t)INT64_MAX || (xs->have_t[k] && t <= xs->last_t[k]))
		return 0;
	if (k == 0 && xs->have_t[0])
		track_period(&xs->inertial_period_us, t - xs->last_t[0]);
	xs->have_t[k] = 1;
	xs->last_t[k] = t;
	return 1;
}

static void count_invalid(ximu3_stream *xs, int error, size_t used)
{
	xs->c.garbage_bytes += used;
	switch (error) {
	case XIMU3_ERR_FIELDS: xs->c.bad_fields++; break;
	case XIMU3_ERR_VALUE: xs->c.bad_value++; break;
	case XIMU3_ERR_LONG: xs->c.long_lines++; break;
	default: xs->c.bad_parse++; break; /* garbage, parse errors */
	}
}

static int pop_ready(ximu3_stream *xs, ximu3_event *ev)
{
	*ev = xs->ready[0];
	xs->ready[0] = xs->ready[1];
	xs->n_ready--;
	return 1;
}

int ximu3_stream_next(ximu3_stream *xs, ximu3_event *ev)
{
	while (xs->n_ready == 0) {
		ximu3_msg m;
		size_t used = 0;
		size_t len = bytering_len(&xs->ring);
		const uint8_t *data = bytering_data(&xs->ring);
		int r = ximu3_parse(data, len, &m, &used);
		if (r == XIMU3_NEED_MORE) {
			if (!xs->ended)
				return 0;
			if (len > 0) { /* a message cut off for good */
				bytering_consume(&xs->ring, len);
				count_invalid(xs, XIMU3_ERR_PARSE, len);
			}
			if (!xs->pending)
				return 0;
			xs->pending = 0;
			deliver(xs, &xs->pend);
			break;
		}
		if (r == XIMU3_INVALID) {
			bytering_consume(&xs->ring, used);
			count_invalid(xs, m.error, used);
			continue;
		}
		if (m.kind == XIMU3_MSG_JSON) {
			ximu3_ping ping;
			if (ximu3_ping_parse((const char *)data + m.text_off, m.text_len, &ping) == 0) {
				xs->identity = ping;
				xs->have_identity = 1;
			}
			xs->c.json++;
			xs->c.messages++;
		} else if (m.kind == XIMU3_MSG_OTHER) {
			xs->c.other++;
			xs->c.messages++;
		} else if (!in_order(xs, &m)) {
			xs->c.time_back++;
			xs->c.garbage_bytes += used;
		} else {
			xs->c.messages++;
			if (m.kind == XIMU3_MSG_INERTIAL)
				take_inertial(xs, &m);
			else if (m.kind == XIMU3_MSG_MAG) {
				xs->c.mag++;
				take_mag(xs, &m);
			} else {
				xs->c.highg++;
				take_highg(xs, &m);
			}
		}
		bytering_consume(&xs->ring, used);
	}
	return pop_ready(xs, ev);
}
