/* SPDX-License-Identifier: MIT */
/* swinglab io: live source into a recording (see liverec.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/base/error.h"
#include "core/base/grow.h"
#include "io/liverec.h"
#include "io/recording.h"
#include "io/hostclock.h"

/* A club change that came before the header (written after it). */
typedef struct club_change {
	int due;
	double t;
	char name[32];
	double length_m;
} club_change;

struct liverec {
	livesession *s;
	liverec_meta meta;
	int have_meta;
	club_change club_at;
	char path[1024];
	recording_writer *w;
	int header;
	double first_arrival; /* host time the first sample left the live queue */
	double t0;            /* host time of t_s = 0 */
	double t0_unix;
	double last_flush;
	int dirty;
	long samples;
	swl_sample *pending;  /* before the header: grows, then freed */
	int64_t *pending_us;  /* their node clocks */
	size_t n_pending, cap_pending, cap_pending_us;
	swl_node_info declared[256];
	double rate[256];     /* node rates written in the header (0: the session's) */
	int is_declared[256];
	swl_node_info calib[256]; /* liverec_set_calibration, by node id */
};

/* What the file says of a node: its INFO with its calibration, if any. */
static swl_node_info with_calib(const liverec *lr, const swl_node_info *info)
{
	swl_node_info ni = *info;
	swl_node_info_take_calibration(&ni, &lr->calib[info->id]);
	return ni;
}

void liverec_set_calibration(liverec *lr, const swl_node_info *nodes, int n)
{
	for (int i = 0; i < n; i++)
		lr->calib[nodes[i].id] = nodes[i];
}

int liverec_open(const char *port, int baud, const char *path, liverec **out, char *err, size_t errlen)
{
	portspec ps;
	memset(&ps, 0, sizeof ps);
	if (strlen(port) >= sizeof ps.port) {
		snprintf(err, errlen, "%.64s...: port name too long", port);
		return SWL_ERR_ARG;
	}
	snprintf(ps.port, sizeof ps.port, "%s", port);
	ps.baud = baud;
	ps.configure = 1;
	return liverec_open_session(&ps, 1, path, out, err, errlen);
}

int liverec_open_session(const portspec *ports, int n, const char *path, liverec **out, char *err,
			 size_t errlen)
{
	*out = NULL;
	liverec *lr = calloc(1, sizeof *lr);
	if (!lr) {
		snprintf(err, errlen, "%s: out of memory", path);
		return SWL_ERR_MEM;
	}
	int r = livesession_open(ports, n, &lr->s, err, errlen);
	if (r < 0) {
		free(lr);
		return r;
	}
	snprintf(lr->path, sizeof lr->path, "%s", path);
	lr->first_arrival = -1;
	*out = lr;
	return 0;
}

void liverec_free(liverec *lr)
{
	if (!lr)
		return;
	if (lr->w)
		recording_writer_close(lr->w);
	livesession_free(lr->s);
	free(lr->pending);
	free(lr->pending_us);
	free(lr);
}

const live *liverec_live(const liverec *lr) { return livesession_port(lr->s, 0); }
const livesession *liverec_session(const liverec *lr) { return lr->s; }

void liverec_set_meta(liverec *lr, const liverec_meta *m)
{
	lr->meta = *m;
	lr->have_meta = 1;
}
long liverec_samples(const liverec *lr) { return lr->samples + (long)lr->n_pending; }
int liverec_header_written(const liverec *lr) { return lr->header; }
const char *liverec_path(const liverec *lr) { return lr->path; }
int liverec_fd(const liverec *lr) { return live_fd(liverec_live(lr)); }

int liverec_pollfds(const liverec *lr, struct pollfd *p, int max) { return livesession_pollfds(lr->s, p, max); }

int liverec_timeout_ms(const liverec *lr, double now)
{
	int t = livesession_timeout_ms(lr->s, now);
	int f = (int)ceil(LIVEREC_FLUSH_S * 1000);
	return t < 0 || t > f ? f : t;
}

char *liverec_note(char *buf, size_t len, const char *port, double t0_unix)
{
	/* whole microseconds, so that both forms name the same instant */
	long long us = llround(t0_unix * 1e6);
	long long sec = us / 1000000, frac = us % 1000000;
	if (frac < 0) {
		sec--;
		frac += 1000000;
	}
	char when[64] = "";
	time_t tsec = (time_t)sec;
	struct tm tm;
	if (gmtime_r(&tsec, &tm))
		strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
	snprintf(buf, len, "recorded from %s; t_s 0 = %s.%06lldZ (unix %lld.%06lld)", port, when, frac, sec,
		 frac);
	return buf;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* A node's rate from the median interval of its buffered samples (0:
 * too few). */
static double estimate_rate(const liverec *lr, uint8_t id)
{
	if (lr->n_pending < 3)
		return 0;
	double *dt = malloc(lr->n_pending * sizeof *dt);
	if (!dt)
		return 0;
	size_t n = 0;
	double last = NAN;
	for (size_t i = 0; i < lr->n_pending; i++) {
		if (lr->pending[i].node != id)
			continue;
		if (!isnan(last) && lr->pending[i].t > last)
			dt[n++] = lr->pending[i].t - last;
		last = lr->pending[i].t;
	}
	double rate = 0;
	if (n >= 2) {
		qsort(dt, n, sizeof *dt, cmp_double);
		rate = round(1000.0 / dt[n / 2]) / 1000.0;
	}
	free(dt);
	return rate;
}

static int same_rate(double a, double b) { return fabs(a - b) <= 0.01 * b; }

/* The header's rate is the one most nodes share (within 1 %; of equal
 * counts the lowest), whichever port was heard first; a node whose own
 * rate differs gets rate_hz on its node line. */
static double header_rates(liverec *lr, const uint8_t *ids, int n)
{
	double rate[SWL_MAX_NODES], session = 0;
	int best = 0;
	for (int i = 0; i < n; i++)
		rate[i] = estimate_rate(lr, ids[i]);
	for (int i = 0; i < n; i++) {
		int count = 0;
		for (int j = 0; j < n && rate[i] > 0; j++)
			count += rate[j] > 0 && same_rate(rate[j], rate[i]);
		if (count > best || (count == best && count > 0 && rate[i] < session)) {
			best = count;
			session = rate[i];
		}
	}
	for (int i = 0; i < n; i++)
		lr->rate[ids[i]] = rate[i] > 0 && session > 0 && !same_rate(rate[i], session) ? rate[i] : 0;
	return session;
}

static int same_info(const swl_node_info *a, const swl_node_info *b)
{
	return a->placement == b->placement && a->acc_range_g == b->acc_range_g &&
	       a->gyro_range_dps == b->gyro_range_dps && a->has_mag == b->has_mag;
}

static int fail(liverec *lr, char *err, size_t errlen)
{
	snprintf(err, errlen, "%s", recording_writer_error(lr->w));
	return SWL_ERR_IO;
}

/* Write one sample, declaring its node first if it is new or changed. */
static int write_sample(liverec *lr, swl_sample s, char *err, size_t errlen)
{
	livesession_node_state nd;
	if (livesession_node(lr->s, s.node, &nd) &&
	    (!lr->is_declared[s.node] || !same_info(&nd.info, &lr->declared[s.node]))) {
		swl_node_info ni = with_calib(lr, &nd.info);
		ni.rate_hz = lr->rate[s.node];
		if (recording_writer_node(lr->w, &ni) < 0)
			return fail(lr, err, errlen);
		lr->declared[s.node] = nd.info;
		lr->is_declared[s.node] = 1;
	}
	s.t -= lr->t0;
	if (recording_writer_add(lr->w, &s) < 0)
		return fail(lr, err, errlen);
	lr->samples++;
	lr->dirty = 1;
	return 0;
}

/* Pending samples in time order; ties keep arrival order. */
static int cmp_pending(const void *a, const void *b)
{
	const swl_sample *x = a, *y = b;
	return x->t < y->t ? -1 : x->t > y->t;
}

/* Map the buffered start again with the offsets the nodes have settled
 * on: the first frames may have waited longer than later ones. */
static void remap_pending(liverec *lr, double now)
{
	if (!lr->n_pending)
		return;
	for (size_t i = 0; i < lr->n_pending; i++) {
		double off = livesession_offset(lr->s, lr->pending[i].node);
		if (!isnan(off))
			lr->pending[i].t = (double)lr->pending_us[i] * 1e-6 + off;
	}
	/* Insertion sort, stable: the input is nearly sorted. */
	for (size_t i = 1; i < lr->n_pending; i++) {
		swl_sample s = lr->pending[i];
		size_t j = i;
		while (j > 0 && cmp_pending(&lr->pending[j - 1], &s) > 0) {
			lr->pending[j] = lr->pending[j - 1];
			j--;
		}
		lr->pending[j] = s;
	}
	lr->t0 = lr->pending[0].t;
	lr->t0_unix = hostclock_wall() - (now - lr->t0);
}

/* "tty:/dev/pts/3" or "tty:/dev/pts/3 + tty:/dev/pts/4 + ..." for the note. */
static void session_ports(const liverec *lr, char *buf, size_t len)
{
	size_t at = 0;
	buf[0] = '\0';
	for (int i = 0; i < livesession_n_ports(lr->s) && at < len; i++) {
		int k = snprintf(buf + at, len - at, "%s%s", i ? " + " : "", live_port(livesession_port(lr->s, i)));
		if (k < 0)
			break;
		at += (size_t)k;
	}
}

static int write_header(liverec *lr, double now, char *err, size_t errlen)
{
	remap_pending(lr, now);
	swl_session ses;
	swl_session_init(&ses);
	uint8_t ids[SWL_MAX_NODES];
	int n = livesession_nodes(lr->s, ids);
	ses.rate_hz = header_rates(lr, ids, n);
	recording_header_extra extra = {0};
	if (lr->have_meta) {
		ses.handedness = lr->meta.handedness;
		snprintf(ses.club, sizeof ses.club, "%s", lr->meta.club);
		ses.club_length_m = lr->meta.club_length_m;
		extra.session = lr->meta.session;
		extra.golfer = lr->meta.golfer;
		extra.note = lr->meta.note;
	}
	for (int i = 0; i < n; i++) {
		livesession_node_state nd;
		if (!livesession_node(lr->s, ids[i], &nd))
			continue;
		swl_node_info ni = with_calib(lr, &nd.info);
		ni.rate_hz = lr->rate[ids[i]];
		swl_session_set_node(&ses, &ni);
		lr->declared[ids[i]] = nd.info;
		lr->is_declared[ids[i]] = 1;
	}
	char note[LIVEREC_NOTE_LEN], ports[LIVEREC_NOTE_LEN / 2];
	session_ports(lr, ports, sizeof ports);
	liverec_note(note, sizeof note, ports, lr->t0_unix);
	int r = recording_writer_open_extra(lr->path, &ses, note, &extra, &lr->w, err, errlen);
	if (r < 0)
		return r;
	lr->header = 1;
	for (size_t i = 0; i < lr->n_pending; i++)
		if ((r = write_sample(lr, lr->pending[i], err, errlen)) < 0)
			return r;
	if (lr->club_at.due) {
		lr->club_at.due = 0;
		if (recording_writer_club_at(lr->w, lr->club_at.t - lr->t0, lr->club_at.name, lr->club_at.length_m) < 0)
			return fail(lr, err, errlen);
	}
	free(lr->pending);
	free(lr->pending_us);
	lr->pending = NULL;
	lr->pending_us = NULL;
	lr->n_pending = lr->cap_pending = lr->cap_pending_us = 0;
	return 0;
}

static int take(liverec *lr, const swl_sample *s, int64_t node_us, double now, char *err, size_t errlen)
{
	if (lr->first_arrival < 0) {
		lr->first_arrival = now;
		lr->t0 = s->t;
		lr->t0_unix = hostclock_wall() - (now - s->t);
	}
	if (lr->header)
		return write_sample(lr, *s, err, errlen);
	size_t need = lr->n_pending + 1;
	if (swl_grow((void **)&lr->pending, &lr->cap_pending, need, sizeof *lr->pending, 4096) < 0 ||
	    swl_grow((void **)&lr->pending_us, &lr->cap_pending_us, need, sizeof *lr->pending_us, 4096) < 0) {
		snprintf(err, errlen, "%s: out of memory", lr->path);
		return SWL_ERR_MEM;
	}
	lr->pending_us[lr->n_pending] = node_us;
	lr->pending[lr->n_pending++] = *s;
	return 0;
}

static int header_due(const liverec *lr, double now)
{
	if (lr->first_arrival < 0)
		return 0;
	double waited = now - lr->first_arrival;
	if (waited >= LIVEREC_HEADER_WAIT_S)
		return 1;
	if (waited < 0.2)
		return 0;
	uint8_t ids[SWL_MAX_NODES];
	int n = livesession_nodes(lr->s, ids);
	for (int i = 0; i < n; i++) {
		livesession_node_state nd;
		/* A one-sensor device knows its ranges without an INFO. */
		if (livesession_node(lr->s, ids[i], &nd) && !nd.info_seen && !nd.dev->one_sensor)
			return 0;
	}
	return 1;
}

int liverec_service(liverec *lr, double now, unsigned *events, char *err, size_t errlen)
{
	*events = livesession_service(lr->s, now);
	swl_sample s;
	int64_t us;
	int r;
	while (livesession_next(lr->s, now, 0, &s, &us))
		if ((r = take(lr, &s, us, now, err, errlen)) < 0)
			return r;
	if (!lr->header && header_due(lr, now) && (r = write_header(lr, now, err, errlen)) < 0)
		return r;
	if (lr->header && lr->dirty && now - lr->last_flush >= LIVEREC_FLUSH_S) {
		if (recording_writer_flush(lr->w) < 0)
			return fail(lr, err, errlen);
		lr->dirty = 0;
		lr->last_flush = now;
	}
	return 0;
}

int liverec_finish(liverec *lr, char *err, size_t errlen)
{
	double now = live_now();
	swl_sample s;
	int64_t us;
	int r;
	while (livesession_next(lr->s, now, 1, &s, &us))
		if ((r = take(lr, &s, us, now, err, errlen)) < 0)
			return r;
	if (!lr->header) {
		if (lr->first_arrival < 0)
			lr->t0_unix = hostclock_wall();
		if ((r = write_header(lr, now, err, errlen)) < 0)
			return r;
	}
	recording_writer *w = lr->w;
	lr->w = NULL;
	if (recording_writer_close(w) < 0) {
		snprintf(err, errlen, "%s: cannot finish the file", lr->path);
		return SWL_ERR_IO;
	}
	return 0;
}

int liverec_club_at(liverec *lr, double now, const char *name, double length_m, char *err, size_t errlen)
{
	if (!lr->header) {
		/* Before the header: written after the samples held until then. */
		lr->club_at.due = 1;
		lr->club_at.t = now;
		snprintf(lr->club_at.name, sizeof lr->club_at.name, "%s", name);
		lr->club_at.length_m = length_m;
		return 0;
	}
	if (recording_writer_club_at(lr->w, now - lr->t0, name, length_m) < 0)
		return fail(lr, err, errlen);
	lr->dirty = 1;
	return 0;
}

int liverec_uuid(char out[LIVEREC_UUID_LEN])
{
	uint8_t b[16];
	FILE *f = fopen("/dev/urandom", "rb");
	size_t got = f ? fread(b, 1, sizeof b, f) : 0;
	if (f)
		fclose(f);
	if (got != sizeof b) {
		out[0] = '\0';
		return SWL_ERR_IO;
	}
	b[6] = (uint8_t)((b[6] & 0x0f) | 0x40); /* version 4: random */
	b[8] = (uint8_t)((b[8] & 0x3f) | 0x80); /* variant: RFC 4122 */
	snprintf(out, LIVEREC_UUID_LEN,
		 "%02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x", b[0], b[1], b[2], b[3],
		 b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]);
	return 0;
}
