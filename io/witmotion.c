/* SPDX-License-Identifier: MIT */
/* swinglab io: WitMotion standard protocol (see witmotion.h). */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "io/bytering.h"
#include "io/witmotion.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Bit of a packet type in a period's mask (types 0x50..0x5F). */
#define TYPE_BIT(t) (1u << ((t) - WITMOTION_TYPE_TIME))
#define IN_PERIOD_RANGE(t) ((t) >= 0x50 && (t) <= 0x5F)
/* The packets a sample is made of; the rest of a period is not used. */
#define NEEDED (TYPE_BIT(WITMOTION_TYPE_TIME) | TYPE_BIT(WITMOTION_TYPE_ACC) | \
		TYPE_BIT(WITMOTION_TYPE_GYRO) | TYPE_BIT(WITMOTION_TYPE_MAG))
#define INERTIAL (TYPE_BIT(WITMOTION_TYPE_ACC) | TYPE_BIT(WITMOTION_TYPE_GYRO))
/* A content shrink (the sensor reconfigured to send less) is believed
 * after this many whole, undamaged periods in a row with the same smaller
 * content; until then they count as lost. */
#define SHRINK_PERIODS 3
#define MS_PER_DAY 86400000L

uint8_t witmotion_checksum(const uint8_t *p)
{
	unsigned sum = 0;
	for (int i = 0; i < WITMOTION_PACKET_LEN - 1; i++)
		sum += p[i];
	return (uint8_t)sum;
}

int witmotion_parse(const uint8_t *buf, size_t n, witmotion_packet *pk, size_t *consumed)
{
	*consumed = 0;
	if (n == 0)
		return WITMOTION_NEED_MORE;
	if (buf[0] != WITMOTION_SYNC) {
		size_t i = 1;
		while (i < n && buf[i] != WITMOTION_SYNC)
			i++;
		pk->error = WITMOTION_ERR_GARBAGE;
		*consumed = i;
		return WITMOTION_INVALID;
	}
	if (n < WITMOTION_PACKET_LEN)
		return WITMOTION_NEED_MORE;
	if (witmotion_checksum(buf) != buf[WITMOTION_PACKET_LEN - 1]) {
		/* One byte only: a real packet may start inside this fake one. */
		pk->error = WITMOTION_ERR_CHECKSUM;
		*consumed = 1;
		return WITMOTION_INVALID;
	}
	pk->type = buf[1];
	memcpy(pk->data, buf + 2, 8);
	for (int i = 0; i < 4; i++)
		pk->v[i] = (int16_t)(uint16_t)(buf[2 + 2 * i] | (buf[3 + 2 * i] << 8));
	pk->error = 0;
	*consumed = WITMOTION_PACKET_LEN;
	return WITMOTION_VALID;
}

long witmotion_time_ms(const witmotion_packet *pk)
{
	const uint8_t *d = pk->data;
	unsigned hh = d[3], mm = d[4], ss = d[5];
	unsigned ms = (unsigned)(d[6] | (d[7] << 8));
	if (hh > 23 || mm > 59 || ss > 59 || ms > 999)
		return SWL_ERR_DATA;
	return ((long)(hh * 60 + mm) * 60 + ss) * 1000L + ms;
}

/* ---- configuration ---------------------------------------------------------- */

static int cmd(uint8_t out[WITMOTION_CMD_LEN], uint8_t reg, uint8_t lo, uint8_t hi)
{
	out[0] = 0xFF;
	out[1] = 0xAA;
	out[2] = reg;
	out[3] = lo;
	out[4] = hi;
	return WITMOTION_CMD_LEN;
}

int witmotion_cmd_unlock(uint8_t out[WITMOTION_CMD_LEN]) { return cmd(out, 0x69, 0x88, 0xB5); }
int witmotion_cmd_save(uint8_t out[WITMOTION_CMD_LEN]) { return cmd(out, 0x00, 0x00, 0x00); }

/* Rate register (0x03) codes, from the protocol document's table. */
static const struct { uint8_t code; int hz; } rate_codes[] = {
	{0x06, 10}, {0x07, 20}, {0x08, 50}, {0x09, 100}, {0x0A, 125}, {0x0B, 200},
};

int witmotion_cmd_rate(uint8_t out[WITMOTION_CMD_LEN], int hz)
{
	for (size_t i = 0; i < sizeof rate_codes / sizeof rate_codes[0]; i++)
		if (rate_codes[i].hz == hz)
			return cmd(out, 0x03, rate_codes[i].code, 0x00);
	return SWL_ERR_ARG;
}

int witmotion_rate_from_code(uint8_t code)
{
	for (size_t i = 0; i < sizeof rate_codes / sizeof rate_codes[0]; i++)
		if (rate_codes[i].code == code)
			return rate_codes[i].hz;
	return 0;
}

int witmotion_cmd_content(uint8_t out[WITMOTION_CMD_LEN], unsigned content)
{
	if (content > 0xFFFFu)
		return SWL_ERR_ARG;
	return cmd(out, 0x02, (uint8_t)content, (uint8_t)(content >> 8));
}

/* ---- encoding ------------------------------------------------------------------ */

size_t witmotion_encode_packet(uint8_t out[WITMOTION_PACKET_LEN], uint8_t type, const int16_t v[4])
{
	out[0] = WITMOTION_SYNC;
	out[1] = type;
	for (int i = 0; i < 4; i++) {
		out[2 + 2 * i] = (uint8_t)((uint16_t)v[i] & 0xFF);
		out[3 + 2 * i] = (uint8_t)((uint16_t)v[i] >> 8);
	}
	out[10] = witmotion_checksum(out);
	return WITMOTION_PACKET_LEN;
}

static int16_t quantise(double v, double per_count)
{
	double c = isnan(v) ? 0 : round(v / per_count);
	return (int16_t)(c < INT16_MIN ? INT16_MIN : c > INT16_MAX ? INT16_MAX : c);
}

size_t witmotion_encode_period(uint8_t *out, const swl_sample *s, unsigned content, long t_ms)
{
	const double as = WITMOTION_ACC_RANGE_G * SWL_GRAVITY / 32768.0;
	const double gs = WITMOTION_GYRO_RANGE_DPS * M_PI / 180.0 / 32768.0;
	const int16_t temp = 2500;
	size_t n = 0;
	int16_t v[4];
	if (content & WITMOTION_CONTENT_TIME) {
		long ms = ((t_ms % MS_PER_DAY) + MS_PER_DAY) % MS_PER_DAY;
		long sec = ms / 1000;
		v[0] = (int16_t)(26 | 1 << 8);                           /* YY, MM */
		v[1] = (int16_t)(1 | (int)(sec / 3600) << 8);            /* DD, hh */
		v[2] = (int16_t)((sec / 60) % 60 | (int)(sec % 60) << 8); /* mm, ss */
		v[3] = (int16_t)(ms % 1000);
		n += witmotion_encode_packet(out + n, WITMOTION_TYPE_TIME, v);
	}
	if (content & WITMOTION_CONTENT_ACC) {
		for (int i = 0; i < 3; i++)
			v[i] = quantise(s->acc[i], as);
		v[3] = temp;
		n += witmotion_encode_packet(out + n, WITMOTION_TYPE_ACC, v);
	}
	if (content & WITMOTION_CONTENT_GYRO) {
		for (int i = 0; i < 3; i++)
			v[i] = quantise(s->gyro[i], gs);
		v[3] = temp;
		n += witmotion_encode_packet(out + n, WITMOTION_TYPE_GYRO, v);
	}
	if (content & WITMOTION_CONTENT_ANGLE) {
		memset(v, 0, sizeof v);
		n += witmotion_encode_packet(out + n, WITMOTION_TYPE_ANGLE, v);
	}
	if (content & WITMOTION_CONTENT_MAG) {
		int missing = (s->flags & SWL_FLAG_MAG_MISSING) != 0;
		for (int i = 0; i < 3; i++)
			v[i] = missing ? 0 : quantise(s->mag[i], WITMOTION_MAG_UT_PER_COUNT);
		v[3] = temp;
		n += witmotion_encode_packet(out + n, WITMOTION_TYPE_MAG, v);
	}
	return n;
}

void witmotion_sim_config_init(witmotion_sim_config *c, int rate_hz, unsigned content)
{
	memset(c, 0, sizeof *c);
	c->rate_hz = rate_hz;
	c->content = content;
	c->unlocked_until = -1e300;
}

/* Act on one whole command. Returns 1 when it changed rate or content. */
static int sim_apply(witmotion_sim_config *c, const uint8_t *k, double now_s)
{
	uint8_t reg = k[2];
	unsigned value = (unsigned)(k[3] | k[4] << 8);
	if (reg == 0x69 && value == 0xB588) {
		c->unlocked_until = now_s + WITMOTION_UNLOCK_S;
		return 0;
	}
	if (reg != 0x00 && reg != 0x02 && reg != 0x03) {
		c->ignored_other++;
		return 0;
	}
	if (now_s > c->unlocked_until) {
		c->ignored_locked++;
		return 0;
	}
	if (reg == 0x00) {
		c->saves++;
		return 0;
	}
	if (reg == 0x03) {
		int hz = witmotion_rate_from_code(k[3]);
		if (hz == 0 || k[4] != 0) {
			c->ignored_other++;
			return 0;
		}
		c->rate_hz = hz;
	} else {
		c->content = value;
	}
	c->applied++;
	return 1;
}

int witmotion_sim_config_take(witmotion_sim_config *c, const uint8_t *p, size_t n, double now_s)
{
	int changed = 0;
	for (size_t i = 0; i < n; i++) {
		uint8_t b = p[i];
		/* Find FF AA anew after any byte that breaks the pattern. */
		if ((c->n_cmd == 0 && b != 0xFF) || (c->n_cmd == 1 && b != 0xAA)) {
			c->n_cmd = b == 0xFF ? 1 : 0;
			if (c->n_cmd)
				c->cmd[0] = b;
			continue;
		}
		c->cmd[c->n_cmd++] = b;
		if (c->n_cmd == WITMOTION_CMD_LEN) {
			changed += sim_apply(c, c->cmd, now_s);
			c->n_cmd = 0;
		}
	}
	return changed;
}

/* ---- arrival-time smoother -------------------------------------------------- */

void witmotion_clock_reset(witmotion_clock *c)
{
	memset(c, 0, sizeof *c);
}

double witmotion_clock_update(witmotion_clock *c, double arrival_s, unsigned periods,
			      double nominal_period_s)
{
	if (periods == 0)
		periods = 1;
	if (c->n == 0) {
		witmotion_clock_reset(c);
		c->t0 = arrival_s;
		c->period = nominal_period_s > 0 ? nominal_period_s : 0;
		c->s1 = 1;
		c->n = 1;
		c->last_out = arrival_s;
		return arrival_s;
	}
	double y = arrival_s - c->t0;
	double step = periods;
	if (c->period > 0) {
		/* Where the line puts this sample; a silence far beyond the
		 * jitter is a link that dropped: count the periods it spans. */
		double predicted = c->last_out - c->t0 + c->period * periods;
		if (y - predicted > WITMOTION_CLOCK_GAP_S)
			step = periods + floor((y - predicted) / c->period + 0.5);
	}
	/* Move the origin of x to the new sample (x = k - k_new), then
	 * forget a little and add the point (0, y). */
	const double lambda = 1.0 - 1.0 / WITMOTION_CLOCK_WINDOW;
	c->sxx = c->sxx - 2.0 * step * c->sx + step * step * c->s1;
	c->sx = c->sx - step * c->s1;
	c->sxy = c->sxy - step * c->sy;
	c->s1 = lambda * c->s1 + 1.0;
	c->sx *= lambda;
	c->sy = lambda * c->sy + y;
	c->sxx *= lambda;
	c->sxy *= lambda;
	c->k += step;
	c->n++;
	double det = c->s1 * c->sxx - c->sx * c->sx;
	double out;
	if (c->n >= 3 && det > 1e-9 * c->s1 * c->sxx) {
		double slope = (c->s1 * c->sxy - c->sx * c->sy) / det;
		/* Over the first few samples the slope is mostly jitter: the
		 * period asked of the sensor is the better guess until then. */
		if (nominal_period_s > 0 && c->n < WITMOTION_CLOCK_WARMUP)
			slope = nominal_period_s;
		if (slope > 0)
			c->period = slope;
		out = c->t0 + (c->sy - c->period * c->sx) / c->s1; /* the line at x = 0 */
	} else {
		if (c->period <= 0)
			c->period = (y - (c->last_out - c->t0)) / step;
		out = c->last_out + c->period * step;
	}
	/* Never backwards, never two samples at one instant. */
	double least = c->last_out + 0.25 * (c->period > 0 ? c->period : 1e-3) * step;
	if (out < least)
		out = least;
	c->last_out = out;
	return out;
}

/* ---- stream ----------------------------------------------------------------- */

/* One output period being assembled. */
typedef struct period {
	int open;
	unsigned mask;      /* TYPE_BIT of each packet received */
	uint8_t last_type;
	int damaged;        /* bytes were lost between two of its packets */
	int16_t acc[4], gyro[4], mag[4];
	witmotion_packet time;
	double arrival;     /* host time of its last packet */
} period;

struct witmotion_stream {
	bytering ring;
	int ended;
	uint8_t node;
	double nominal_period;
	double arrival;      /* host time of the latest bytes fed */
	period cur;
	int pending_damage;  /* invalid bytes since the last good packet */
	int synced;          /* the first (likely partial) period is behind */
	unsigned expect;     /* NEEDED types of the last whole period */
	unsigned shrink_mask;
	int shrink_run;
	unsigned lost_since_emit;
	int have_ms;
	long last_ms;
	int64_t day_ms;      /* unwrapping of the sensor's clock over midnight */
	int have_sensor_t;
	int64_t last_sensor_us;
	double sensor_period_us; /* learnt from the time packets; 0 until then */
	witmotion_clock clock;
	/* rate received: periods over time since a base, renewed every 2 s */
	int have_rate_base;
	int64_t rate_base_us, last_emit_us;
	uint64_t rate_base_periods, periods_seen;
	double rate_hz;
	witmotion_counters c;
};

witmotion_stream *witmotion_stream_new(size_t ring_size, uint8_t node, double nominal_rate_hz)
{
	if (node == 0)
		return NULL;
	if (ring_size < 256)
		ring_size = 256;
	witmotion_stream *ws = calloc(1, sizeof *ws);
	if (!ws)
		return NULL;
	if (bytering_init(&ws->ring, ring_size) < 0) {
		free(ws);
		return NULL;
	}
	ws->node = node;
	ws->nominal_period = nominal_rate_hz > 0 ? 1.0 / nominal_rate_hz : 0;
	return ws;
}

void witmotion_stream_free(witmotion_stream *ws)
{
	if (!ws)
		return;
	bytering_free(&ws->ring);
	free(ws);
}

size_t witmotion_stream_feed(witmotion_stream *ws, const uint8_t *p, size_t n, double arrival_s)
{
	size_t took = bytering_feed(&ws->ring, p, n);
	if (took) {
		ws->ended = 0;
		ws->arrival = arrival_s;
	}
	ws->c.bytes += took;
	return took;
}

size_t witmotion_stream_room(const witmotion_stream *ws) { return bytering_room(&ws->ring); }

void witmotion_stream_end(witmotion_stream *ws) { ws->ended = 1; }

void witmotion_stream_reset_bytes(witmotion_stream *ws)
{
	ws->c.garbage_bytes += bytering_clear(&ws->ring);
	if (ws->cur.open && (ws->cur.mask & NEEDED)) {
		ws->c.lost_samples++;
		ws->lost_since_emit++;
	}
	memset(&ws->cur, 0, sizeof ws->cur);
	ws->pending_damage = 0;
}

const witmotion_counters *witmotion_stream_counters(const witmotion_stream *ws) { return &ws->c; }
unsigned witmotion_stream_content(const witmotion_stream *ws) { return ws->expect; }
double witmotion_stream_rate_hz(const witmotion_stream *ws) { return ws->rate_hz; }

static int full_scale(int16_t v) { return v == INT16_MAX || v == INT16_MIN; }

/* The sensor's clock in us, unwrapped over midnight; -1 for a bad packet. */
static int64_t sensor_time_us(witmotion_stream *ws, const witmotion_packet *tp)
{
	long ms = witmotion_time_ms(tp);
	if (ms < 0)
		return -1;
	if (ws->have_ms && ms < ws->last_ms - MS_PER_DAY / 2)
		ws->day_ms += MS_PER_DAY;
	ws->have_ms = 1;
	ws->last_ms = ms;
	return (ws->day_ms + ms) * 1000;
}

static void track_rate(witmotion_stream *ws, int64_t t_us)
{
	ws->periods_seen += 1 + ws->lost_since_emit;
	if (!ws->have_rate_base) {
		ws->have_rate_base = 1;
		ws->rate_base_us = t_us;
		ws->rate_base_periods = ws->periods_seen;
		return;
	}
	int64_t span = t_us - ws->rate_base_us;
	if (span > 0)
		ws->rate_hz = (double)(ws->periods_seen - ws->rate_base_periods) * 1e6 / (double)span;
	if (span > 2000000) { /* a fresh base: a rate change shows within 2 s */
		ws->rate_base_us = t_us;
		ws->rate_base_periods = ws->periods_seen;
	}
}

/* With the sensor's clock, whole periods that vanished without a trace
 * (a link that dropped them) show as a step of several periods: count
 * them lost as well. The period is learnt from steps with no loss. */
static void count_clock_gap(witmotion_stream *ws, int64_t t_us)
{
	if (ws->have_sensor_t) {
		int64_t dt = t_us - ws->last_sensor_us;
		if (ws->sensor_period_us > 0 && dt > 0) {
			long periods = lround((double)dt / ws->sensor_period_us);
			if (periods - 1 > (long)ws->lost_since_emit) {
				ws->c.lost_samples += (uint64_t)(periods - 1) - ws->lost_since_emit;
				ws->lost_since_emit = (unsigned)(periods - 1);
			}
		}
		if (ws->lost_since_emit == 0 && dt > 0) {
			if (ws->sensor_period_us <= 0)
				ws->sensor_period_us = (double)dt;
			else
				ws->sensor_period_us += 0.05 * ((double)dt - ws->sensor_period_us);
		}
	}
	ws->have_sensor_t = 1;
	ws->last_sensor_us = t_us;
}

/* Turn a whole period into *ev. Returns 0 when its time packet is bad. */
static int make_sample(witmotion_stream *ws, const period *p, witmotion_event *ev)
{
	memset(ev, 0, sizeof *ev);
	swl_sample *s = &ev->sample;
	const double as = WITMOTION_ACC_RANGE_G * SWL_GRAVITY / 32768.0;
	const double gs = WITMOTION_GYRO_RANGE_DPS * M_PI / 180.0 / 32768.0;
	if (p->mask & TYPE_BIT(WITMOTION_TYPE_TIME)) {
		int64_t t = sensor_time_us(ws, &p->time);
		if (t < 0) {
			ws->c.bad_time++;
			return 0;
		}
		ev->node_t_us = t;
		ev->sensor_clock = 1;
		count_clock_gap(ws, t);
	} else {
		double t = witmotion_clock_update(&ws->clock, p->arrival, 1 + ws->lost_since_emit,
						  ws->nominal_period);
		ev->node_t_us = (int64_t)llround(t * 1e6);
	}
	for (int i = 0; i < 3; i++) {
		s->acc[i] = p->acc[i] * as;
		s->gyro[i] = p->gyro[i] * gs;
		if (full_scale(p->acc[i]))
			s->flags |= SWL_FLAG_ACC_SAT(i);
		if (full_scale(p->gyro[i]))
			s->flags |= SWL_FLAG_GYRO_SAT(i);
		s->mag[i] = p->mag[i] * WITMOTION_MAG_UT_PER_COUNT;
	}
	if (!(p->mask & TYPE_BIT(WITMOTION_TYPE_MAG)))
		s->flags |= SWL_FLAG_MAG_MISSING;
	ev->temperature_c = p->acc[3] / 100.0;
	s->node = ws->node;
	s->t = (double)ev->node_t_us * 1e-6;
	track_rate(ws, ev->node_t_us);
	return 1;
}

static void count_lost(witmotion_stream *ws)
{
	ws->c.lost_samples++;
	ws->lost_since_emit++;
}

/* Close the open period. Returns 1 with *ev filled when it was whole. */
static int close_period(witmotion_stream *ws, witmotion_event *ev)
{
	period p = ws->cur;
	memset(&ws->cur, 0, sizeof ws->cur);
	unsigned got = p.mask & NEEDED;
	if (!p.open || got == 0)
		return 0; /* only unused packets (angles, quaternions) */
	if (!ws->synced) {
		/* The stream may have started inside this period: learn its
		 * content from it, deliver from the next one on. */
		ws->synced = 1;
		ws->expect = got;
		ws->c.sync_periods++;
		return 0;
	}
	int inertial = (got & INERTIAL) == INERTIAL;
	if (!p.damaged && inertial && (got & ws->expect) == ws->expect) {
		if (!make_sample(ws, &p, ev)) {
			count_lost(ws);
			return 0;
		}
		ws->expect = got;
		ws->shrink_run = 0;
		ws->lost_since_emit = 0;
		ws->c.samples++;
		return 1;
	}
	count_lost(ws);
	if (!p.damaged && inertial) {
		/* Whole but smaller than before: lost packets, or a sensor
		 * told to send less. The same content several times running
		 * is the latter. */
		if (got == ws->shrink_mask) {
			if (++ws->shrink_run >= SHRINK_PERIODS) {
				ws->expect = got;
				ws->shrink_run = 0;
			}
		} else {
			ws->shrink_mask = got;
			ws->shrink_run = 1;
		}
	}
	return 0;
}

static unsigned highest_bit(unsigned m)
{
	unsigned b = 0;
	while (m >>= 1)
		b++;
	return b;
}

/* Add a good packet to the period it belongs to. Returns 1 with *ev
 * filled when a period closed whole because of it. */
static int take_packet(witmotion_stream *ws, const witmotion_packet *pk, witmotion_event *ev)
{
	uint8_t t = pk->type;
	int emitted = 0;
	period *p = &ws->cur;
	/* The types of one period come in ascending order: a type that
	 * repeats or comes back starts the next period. */
	if (p->open && ((p->mask & TYPE_BIT(t)) || t < p->last_type))
		emitted = close_period(ws, ev);
	else if (p->open && ws->pending_damage)
		p->damaged = 1; /* the loss lies between two packets of this period */
	ws->pending_damage = 0;
	p->open = 1;
	p->mask |= TYPE_BIT(t);
	p->last_type = t;
	p->arrival = ws->arrival;
	switch (t) {
	case WITMOTION_TYPE_TIME: p->time = *pk; break;
	case WITMOTION_TYPE_ACC: memcpy(p->acc, pk->v, sizeof p->acc); break;
	case WITMOTION_TYPE_GYRO: memcpy(p->gyro, pk->v, sizeof p->gyro); break;
	case WITMOTION_TYPE_MAG: memcpy(p->mag, pk->v, sizeof p->mag); break;
	default: break;
	}
	/* The last packet the sample needs closes it at once, without
	 * waiting for the next period (a sample is not held one period). */
	if (!emitted && ws->synced && ws->expect && TYPE_BIT(t) & NEEDED &&
	    (p->mask & ws->expect) == ws->expect && t - WITMOTION_TYPE_TIME == (int)highest_bit(ws->expect))
		emitted = close_period(ws, ev);
	return emitted;
}

static int is_listed_type(uint8_t t)
{
	return (t >= WITMOTION_TYPE_TIME && t <= WITMOTION_TYPE_MAG) || t == WITMOTION_TYPE_QUAT;
}

int witmotion_stream_next(witmotion_stream *ws, witmotion_event *ev)
{
	for (;;) {
		witmotion_packet pk;
		size_t used = 0;
		size_t len = bytering_len(&ws->ring);
		int r = witmotion_parse(bytering_data(&ws->ring), len, &pk, &used);
		if (r == WITMOTION_NEED_MORE) {
			if (!ws->ended)
				return 0;
			if (len == 0)
				return ws->cur.open ? close_period(ws, ev) : 0;
			/* Nothing will complete this start: one byte of garbage,
			 * then rescan (a packet may begin inside it). */
			r = WITMOTION_INVALID;
			used = 1;
			pk.error = WITMOTION_ERR_GARBAGE;
		}
		bytering_consume(&ws->ring, used);
		if (r == WITMOTION_INVALID) {
			ws->c.garbage_bytes += used;
			if (pk.error == WITMOTION_ERR_CHECKSUM)
				ws->c.checksum_errors++;
			ws->pending_damage = 1;
			continue;
		}
		ws->c.packets++;
		if (!is_listed_type(pk.type))
			ws->c.unknown_types++;
		else if (pk.type == WITMOTION_TYPE_ANGLE || pk.type == WITMOTION_TYPE_QUAT)
			ws->c.unused_packets++;
		if (!IN_PERIOD_RANGE(pk.type))
			continue; /* not an output of the period (e.g. a register reply) */
		if (take_packet(ws, &pk, ev))
			return 1;
	}
}
