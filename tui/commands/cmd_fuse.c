/* SPDX-License-Identifier: MIT */
/* swinglab fuse FILE [-o OUT] [--no-mag] [--smooth] [--joints] ...:
 * the fused orientation (sensor -> ENU) of every sample as CSV
 * t_s,node,qw,qx,qy,qz, one line per input sample in input order, plus
 * joint-angle columns with --joints.
 *
 * The default (causal, no joints) of a regular file with a rate_hz header
 * is streamed through recording_scan's block pipeline: parse, per-node
 * fusion, formatting and writing overlap on the worker threads, in
 * constant memory. --smooth, --joints, pipes and files without a rate take
 * the whole-file path: load, fuse the nodes in parallel threads, format in
 * parallel chunks, write in order. Both give the same bytes (tests/fuse.sh),
 * except that a node redeclared mid-file with other ranges is fused
 * streamed with the ranges it had at its first sample, whole-file with the
 * last ones. */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/base/error.h"
#include "core/sensor/fusion.h"
#include "core/sensor/joints.h"
#include "core/swing/analysis.h"
#include "core/base/quat.h"
#include "core/base/sample.h"
#include "io/numfmt.h"
#include "io/recording.h"
#include "tui/commands/commands.h"
#include "tui/cmdtable.h"

#define DEG (M_PI / 180.0)
#define MAX_THREADS 16
#define MAX_JOINTS 8

static const cmdtable_opt fuse_opts[] = {
	{CT_FILE("--output", "OUT", "write to OUT instead of stdout"), .short_name = 'o'},
	{CT_FLAG("--no-mag", "6D: ignore the magnetometers (heading relative)")},
	{CT_FLAG("--smooth", "offline forward-backward fusion instead of the causal filter")},
	{CT_FLAG("--joints", "add joint-angle columns (deg) for every joint whose two nodes the recording has: "
			     "lead wrist (wrist/forearm, thumb/hand), hips (pelvis, thigh), knees (thigh, shank), "
			     "ankles (shank, foot); columns SIDE_JOINT_ANGLE_deg, angles flexion, adduction, "
			     "rotation (wrist: flexion, ulnar_dev, pronation), ISB Z-X-Y, zero at the address "
			     "pose; needs the magnetometer")},
	{CT_DOUBLE("--facing", "DEG", -360, 360, "90", "deg",
		   "the golfer's facing at address, ENU yaw from east towards north (90: facing north)")},
	{CT_DOUBLE("--calib", "S", 0, 3600, "0.5", "s",
		   "the address pose used for the calibration: the first S seconds of the recording; its "
		   "headings are corrected as the magnetometer offsets get learnt later")},
	{CT_INT("--threads", "N", 1, MAX_THREADS, "2", "", "worker threads")},
	{CT_FLAG("--timing", "print the wall time of each stage (read, fuse, joints, format+write) and the "
			     "samples on stderr")},
};

static int fuse_exec(const cmdtable_args *a);

const cmdtable_command cmd_fuse_table = {
	.name = "fuse",
	.synopsis = "FILE [-o OUT] [--no-mag] [--smooth] [--joints] [--facing DEG] [--calib S] [--threads N]",
	.about = "Fused orientation of every sample of the recording FILE, as CSV\n"
		 "t_s,node,qw,qx,qy,qz (sensor to world, ENU, scalar first), one line per\n"
		 "input sample in input order (nan before a node's first usable sample).\n",
	.opts = fuse_opts,
	.n_opts = CT_COUNT(fuse_opts),
	.min_args = 1,
	.max_args = 1,
	.exec = fuse_exec,
};

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- fast fixed-point formatting --------------------------------------- */

static char *put_uint(char *p, uint64_t v)
{
	char tmp[24];
	int n = 0;
	do {
		tmp[n++] = (char)('0' + v % 10);
		v /= 10;
	} while (v);
	while (n)
		*p++ = tmp[--n];
	return p;
}

/* v with exactly `dec` decimals, printf's rounding, "nan" when not
 * finite, no sign on a zero (io/numfmt.h). */
static char *put_fixed(char *p, double v, int dec)
{
	return p + numfmt_fixed(p, NUMFMT_SHORT, v, dec, NUMFMT_NO_NEG_ZERO);
}

/* ---- fusion per node ------------------------------------------------------ */

typedef struct node_job {
	const recording *rec;
	int node;                  /* node id */
	const swl_node_info *info;
	size_t *idx;               /* rows of this node, in order */
	size_t n;
	int use_mag, smooth;
	double rate;
	swl_quat *q_out;           /* shared: q_out[row] */
	unsigned char *valid;      /* shared: 1 where q_out[row] is set */
	float *shift;              /* shared, or NULL: per row, the heading error (rad)
				    * of the node's orientation at the end of the
				    * calibration window, as the offset learnt since
				    * says (swl_fusion_mark_heading; 0 inside it) */
	double calib_end;          /* t_s where that window ends */
	swl_fusion_stats stats;
	int rc;
} node_job;

/* A calibrated node whose field had another strength than where it was
 * calibrated for most of the recording: steel nearby, and no filter can
 * tell magnetic north there. Said once per node, on stderr. */
static void warn_field(const char *path, const swl_node_info *ni, const swl_fusion_stats *st)
{
	if (!ni || !(ni->mag_field_ut > 0.0) || st->mag_used == 0 || 2 * st->mag_off_strength < st->mag_used)
		return;
	fprintf(stderr, "swinglab fuse: %s: node %d (%s): the field's strength was off its calibrated %.1f uT "
		"in %.0f %% of the samples (steel nearby?): its heading need not point to magnetic north\n", path,
		ni->id, swl_placement_name(ni->placement), ni->mag_field_ut,
		100.0 * (double)st->mag_off_strength / (double)st->mag_used);
}

static void *fuse_node(void *arg)
{
	node_job *j = arg;
	swl_fusion_params p;
	swl_fusion_params_default(&p);
	p.use_mag = j->use_mag;
	swl_fusion_params_node(&p, j->info);
	double range = j->info ? j->info->gyro_range_dps : SWL_DEFAULT_GYRO_RANGE_DPS;
	const swl_sample *all = j->rec->samples;
	if (j->smooth) {
		swl_sample *s = malloc(j->n * sizeof *s);
		swl_quat *q = malloc(j->n * sizeof *q);
		if (!s || !q) {
			free(s);
			free(q);
			j->rc = SWL_ERR_MEM;
			return NULL;
		}
		for (size_t k = 0; k < j->n; k++)
			s[k] = all[j->idx[k]];
		j->rc = swl_fusion_smooth(&p, j->rate, range, s, j->n, q, &j->stats);
		if (j->rc == 0) {
			int started = 0;
			for (size_t k = 0; k < j->n; k++) {
				started |= !(s[k].flags & (SWL_FLAG_ACC_MISSING | SWL_FLAG_GYRO_MISSING));
				j->q_out[j->idx[k]] = q[k];
				j->valid[j->idx[k]] = (unsigned char)started;
			}
		}
		free(s);
		free(q);
		return NULL;
	}
	swl_fusion *f = NULL;
	j->rc = swl_fusion_new(&p, j->rate, range, &f);
	if (j->rc != 0)
		return NULL;
	int started = 0, marked = 0;
	swl_fusion_mark mk;
	for (size_t k = 0; k < j->n; k++) {
		size_t r = j->idx[k];
		if (swl_fusion_update(f, &all[r]))
			started = 1;
		j->q_out[r] = swl_fusion_get_quat(f);
		j->valid[r] = (unsigned char)started;
		if (j->shift) {
			if (!marked || all[r].t <= j->calib_end) {
				swl_fusion_mark_get(f, &mk);
				marked = 1;
				j->shift[r] = 0.0f;
			} else {
				j->shift[r] = (float)swl_fusion_mark_heading(f, &mk);
			}
		}
	}
	j->stats = *swl_fusion_get_stats(f);
	swl_fusion_free(f);
	return NULL;
}

typedef struct fuse_queue {
	node_job *jobs;
	int n, next;
	pthread_mutex_t lock;
} fuse_queue;

static void *fuse_worker(void *arg)
{
	fuse_queue *q = arg;
	for (;;) {
		pthread_mutex_lock(&q->lock);
		int k = q->next < q->n ? q->next++ : -1;
		pthread_mutex_unlock(&q->lock);
		if (k < 0)
			return NULL;
		fuse_node(&q->jobs[k]);
	}
}

/* ---- joints ------------------------------------------------------------------ */

typedef struct joint_col {
	swl_joint j;
	int prox, dist;            /* node indices in the session */
	char name[48];             /* "lead_knee" */
} joint_col;

static int find_joints(const swl_session *ses, joint_col *jc)
{
	int n = 0;
	for (int kind = 0; kind < SWL_JOINT_KIND_COUNT; kind++)
		for (int lead = 1; lead >= 0; lead--) {
			int pp[2], dp[2];
			if (swl_joint_placements(kind, lead, pp, dp) != 0)
				continue;
			int pi = swl_session_find_placement(ses, pp[0]);
			if (pi < 0 && pp[1])
				pi = swl_session_find_placement(ses, pp[1]);
			int di = swl_session_find_placement(ses, dp[0]);
			if (di < 0 && dp[1])
				di = swl_session_find_placement(ses, dp[1]);
			if (pi < 0 || di < 0 || n >= MAX_JOINTS)
				continue;
			swl_joint_init(&jc[n].j, kind, lead, ses->handedness);
			jc[n].prox = pi;
			jc[n].dist = di;
			snprintf(jc[n].name, sizeof jc[n].name, "%s_%s", lead ? "lead" : "trail",
				 swl_joint_name(kind));
			n++;
		}
	return n;
}

/* ---- output --------------------------------------------------------------- */

typedef struct fmt_job {
	const recording *rec;
	const swl_quat *q;
	const unsigned char *valid;
	size_t from, to;
	/* joints: angles per row, n_ang per row (NULL: none) */
	const float *ang;
	int n_ang;
	char *buf;
	size_t len;
	int rc;
} fmt_job;

#define ROW_MAX 80
#define ANG_MAX 12

/* "t_s,node,qw,qx,qy,qz" of one row (q NULL: not yet fused, nan), without
 * the newline; at most ROW_MAX bytes. */
static char *put_row(char *p, const swl_sample *s, const swl_quat *q)
{
	p = put_fixed(p, s->t, 6);
	*p++ = ',';
	p = put_uint(p, s->node);
	if (q) {
		double v[4] = {q->w, q->x, q->y, q->z};
		if (v[0] < 0.0)
			for (int i = 0; i < 4; i++)
				v[i] = -v[i]; /* scalar part non-negative */
		for (int i = 0; i < 4; i++) {
			*p++ = ',';
			p = put_fixed(p, v[i], 7);
		}
	} else {
		memcpy(p, ",nan,nan,nan,nan", 16);
		p += 16;
	}
	return p;
}

static void *format_rows(void *arg)
{
	fmt_job *f = arg;
	size_t per_row = ROW_MAX + (size_t)f->n_ang * ANG_MAX;
	f->buf = malloc((f->to - f->from) * per_row + 1);
	if (!f->buf) {
		f->rc = SWL_ERR_MEM;
		return NULL;
	}
	char *p = f->buf;
	for (size_t r = f->from; r < f->to; r++) {
		p = put_row(p, &f->rec->samples[r], f->valid[r] ? &f->q[r] : NULL);
		for (int a = 0; a < f->n_ang; a++) {
			*p++ = ',';
			p = put_fixed(p, f->ang[r * (size_t)f->n_ang + a], 3);
		}
		*p++ = '\n';
	}
	f->len = (size_t)(p - f->buf);
	f->rc = 0;
	return NULL;
}

/* ---- the streamed path: recording_scan's pipeline ----------------------- */

/* Per part of a block in the ring: the fused orientation of each node's
 * rows and the formatted text. */
typedef struct stream_part {
	swl_quat *q[SWL_MAX_NODES];
	unsigned char *valid[SWL_MAX_NODES];
	size_t cap[SWL_MAX_NODES];
	char *buf;
	size_t len, buf_cap;
} stream_part;

typedef struct fuse_stream {
	const char *path, *out_path;
	FILE *out;
	int no_mag;
	swl_analysis *a;           /* fuse-only: core/swing/analysis.h wires the filters */
	int started[SWL_MAX_NODES];
	stream_part part[RECORDING_SCAN_RING][RECORDING_SCAN_MAX_PARTS];
	char msg[RECORDING_MSG_LEN + 64]; /* a callback's error for people */
} fuse_stream;

static int stream_begin(void *ctx, const swl_session *s)
{
	fuse_stream *fs = ctx;
	if (!(s->rate_hz > 0.0))
		return 1; /* the rate comes from the data: the whole-file path */
	fs->out = fs->out_path ? fopen(fs->out_path, "w") : stdout;
	if (!fs->out) {
		snprintf(fs->msg, sizeof fs->msg, "%s: %s", fs->out_path, strerror(errno));
		return SWL_ERR_IO;
	}
	fputs("t_s,node,qw,qx,qy,qz\n", fs->out);
	swl_analysis_opts o;
	swl_analysis_opts_default(&o);
	o.use_mag = !fs->no_mag;
	o.fuse_only = 1;
	int rc = swl_analysis_begin(s, &o, 0, &fs->a);
	if (rc < 0)
		snprintf(fs->msg, sizeof fs->msg, "%s: %s", fs->path, swl_strerror(rc));
	return rc;
}

/* Between blocks: nodes the block declared get their filters. */
static int stream_parsed(void *ctx, const recording_block *b)
{
	fuse_stream *fs = ctx;
	int rc = swl_analysis_add_session(fs->a, b->session);
	if (rc < 0)
		snprintf(fs->msg, sizeof fs->msg, "%s: %s", fs->path, swl_strerror(rc));
	return rc;
}

/* Fuse one node's rows of a block, part after part, through the
 * analysis' filter of the node (fuse-only: its track holds the part). */
static int stream_node(void *ctx, const recording_block *b, int slot)
{
	fuse_stream *fs = ctx;
	int started = fs->started[slot];
	for (int i = 0; i < b->n_parts; i++) {
		const recording_part *rp = &b->parts[i];
		stream_part *sp = &fs->part[b->ring][i];
		size_t n = rp->node_n[slot];
		/* A part may hold none of this node's rows (bad lines, another
		 * node's stretch): nothing to fuse, and no buffer to copy to. */
		if (n == 0)
			continue;
		if (n > sp->cap[slot]) {
			size_t nc = n + n / 4;
			swl_quat *nq = realloc(sp->q[slot], nc * sizeof *nq);
			if (nq)
				sp->q[slot] = nq;
			unsigned char *nv = realloc(sp->valid[slot], nc);
			if (nv)
				sp->valid[slot] = nv;
			if (!nq || !nv) {
				snprintf(fs->msg, sizeof fs->msg, "%s: out of memory", fs->path);
				return SWL_ERR_MEM;
			}
			sp->cap[slot] = nc;
		}
		const swl_sample *s = rp->node_s[slot];
		int rc = swl_analysis_add(fs->a, slot, s, n);
		if (rc < 0) {
			snprintf(fs->msg, sizeof fs->msg, "%s: node %d: %s", fs->path,
				 b->session->nodes[slot].id, swl_strerror(rc));
			return rc;
		}
		memcpy(sp->q[slot], fs->a->nodes[slot].q, n * sizeof *sp->q[slot]);
		unsigned char *v = sp->valid[slot];
		/* nan before the node's first sample with acc and gyro */
		for (size_t k = 0; k < n; k++) {
			started |= !(s[k].flags & (SWL_FLAG_ACC_MISSING | SWL_FLAG_GYRO_MISSING));
			v[k] = (unsigned char)started;
		}
	}
	fs->started[slot] = started;
	return 0;
}

/* Format the rows of one part in input order. */
static int stream_part_fmt(void *ctx, const recording_block *b, int i)
{
	fuse_stream *fs = ctx;
	const recording_part *rp = &b->parts[i];
	stream_part *sp = &fs->part[b->ring][i];
	size_t need = rp->n * (ROW_MAX + 1) + 1;
	if (need > sp->buf_cap) {
		char *nb = realloc(sp->buf, need + need / 4);
		if (!nb) {
			snprintf(fs->msg, sizeof fs->msg, "%s: out of memory", fs->path);
			return SWL_ERR_MEM;
		}
		sp->buf = nb;
		sp->buf_cap = need + need / 4;
	}
	size_t cur[SWL_MAX_NODES + 1] = {0};
	char *p = sp->buf;
	for (size_t r = 0; r < rp->n; r++) {
		unsigned sl = rp->slot[r];
		size_t k = cur[sl]++;
		p = put_row(p, &rp->node_s[sl][k], sl < SWL_MAX_NODES && sp->valid[sl][k] ? &sp->q[sl][k] : NULL);
		*p++ = '\n';
	}
	sp->len = (size_t)(p - sp->buf);
	return 0;
}

/* Write a block's text, in order. */
static int stream_done(void *ctx, const recording_block *b)
{
	fuse_stream *fs = ctx;
	for (int i = 0; i < b->n_parts; i++) {
		stream_part *sp = &fs->part[b->ring][i];
		if (fwrite(sp->buf, 1, sp->len, fs->out) != sp->len) {
			snprintf(fs->msg, sizeof fs->msg, "%s: %s", fs->out_path ? fs->out_path : "stdout",
				 strerror(errno));
			return SWL_ERR_IO;
		}
	}
	return 0;
}

/* The default causal fuse of a regular file with a rate in its header,
 * streamed. Returns the exit status, or -1 if the file needs the
 * whole-file path (not a regular file, no rate_hz). */
static int fuse_streamed(const char *path, const char *out_path, int no_mag, int threads, int timing)
{
	double t0 = now_s();
	fuse_stream *fs = calloc(1, sizeof *fs);
	if (!fs) {
		fprintf(stderr, "swinglab fuse: %s: out of memory\n", path);
		return 1;
	}
	fs->path = path;
	fs->out_path = out_path;
	fs->no_mag = no_mag;
	recording_scan_ops ops = {.ctx = fs, .begin = stream_begin, .parsed = stream_parsed, .node = stream_node,
				  .part = stream_part_fmt, .done = stream_done};
	char err[RECORDING_MSG_LEN];
	recording *rec = NULL;
	int rc = recording_scan(path, threads, &ops, &rec, err, sizeof err);
	int ret = 1;
	if (rc == 1) {
		ret = -1;
	} else if (rc < 0) {
		fprintf(stderr, "swinglab fuse: %s\n", err[0] ? err : fs->msg);
	} else if ((rc = swl_analysis_end(fs->a, &rec->session, (long)rec->n_samples)) < 0) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", path, swl_strerror(rc));
	} else {
		long missing = fs->a->missing_samples, saturated = 0;
		for (int k = 0; k < fs->a->n_nodes; k++)
			if (fs->a->nodes[k].off + fs->a->nodes[k].n > 0) {
				saturated += fs->a->nodes[k].fusion.gyro_saturated;
				warn_field(path, &rec->session.nodes[k], &fs->a->nodes[k].fusion);
			}
		if (rec->stats.bad_lines > 0)
			fprintf(stderr, "swinglab fuse: %ld bad line%s skipped; first: %s\n", rec->stats.bad_lines,
				rec->stats.bad_lines == 1 ? "" : "s", rec->stats.first_bad_msg);
		if (fflush(fs->out) != 0 || ferror(fs->out)) {
			fprintf(stderr, "swinglab fuse: %s: %s\n", out_path ? out_path : "stdout", strerror(errno));
		} else {
			if (missing > 0 || saturated > 0)
				fprintf(stderr, "swinglab fuse: %s: %ld sample%s with missing acc/gyro not fed; "
					"%ld with a saturated gyroscope axis bridged\n", path, missing,
					missing == 1 ? "" : "s", saturated);
			if (timing)
				fprintf(stderr, "swinglab fuse: %zu samples: read, fuse, format and write "
					"pipelined in %.3f s\n", rec->n_samples, now_s() - t0);
			ret = 0;
		}
	}
	if (fs->out && fs->out != stdout && fclose(fs->out) != 0 && ret == 0) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", out_path, strerror(errno));
		ret = 1;
	}
	swl_analysis_free(fs->a);
	for (int r = 0; r < RECORDING_SCAN_RING; r++)
		for (int i = 0; i < RECORDING_SCAN_MAX_PARTS; i++) {
			stream_part *sp = &fs->part[r][i];
			for (int k = 0; k < SWL_MAX_NODES; k++) {
				free(sp->q[k]);
				free(sp->valid[k]);
			}
			free(sp->buf);
		}
	free(fs);
	recording_free(rec);
	return ret;
}

int cmd_fuse(int argc, char **argv)
{
	return cmdtable_run(&cmd_fuse_table, argc, argv);
}

static int fuse_exec(const cmdtable_args *args)
{
	const char *out_path = cmdtable_string(args, "--output");
	int no_mag = cmdtable_given(args, "--no-mag"), smooth = cmdtable_given(args, "--smooth"),
	    joints = cmdtable_given(args, "--joints"), timing = cmdtable_given(args, "--timing");
	double facing_deg = cmdtable_double(args, "--facing"), calib_s = cmdtable_double(args, "--calib");
	long threads = cmdtable_long(args, "--threads");
	double t_start = now_s(), t_read = 0, t_fuse = 0, t_joint = 0;
	if (joints && no_mag)
		return cmdtable_usage_error(args, "--joints needs the magnetometer heading to put the "
					       "segments in one frame; drop --no-mag");
	const char *path = args->argv[0];
	if (!smooth && !joints) {
		int r = fuse_streamed(path, out_path, no_mag, (int)threads, timing);
		if (r >= 0)
			return r;
	}
	char err[RECORDING_MSG_LEN];
	recording *rec;
	if (recording_load_threads(path, (int)threads, &rec, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab fuse: %s\n", err);
		return 1;
	}
	if (rec->stats.bad_lines > 0)
		fprintf(stderr, "swinglab fuse: %ld bad line%s skipped; first: %s\n", rec->stats.bad_lines,
			rec->stats.bad_lines == 1 ? "" : "s", rec->stats.first_bad_msg);
	const swl_session *ses = &rec->session;
	size_t n = rec->n_samples;
	t_read = now_s();
	int ret = 1;
	FILE *out = NULL;
	swl_quat *q = malloc((n ? n : 1) * sizeof *q);
	unsigned char *valid = calloc(n ? n : 1, 1);
	size_t *idx = malloc((n ? n : 1) * sizeof *idx);
	float *ang = NULL, *shift = joints && !smooth ? malloc((n ? n : 1) * sizeof *shift) : NULL;
	node_job jobs[SWL_MAX_NODES];
	int nj = 0;
	fmt_job fj[MAX_THREADS];
	int nf = 0;
	if (!q || !valid || !idx || (joints && !smooth && !shift)) {
		fprintf(stderr, "swinglab fuse: %s: out of memory\n", path);
		goto done;
	}
	/* Rows per node: counting sort by session index (unknown ids last). */
	size_t count[SWL_MAX_NODES + 1] = {0}, start[SWL_MAX_NODES + 1];
	unsigned char slot[256];
	memset(slot, SWL_MAX_NODES, sizeof slot);
	for (int i = 0; i < ses->n_nodes; i++)
		slot[ses->nodes[i].id] = (unsigned char)i;
	for (size_t r = 0; r < n; r++)
		count[slot[rec->samples[r].node]]++;
	size_t acc = 0;
	for (int i = 0; i <= SWL_MAX_NODES; i++) {
		start[i] = acc;
		acc += count[i];
	}
	size_t fill[SWL_MAX_NODES + 1];
	memcpy(fill, start, sizeof fill);
	for (size_t r = 0; r < n; r++)
		idx[fill[slot[rec->samples[r].node]]++] = r;
	/* The rate analyze uses too (core/swing/analysis.h): the header's,
	 * else one estimate from the first node's time stamps. */
	double rate = swl_analysis_rate(ses, rec->samples, n);
	if (!(rate > 0)) {
		fprintf(stderr, "swinglab fuse: %s: no rate_hz header and too few samples to estimate the rate\n",
			path);
		goto done;
	}
	for (int i = 0; i < ses->n_nodes; i++) {
		if (count[i] == 0)
			continue;
		node_job *j = &jobs[nj++];
		memset(j, 0, sizeof *j);
		j->rec = rec;
		j->node = ses->nodes[i].id;
		j->info = &ses->nodes[i];
		j->idx = idx + start[i];
		j->n = count[i];
		j->use_mag = !no_mag && ses->nodes[i].has_mag;
		j->smooth = smooth;
		j->rate = rate;
		j->q_out = q;
		j->valid = valid;
		j->shift = shift;
		j->calib_end = (n ? rec->samples[0].t : 0.0) + calib_s;
	}
	/* Fuse: the threads take the nodes from a shared queue. */
	{
		fuse_queue fq = {jobs, nj, 0, PTHREAD_MUTEX_INITIALIZER};
		pthread_t th[MAX_THREADS];
		int m = 0;
		for (int k = 0; k < threads && k < nj; k++)
			if (pthread_create(&th[m], NULL, fuse_worker, &fq) == 0)
				m++;
		if (m == 0)
			fuse_worker(&fq);
		for (int k = 0; k < m; k++)
			pthread_join(th[k], NULL);
	}
	t_fuse = now_s();
	long missing = 0, saturated = 0;
	for (int k = 0; k < nj; k++) {
		if (jobs[k].rc != 0) {
			fprintf(stderr, "swinglab fuse: %s: node %d: %s\n", path, jobs[k].node,
				swl_strerror(jobs[k].rc));
			goto done;
		}
		missing += jobs[k].stats.missing;
		saturated += jobs[k].stats.gyro_saturated;
		warn_field(path, jobs[k].info, &jobs[k].stats);
	}
	/* Joint angles on the time-ordered rows, with the latest orientation
	 * of each node (nodes interleave instant by instant). */
	joint_col jc[MAX_JOINTS];
	int n_joint = joints ? find_joints(ses, jc) : 0;
	if (joints && n_joint == 0)
		fprintf(stderr, "swinglab fuse: %s: no joint has both of its nodes; no joint columns\n", path);
	if (n_joint > 0) {
		for (int k = 0; k < ses->n_nodes; k++)
			if (!ses->nodes[k].has_mag) {
				fprintf(stderr, "swinglab fuse: %s: node %d has no magnetometer: its heading "
					"is relative and its joint angles are mixed up\n", path, ses->nodes[k].id);
				break;
			}
		ang = malloc(n * (size_t)n_joint * 3 * sizeof *ang);
		if (!ang) {
			fprintf(stderr, "swinglab fuse: %s: out of memory\n", path);
			goto done;
		}
		/* Calibration: mean orientation of each node over the address window. */
		double t0 = n ? rec->samples[0].t : 0.0;
		swl_quat sum[SWL_MAX_NODES];
		int have[SWL_MAX_NODES] = {0};
		for (int k = 0; k < SWL_MAX_NODES; k++)
			sum[k] = (swl_quat){0, 0, 0, 0};
		for (size_t r = 0; r < n; r++) {
			int si = slot[rec->samples[r].node];
			if (si >= SWL_MAX_NODES || !valid[r])
				continue;
			if (rec->samples[r].t - t0 > calib_s && have[si])
				continue;
			swl_quat x = q[r];
			if (have[si] && x.w * sum[si].w + x.x * sum[si].x + x.y * sum[si].y + x.z * sum[si].z < 0)
				x = (swl_quat){-x.w, -x.x, -x.y, -x.z};
			sum[si].w += x.w;
			sum[si].x += x.x;
			sum[si].y += x.y;
			sum[si].z += x.z;
			have[si] = 1;
		}
		for (int k = 0; k < n_joint; k++)
			swl_joint_calibrate(&jc[k].j, swl_quat_normalize(sum[jc[k].prox]),
					    swl_quat_normalize(sum[jc[k].dist]), facing_deg * DEG);
		swl_quat cur[SWL_MAX_NODES];
		float cur_sh[SWL_MAX_NODES] = {0};
		int cur_ok[SWL_MAX_NODES] = {0};
		for (size_t r = 0; r < n; r++) {
			int si = slot[rec->samples[r].node];
			if (si < SWL_MAX_NODES && valid[r]) {
				cur[si] = q[r];
				cur_ok[si] = 1;
				if (shift)
					cur_sh[si] = shift[r];
			}
			for (int k = 0; k < n_joint; k++) {
				float *o = &ang[(r * (size_t)n_joint + (size_t)k) * 3];
				if (!cur_ok[jc[k].prox] || !cur_ok[jc[k].dist]) {
					o[0] = o[1] = o[2] = NAN;
					continue;
				}
				double a[3];
				/* the address headings, as the offset learnt since says */
				if (shift)
					swl_joint_shift_address(&jc[k].j, cur_sh[jc[k].prox], cur_sh[jc[k].dist]);
				swl_joint_angles(&jc[k].j, cur[jc[k].prox], cur[jc[k].dist], a);
				for (int i = 0; i < 3; i++)
					o[i] = (float)(a[i] / DEG);
			}
		}
	}
	t_joint = now_s();
	out = out_path ? fopen(out_path, "w") : stdout;
	if (!out) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", out_path, strerror(errno));
		goto done;
	}
	/* Header, then the rows formatted in parallel chunks, written in order. */
	fputs("t_s,node,qw,qx,qy,qz", out);
	for (int k = 0; k < n_joint; k++)
		for (int i = 0; i < 3; i++)
			fprintf(out, ",%s_%s_deg", jc[k].name, swl_joint_angle_name(jc[k].j.kind, i));
	fputc('\n', out);
	const size_t chunk = 1u << 20;
	for (size_t r0 = 0; r0 < n;) {
		pthread_t th[MAX_THREADS];
		nf = 0;
		for (; nf < threads && r0 < n; nf++) {
			fmt_job *f = &fj[nf];
			memset(f, 0, sizeof *f);
			f->rec = rec;
			f->q = q;
			f->valid = valid;
			f->ang = ang;
			f->n_ang = n_joint * 3;
			f->from = r0;
			f->to = r0 + chunk < n ? r0 + chunk : n;
			r0 = f->to;
			if (pthread_create(&th[nf], NULL, format_rows, f) != 0) {
				format_rows(f);
				th[nf] = pthread_self();
			}
		}
		for (int k = 0; k < nf; k++)
			if (!pthread_equal(th[k], pthread_self()))
				pthread_join(th[k], NULL);
		for (int k = 0; k < nf; k++) {
			if (fj[k].rc != 0) {
				fprintf(stderr, "swinglab fuse: %s: out of memory\n", path);
				goto done;
			}
			if (fwrite(fj[k].buf, 1, fj[k].len, out) != fj[k].len) {
				fprintf(stderr, "swinglab fuse: %s: %s\n", out_path ? out_path : "stdout",
					strerror(errno));
				goto done;
			}
			free(fj[k].buf);
			fj[k].buf = NULL;
		}
		nf = 0;
	}
	if (fflush(out) != 0 || ferror(out)) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", out_path ? out_path : "stdout", strerror(errno));
		goto done;
	}
	if (missing > 0 || saturated > 0)
		fprintf(stderr, "swinglab fuse: %s: %ld sample%s with missing acc/gyro not fed; "
			"%ld with a saturated gyroscope axis bridged\n", path, missing,
			missing == 1 ? "" : "s", saturated);
	if (timing) {
		double t_end = now_s();
		fprintf(stderr, "swinglab fuse: %zu samples: read %.3f s, fuse %.3f s (%.0f ns/sample), "
			"joints %.3f s, format+write %.3f s, total %.3f s\n", n, t_read - t_start,
			t_fuse - t_read, n ? (t_fuse - t_read) / (double)n * 1e9 : 0.0, t_joint - t_fuse,
			t_end - t_joint, t_end - t_start);
	}
	ret = 0;
done:
	for (int k = 0; k < nf; k++)
		free(fj[k].buf);
	if (out && out != stdout && fclose(out) != 0 && ret == 0) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", out_path, strerror(errno));
		ret = 1;
	}
	free(q);
	free(valid);
	free(idx);
	free(ang);
	free(shift);
	recording_free(rec);
	return ret;
}
