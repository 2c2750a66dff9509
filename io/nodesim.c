/* SPDX-License-Identifier: MIT */
/* swinglab io: a simulated sensor node on a pseudo-terminal (see nodesim.h). */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "core/base/error.h"
#include "core/base/rng.h"
#include "io/nodesim.h"
#include "io/protocol.h"
#include "io/hostclock.h"
#include "io/witmotion.h"
#include "io/ximu3.h"

#define NODESIM_OUT 65536
#define NODESIM_LONG_LINE 10240
#define NODESIM_STALL_MS 2000

struct nodesim {
	const recording *rec;
	nodesim_opts o;
	int master;
	char path[128];
	char link[512];
	swl_rng rng;
	nodesim_stats st;
	uint16_t seq[256];
	uint32_t clock0[256];
	const swl_node_info *info[256];
	swl_node_info defaults[256];
	uint8_t ids[SWL_MAX_NODES];
	int n_ids;
	uint8_t out[NODESIM_OUT];
	size_t n_out;
	uint64_t k; /* SAMPLE frames considered for faults, 1-based */
	swl_rng lat_rng; /* the link latency's own, so faults stay as they were */
	atomic_int *stop; /* of the running nodesim_run() */
	int sock;         /* master is a socket (nodesim_new_fd): send() */
	pthread_t bg;     /* nodesim_start's thread, when bg_started */
	int bg_started;
	atomic_int bg_stop;
};

void nodesim_opts_default(nodesim_opts *o)
{
	memset(o, 0, sizeof *o);
	o->speed = 1.0;
	o->seed = 1;
}

static void nap(double s)
{
	if (s <= 0)
		return;
	struct timespec ts = {(time_t)s, (long)((s - floor(s)) * 1e9)};
	nanosleep(&ts, NULL);
}

/* Per node: its info (from the header, else the protocol defaults), its
 * clock's start, in order of first appearance. */
static void setup_nodes(nodesim *ns)
{
	const recording *rec = ns->rec;
	const nodesim_opts *o = &ns->o;
	const swl_session *ses = &rec->session;
	for (size_t i = 0; i < rec->n_samples; i++) {
		uint8_t id = rec->samples[i].node;
		if (ns->info[id] || (o->nodes_set && !o->only[id]))
			continue;
		const swl_node_info *inf = swl_session_node(ses, id);
		if (!inf) {
			swl_node_info_default(&ns->defaults[id], id);
			inf = &ns->defaults[id];
		}
		ns->info[id] = inf;
		ns->clock0[id] = o->clock_set ? o->clock_start_us + 1000u * id : 1000000u * id;
		if (ns->n_ids < SWL_MAX_NODES)
			ns->ids[ns->n_ids++] = id;
	}
}

/* What both constructors share: a recording with samples, the options
 * (speed 0: real time), the noise and latency generators seeded. *out
 * is cleared first, so that it is NULL on every failure. */
static int nodesim_alloc(const recording *rec, const nodesim_opts *o, nodesim **ns_out, nodesim **out, char *err,
			 size_t errlen)
{
	*out = NULL;
	if (!rec || rec->n_samples == 0) {
		snprintf(err, errlen, "node-sim: the recording has no samples");
		return SWL_ERR_DATA;
	}
	nodesim *ns = calloc(1, sizeof *ns);
	if (!ns) {
		snprintf(err, errlen, "node-sim: out of memory");
		return SWL_ERR_MEM;
	}
	ns->rec = rec;
	ns->o = *o;
	if (!(ns->o.speed > 0))
		ns->o.speed = 1;
	swl_rng_seed(&ns->rng, o->seed);
	swl_rng_seed(&ns->lat_rng, o->seed ^ 0x6c6174656e6379ull);
	*ns_out = ns;
	return 0;
}

int nodesim_new(const recording *rec, const nodesim_opts *o, nodesim **out, char *err, size_t errlen)
{
	nodesim *ns;
	int rc = nodesim_alloc(rec, o, &ns, out, err, errlen);
	if (rc < 0)
		return rc;
	ns->master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
	if (ns->master < 0 || grantpt(ns->master) != 0 || unlockpt(ns->master) != 0) {
		snprintf(err, errlen, "node-sim: cannot open a pseudo-terminal: %s", strerror(errno));
		nodesim_free(ns);
		return SWL_ERR_IO;
	}
	const char *name = ptsname(ns->master);
	if (!name) {
		snprintf(err, errlen, "node-sim: ptsname: %s", strerror(errno));
		nodesim_free(ns);
		return SWL_ERR_IO;
	}
	snprintf(ns->path, sizeof ns->path, "%s", name);
	/* Raw mode on the terminal itself: it stays while the master is open,
	 * so even a reader that does not configure the line gets bytes as sent. */
	int s = open(ns->path, O_RDWR | O_NOCTTY | O_CLOEXEC);
	if (s >= 0) {
		struct termios tio;
		if (tcgetattr(s, &tio) == 0) {
			cfmakeraw(&tio);
			tcsetattr(s, TCSANOW, &tio);
		}
		close(s);
	}
	int fl = fcntl(ns->master, F_GETFL);
	fcntl(ns->master, F_SETFL, fl | O_NONBLOCK);
	if (o->link) {
		char tmp[600];
		snprintf(tmp, sizeof tmp, "%s.tmp%ld", o->link, (long)getpid());
		unlink(tmp);
		if (symlink(ns->path, tmp) != 0 || rename(tmp, o->link) != 0) {
			snprintf(err, errlen, "%s: cannot make the link: %s", o->link, strerror(errno));
			unlink(tmp);
			nodesim_free(ns);
			return SWL_ERR_IO;
		}
		snprintf(ns->link, sizeof ns->link, "%s", o->link);
	}
	setup_nodes(ns);
	if (ns->o.device_node && !ns->info[ns->o.device_node]) {
		snprintf(err, errlen, "node-sim: the recording has no node %u", (unsigned)ns->o.device_node);
		nodesim_free(ns);
		return SWL_ERR_ARG;
	}
	*out = ns;
	return 0;
}

int nodesim_new_fd(const recording *rec, const nodesim_opts *o, int fd, nodesim **out, char *err,
		   size_t errlen)
{
	nodesim *ns;
	int rc = nodesim_alloc(rec, o, &ns, out, err, errlen);
	if (rc < 0)
		return rc;
	ns->o.no_wait = 1;
	ns->o.link = NULL;
	ns->master = fd;
	ns->sock = 1;
	int fl = fcntl(fd, F_GETFL);
	fcntl(fd, F_SETFL, fl | O_NONBLOCK);
	setup_nodes(ns);
	*out = ns;
	return 0;
}

static void *nodesim_serve(void *arg)
{
	nodesim *ns = arg;
	nodesim_run(ns, &ns->bg_stop);
	shutdown(ns->master, SHUT_WR); /* the reader sees end of file */
	return NULL;
}

int nodesim_start(nodesim *ns)
{
	if (!ns->sock || ns->bg_started)
		return SWL_ERR_ARG;
	atomic_init(&ns->bg_stop, 0);
	if (pthread_create(&ns->bg, NULL, nodesim_serve, ns) != 0)
		return SWL_ERR_IO;
	ns->bg_started = 1;
	return 0;
}

const char *nodesim_path(const nodesim *ns) { return ns->path; }
const nodesim_stats *nodesim_get_stats(const nodesim *ns) { return &ns->st; }

void nodesim_free(nodesim *ns)
{
	if (!ns)
		return;
	if (ns->bg_started) {
		atomic_store(&ns->bg_stop, 1);
		pthread_join(ns->bg, NULL);
	}
	if (ns->link[0]) {
		/* Remove the link only if it is still ours: a successor may
		 * already have taken the path over. */
		char target[256];
		ssize_t n = readlink(ns->link, target, sizeof target - 1);
		if (n > 0) {
			target[n] = '\0';
			if (strcmp(target, ns->path) == 0)
				unlink(ns->link);
		}
	}
	if (ns->master >= 0)
		close(ns->master);
	free(ns);
}

/* Write the pending bytes. While a reader has the terminal open, wait for
 * it (up to NODESIM_STALL_MS at a time: a test on a busy machine must not
 * lose bytes); without a reader, drop them as a UART would. */
static int flush_out(nodesim *ns)
{
	size_t off = 0;
	while (off < ns->n_out) {
		/* A socket whose reader left must not raise SIGPIPE. */
		ssize_t w = ns->sock ? send(ns->master, ns->out + off, ns->n_out - off, MSG_NOSIGNAL)
				     : write(ns->master, ns->out + off, ns->n_out - off);
		if (w > 0) {
			off += (size_t)w;
			ns->st.bytes += (uint64_t)w;
			continue;
		}
		if (w < 0 && errno == EINTR)
			continue;
		if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
			/* In 50 ms steps, so that a stop request is seen. */
			int ready = 0;
			for (int waited = 0; waited < NODESIM_STALL_MS && !ready; waited += 50) {
				if (ns->stop && atomic_load(ns->stop))
					break;
				struct pollfd p = {.fd = ns->master, .events = POLLOUT};
				int r = poll(&p, 1, 50);
				if (r < 0 || (p.revents & POLLHUP))
					break;
				ready = r == 1 && (p.revents & POLLOUT);
			}
			if (ready)
				continue;
		}
		if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EIO && errno != EPIPE &&
		    errno != ECONNRESET) {
			ns->n_out = 0;
			return SWL_ERR_IO;
		}
		break;
	}
	ns->st.write_dropped += ns->n_out - off;
	ns->n_out = 0;
	return 0;
}

static int emit(nodesim *ns, const void *p, size_t n)
{
	const uint8_t *b = p;
	while (n) {
		if (ns->n_out == NODESIM_OUT) {
			int r = flush_out(ns);
			if (r < 0)
				return r;
		}
		size_t k = NODESIM_OUT - ns->n_out;
		if (k > n)
			k = n;
		memcpy(ns->out + ns->n_out, b, k);
		ns->n_out += k;
		b += k;
		n -= k;
	}
	return 0;
}

/* The node's clock at el host-seconds into the stream: 64-bit, the frame
 * carries its low 32 bits. */
static uint64_t node_clock(const nodesim *ns, uint8_t id, double el)
{
	/* Two's complement: a negative offset wraps as the 32-bit clock does. */
	double node_s = el * (1.0 + ns->o.clock_drift_ppm * 1e-6) + ns->o.clock_offset_s;
	return (uint64_t)ns->clock0[id] + (uint64_t)llround(node_s * 1e6);
}

/* Beyond this lateness a simulator that woke after its start instant
 * starts from when it woke: catching up would send seconds in a burst. */
#define NODESIM_ANCHOR_MAX_S 1.0

/* The host (monotonic) instant the stream's time starts from. With
 * start_at it is that wall-clock instant, not the moment this process
 * woke after it: on a loaded machine simulators started "together" wake
 * milliseconds apart, and a stream timed from its own wake-up would put
 * the same source instant (a step, a swing's impact) that much later on
 * one port than on another, which no host can take out (it is in the
 * data, not in the link). Measured on pty-shop.sh at load 14: one
 * WitMotion simulator woke 3.8 ms after the other and the recorded steps
 * were 3.9 ms apart, while the host's mapping of each was within 0.4 ms
 * of its simulator's own schedule. A late wake is then only latency:
 * the first periods leave late, with their scheduled node times. */
static double stream_origin(const nodesim *ns)
{
	double mono = hostclock_mono();
	if (ns->o.start_at_unix <= 0)
		return mono;
	double late = hostclock_wall() - ns->o.start_at_unix;
	return late > 0 && late < NODESIM_ANCHOR_MAX_S ? mono - late : mono;
}

/* Sleep until the wall clock reaches t (unix seconds), or stop. */
static void wait_wall_clock(const nodesim *ns, double t)
{
	for (;;) {
		double left = t - hostclock_wall();
		if (left <= 0 || (ns->stop && atomic_load(ns->stop)))
			return;
		nap(left < 0.05 ? left : 0.05);
	}
}

static int send_info(nodesim *ns, double el, int with_status)
{
	uint8_t f[64];
	for (int i = 0; i < ns->n_ids; i++) {
		uint8_t id = ns->ids[i];
		uint32_t t = (uint32_t)node_clock(ns, id, el);
		size_t n = protocol_encode_info(f, id, ns->seq[id]++, t, ns->info[id]);
		int r = emit(ns, f, n);
		if (r < 0)
			return r;
		ns->st.frames++;
		ns->st.info_frames++;
		if (with_status) {
			/* A battery that slowly drains, a board that is warm. */
			double mv = 4150 - 0.5 * el;
			n = protocol_encode_status(f, id, ns->seq[id]++, t, (uint16_t)(mv < 3300 ? 3300 : mv),
						   31.5 + 0.1 * id);
			if ((r = emit(ns, f, n)) < 0)
				return r;
			ns->st.frames++;
		}
	}
	return 0;
}

static int every(long n, uint64_t k) { return n > 0 && k % (uint64_t)n == 0; }

static int send_garbage(nodesim *ns)
{
	uint8_t g[64];
	size_t len = 1 + swl_rng_next(&ns->rng) % sizeof g;
	for (size_t i = 0; i < len; i++) {
		double u = swl_rng_uniform(&ns->rng);
		g[i] = u < 0.1 ? 0xA5 : u < 0.15 ? 0x5A : u < 0.2 ? '$' : (uint8_t)swl_rng_next(&ns->rng);
	}
	ns->st.garbage++;
	ns->st.garbage_bytes += len;
	ns->st.fault_bytes += len;
	return emit(ns, g, len);
}

static int send_long_line(nodesim *ns)
{
	char line[NODESIM_LONG_LINE + 16];
	size_t n = (size_t)snprintf(line, sizeof line, "$IMU,1,0");
	while (n + 16 < NODESIM_LONG_LINE)
		n += (size_t)snprintf(line + n, sizeof line - n, ",1.234567");
	n += (size_t)snprintf(line + n, sizeof line - n, "*00\r\n");
	ns->st.long_lines++;
	ns->st.fault_bytes += n;
	return emit(ns, line, n);
}

/* A $IMU line with the values the binary frame would have carried. */
static int send_ascii(nodesim *ns, uint8_t id, uint64_t clk, const int16_t raw[9], int sum, int wrong)
{
	swl_sample s;
	protocol_sample_from_raw(raw, ns->info[id], &s);
	char line[256];
	int n = snprintf(line, sizeof line, "$IMU,%u,%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", id,
			 (double)clk / 1000.0, s.acc[0], s.acc[1], s.acc[2], s.gyro[0], s.gyro[1], s.gyro[2]);
	if (ns->info[id]->has_mag)
		n += snprintf(line + n, sizeof line - (size_t)n, ",%.9g,%.9g,%.9g", s.mag[0], s.mag[1], s.mag[2]);
	uint8_t x = 0;
	for (int i = 1; i < n; i++)
		x ^= (uint8_t)line[i];
	if (wrong)
		x ^= 0x5A;
	if (sum)
		n += snprintf(line + n, sizeof line - (size_t)n, "*%02X\r\n", x);
	else
		n += snprintf(line + n, sizeof line - (size_t)n, "\r\n");
	int r = emit(ns, line, (size_t)n);
	return r < 0 ? r : n;
}

static int send_sample(nodesim *ns, const swl_sample *src, double el)
{
	uint8_t id = src->node;
	uint64_t clk = node_clock(ns, id, el);
	int16_t raw[9];
	protocol_raw_from_sample(src, ns->info[id], raw);
	uint64_t k = ++ns->k;
	const nodesim_faults *f = &ns->o.faults;
	int r = 0;
	if (every(f->garbage, k) && (r = send_garbage(ns)) < 0)
		return r;
	if (every(f->longline, k) && (r = send_long_line(ns)) < 0)
		return r;
	if (every(f->drop, k)) {
		ns->seq[id]++;
		ns->st.dropped++;
		ns->st.lost++;
		return 0;
	}
	if (every(f->ascii, k) || every(f->nosum, k) || every(f->badsum, k)) {
		int bad = !every(f->ascii, k) && !every(f->nosum, k);
		int sum = every(f->ascii, k) || bad;
		if ((r = send_ascii(ns, id, clk, raw, sum, bad)) < 0)
			return r;
		if (bad) {
			ns->st.badsum++;
			ns->st.fault_bytes += (uint64_t)r;
		} else {
			if (sum)
				ns->st.ascii++;
			else
				ns->st.nosum++;
			ns->st.samples++;
		}
		return 0;
	}
	uint8_t fr[64];
	size_t n = protocol_encode_sample(fr, id, ns->seq[id]++, (uint32_t)clk, raw);
	if (every(f->flip, k)) {
		size_t byte = 3 + swl_rng_next(&ns->rng) % (n - 3);
		fr[byte] ^= (uint8_t)(1u << (swl_rng_next(&ns->rng) % 8));
		ns->st.flipped++;
	} else if (every(f->truncate, k)) {
		n = 3 + swl_rng_next(&ns->rng) % (n - 4);
		ns->st.truncated++;
	} else if (every(f->oversize, k)) {
		fr[2] = 255;
		ns->st.oversized++;
	} else {
		ns->st.frames++;
		ns->st.samples++;
		return emit(ns, fr, n);
	}
	ns->st.lost++;
	ns->st.fault_bytes += n;
	return emit(ns, fr, n);
}

/* Wait for a reader to open the terminal (unless no_wait). Returns 0 when
 * one did, 1 when stopped first. */
static int wait_reader(nodesim *ns, atomic_int *stop)
{
	if (ns->o.no_wait)
		return 0;
	/* The master reports POLLHUP until a reader opens the terminal. */
	for (;;) {
		if (stop && atomic_load(stop))
			return 1;
		struct pollfd p = {.fd = ns->master, .events = POLLOUT};
		if (poll(&p, 1, 0) >= 0 && !(p.revents & POLLHUP))
			return 0;
		nap(0.01);
	}
}

/* ---- bought sensors (shared/spec/devices.md) ----------------------------------- */

#define DEVICE_MAG_DIVIDER 20   /* x-IMU3: one field per 20 inertial messages */
#define DEVICE_HIGHG_RANGE_G 200.0
#define DEVICE_DEFAULT_CONTENT (WITMOTION_CONTENT_ACC | WITMOTION_CONTENT_GYRO | \
				WITMOTION_CONTENT_ANGLE | WITMOTION_CONTENT_MAG)

/* The next sample of node id at or after index i, or rec->n_samples. */
static size_t next_of_node(const recording *rec, size_t i, uint8_t id)
{
	while (i < rec->n_samples && rec->samples[i].node != id)
		i++;
	return i;
}

/* Take what the host wrote to the terminal: a WitMotion's configuration
 * commands (cfg), ignored bytes for an x-IMU3 (cfg NULL). */
static void take_host_bytes(nodesim *ns, witmotion_sim_config *cfg, double now)
{
	uint8_t b[256];
	ssize_t r;
	while ((r = read(ns->master, b, sizeof b)) > 0) {
		/* Kept for the summary, so a test sees what a host sent. */
		size_t keep = sizeof ns->st.host_bytes - ns->st.n_host_bytes;
		if (keep > (size_t)r)
			keep = (size_t)r;
		memcpy(ns->st.host_bytes + ns->st.n_host_bytes, b, keep);
		ns->st.n_host_bytes += keep;
		ns->st.host_bytes_total += (uint64_t)r;
		if (cfg)
			witmotion_sim_config_take(cfg, b, (size_t)r, now);
	}
	if (cfg) {
		ns->st.commands = (uint64_t)cfg->applied;
		ns->st.commands_ignored = (uint64_t)(cfg->ignored_locked + cfg->ignored_other);
	}
}

static int send_witmotion(nodesim *ns, const witmotion_sim_config *cfg, const swl_sample *s, double el)
{
	uint8_t out[5 * WITMOTION_PACKET_LEN];
	/* The sensor's clock: 12:00:00.000 at the start of the stream, plus
	 * the clock offset and drift asked for (a day wraps, as it does). */
	const long day_ms = 86400000L;
	double node_s = el * (1.0 + ns->o.clock_drift_ppm * 1e-6) + ns->o.clock_offset_s;
	long t_ms = (43200000L + lround(node_s * 1000.0)) % day_ms;
	size_t n = witmotion_encode_period(out, s, cfg->content, t_ms < 0 ? t_ms + day_ms : t_ms);
	ns->st.frames += n / WITMOTION_PACKET_LEN;
	ns->st.samples++;
	return emit(ns, out, n);
}

static int send_ximu3_msg(nodesim *ns, char letter, uint64_t t_us, const double *v, int nv)
{
	uint8_t out[128];
	int n = ns->o.ximu3_binary ? ximu3_encode_binary(out, sizeof out, letter, t_us, v, nv)
				   : ximu3_encode_ascii((char *)out, sizeof out, letter, t_us, v, nv);
	if (n < 0)
		return n;
	ns->st.frames++;
	return emit(ns, out, (size_t)n);
}

static double clampv(double v, double lim) { return v < -lim ? -lim : v > lim ? lim : v; }

/* One inertial message; a high-g one of the same instant when the main
 * accelerometer clips; every DEVICE_MAG_DIVIDER-th period a field. */
static int send_ximu3(nodesim *ns, const swl_sample *s, double el, uint64_t k)
{
	uint64_t t = node_clock(ns, s->node, el);
	double v[6], h[3];
	int clips = 0;
	for (int i = 0; i < 3; i++) {
		double g = s->acc[i] / SWL_GRAVITY;
		v[i] = s->gyro[i] * 180.0 / M_PI;
		v[3 + i] = clampv(g, XIMU3_ACC_RANGE_G);
		h[i] = clampv(g, DEVICE_HIGHG_RANGE_G);
		clips |= fabs(g) >= XIMU3_ACC_RANGE_G;
		v[i] = clampv(v[i], XIMU3_GYRO_RANGE_DPS);
	}
	int r = send_ximu3_msg(ns, 'I', t, v, 6);
	if (r == 0 && clips)
		r = send_ximu3_msg(ns, 'H', t, h, 3);
	if (r == 0 && k % DEVICE_MAG_DIVIDER == 0 && !(s->flags & SWL_FLAG_MAG_MISSING)) {
		double m[3];
		for (int i = 0; i < 3; i++)
			m[i] = s->mag[i] / XIMU3_MAG_UT_PER_AU; /* the device's a.u. */
		r = send_ximu3_msg(ns, 'M', t, m, 3);
	}
	ns->st.samples++;
	return r;
}

/* Serve one node as a bought sensor: an output period every 1/rate s of
 * host time from h0 (stream_origin), each with the recording's latest
 * sample of that node. */
static int run_device(nodesim *ns, atomic_int *stop, double h0)
{
	const recording *rec = ns->rec;
	const int wit = ns->o.device == NODESIM_WITMOTION;
	uint8_t id = ns->o.device_node ? ns->o.device_node : ns->ids[0];
	size_t i = next_of_node(rec, 0, id);
	if (i == rec->n_samples)
		return SWL_ERR_ARG; /* nodesim_new checked the node is there */
	witmotion_sim_config cfg;
	int rate = ns->o.device_rate_hz > 0 ? ns->o.device_rate_hz : wit ? 100 : 400;
	witmotion_sim_config_init(&cfg, rate, ns->o.device_content ? ns->o.device_content
							   : DEVICE_DEFAULT_CONTENT);
	const double first = rec->samples[i].t;
	size_t last = i;
	for (size_t j = i; j < rec->n_samples; j = next_of_node(rec, j + 1, id))
		last = j;
	const double span = rec->samples[last].t - first;
	const double src_period = rec->session.rate_hz > 0 ? 1.0 / rec->session.rate_hz : 1.0 / rate;
	double loop_off = 0;
	double next = h0;
	double late = 0; /* this period's link latency, s */
	uint64_t k = 0;
	int r = 0;
	while (!(stop && atomic_load(stop))) {
		double now = hostclock_mono();
		take_host_bytes(ns, wit ? &cfg : NULL, now - h0);
		if (wit)
			rate = cfg.rate_hz;
		if (now < next + late) {
			if ((r = flush_out(ns)) < 0)
				break;
			double wait = next + late - now;
			nap(wait < 0.005 ? wait : 0.005); /* commands are read this often */
			continue;
		}
		double el = next - h0;
		double rt = first + el * ns->o.speed - loop_off;
		size_t j;
		while ((j = next_of_node(rec, i + 1, id)) < rec->n_samples && rec->samples[j].t <= rt)
			i = j;
		if (rt > rec->samples[last].t + src_period) { /* the end */
			if (!ns->o.loop)
				break;
			/* One loop is the file's length (plus its own period,
			 * as protocol v1 loops), whatever the output rate, so
			 * that looping devices keep time with each other. */
			loop_off += span + src_period;
			ns->st.loops++;
			i = next_of_node(rec, 0, id);
		}
		r = wit ? send_witmotion(ns, &cfg, &rec->samples[i], el) : send_ximu3(ns, &rec->samples[i], el, ++k);
		if (r < 0)
			break;
		/* The link's latency, as for protocol v1: the next period
		 * leaves 0..latency_ms after its time, in order. */
		if (ns->o.latency_ms > 0)
			late = swl_rng_uniform(&ns->lat_rng) * ns->o.latency_ms * 1e-3;
		next += 1.0 / rate;
		if (next < now - 1.0)
			next = now; /* fell a second behind: do not burst to catch up */
	}
	ns->st.rate_hz = rate;
	if (r == 0)
		r = flush_out(ns);
	if (r == 0 && !(stop && atomic_load(stop)))
		nap(0.2);
	return r;
}

int nodesim_run(nodesim *ns, atomic_int *stop)
{
	const recording *rec = ns->rec;
	ns->stop = stop;
	if (wait_reader(ns, stop))
		return 0;
	if (ns->o.start_at_unix > 0)
		wait_wall_clock(ns, ns->o.start_at_unix);
	const double h0 = stream_origin(ns);
	if (ns->o.device != NODESIM_SWINGLAB)
		return run_device(ns, stop, h0);
	const double speed = ns->o.speed;
	const double first = rec->samples[0].t;
	const double span = rec->samples[rec->n_samples - 1].t - first;
	const double period = rec->session.rate_hz > 0 ? 1.0 / rec->session.rate_hz
			      : rec->n_samples > 1 ? span / (double)(rec->n_samples - 1) : 0.01;
	double loop_off = 0;
	double late = 0; /* this sample's link latency, s */
	double next_info = h0;
	long info_rounds = 0;
	size_t i = 0;
	int r = 0;
	while (!(stop && atomic_load(stop))) {
		if (i == rec->n_samples) {
			if (!ns->o.loop)
				break;
			loop_off += span + period;
			ns->st.loops++;
			i = 0;
		}
		if (ns->o.nodes_set && !ns->o.only[rec->samples[i].node]) {
			i++;
			continue;
		}
		double el = (rec->samples[i].t - first + loop_off) / speed;
		double now = hostclock_mono();
		if (now >= next_info) {
			if ((r = send_info(ns, now - h0, info_rounds % 5 == 0)) < 0)
				break;
			info_rounds++;
			next_info += 1.0;
			if (next_info < now)
				next_info = now + 1.0;
		}
		if (now < h0 + el + late) {
			if ((r = flush_out(ns)) < 0)
				break;
			double wait = h0 + el + late - now;
			double until_info = next_info - now;
			if (until_info < wait)
				wait = until_info;
			nap(wait < 0.05 ? wait : 0.05);
			continue;
		}
		if ((r = send_sample(ns, &rec->samples[i], el)) < 0)
			break;
		i++;
		/* The next frame's delay; frames leave in order, so one drawn
		 * shorter than the last waits for nothing. */
		if (ns->o.latency_ms > 0)
			late = swl_rng_uniform(&ns->lat_rng) * ns->o.latency_ms * 1e-3;
	}
	/* A last INFO round: a faulty last SAMPLE is then followed by valid
	 * frames, so a host can count it. */
	if (r == 0 && !(stop && atomic_load(stop)))
		r = send_info(ns, hostclock_mono() - h0, 0);
	if (r == 0)
		r = flush_out(ns);
	/* Give a reader a moment to take the last bytes before the caller
	 * closes the terminal (the master cannot see the slave's queue). */
	if (r == 0 && !(stop && atomic_load(stop)))
		nap(0.2);
	return r;
}
