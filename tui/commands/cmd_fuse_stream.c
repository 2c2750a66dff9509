/* SPDX-License-Identifier: MIT */
/* swinglab fuse, the streamed path (see cmd_fuse.h): the default causal
 * fuse of a regular file with a rate_hz header runs through
 * recording_scan's block pipeline, parse, per-node fusion (swl_analysis
 * in its fuse-only mode wires the filters), formatting and writing
 * overlapping on the worker threads, in constant memory. */
#include <config.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/swing/analysis.h"
#include "io/hostclock.h"
#include "tui/commands/cmd_fuse.h"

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
	size_t need = rp->n * (CMD_FUSE_ROW_MAX + 1) + 1;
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
		p = cmd_fuse_put_row(p, &rp->node_s[sl][k], sl < SWL_MAX_NODES && sp->valid[sl][k] ? &sp->q[sl][k] : NULL);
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

/* After the scan: the analysis' end, the warnings and the summary on
 * stderr, the output flushed. Returns the exit status. */
static int stream_finish(fuse_stream *fs, const recording *rec, const cmd_fuse_opts *o, double t0)
{
	int rc = swl_analysis_end(fs->a, &rec->session, (long)rec->n_samples);
	if (rc < 0) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", o->path, swl_strerror(rc));
		return 1;
	}
	long missing = fs->a->missing_samples, saturated = 0;
	for (int k = 0; k < fs->a->n_nodes; k++)
		if (fs->a->nodes[k].off + fs->a->nodes[k].n > 0) {
			saturated += fs->a->nodes[k].fusion.gyro_saturated;
			cmd_fuse_warn_field(o->path, &rec->session.nodes[k], &fs->a->nodes[k].fusion);
		}
	cmd_fuse_say_bad_lines(rec);
	if (fflush(fs->out) != 0 || ferror(fs->out)) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", o->out_path ? o->out_path : "stdout", strerror(errno));
		return 1;
	}
	cmd_fuse_say_missing(o->path, missing, saturated);
	if (o->timing)
		fprintf(stderr, "swinglab fuse: %zu samples: read, fuse, format and write pipelined in %.3f s\n",
			rec->n_samples, hostclock_mono() - t0);
	return 0;
}

static void stream_free(fuse_stream *fs)
{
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
}

int cmd_fuse_stream_run(const cmd_fuse_opts *o)
{
	double t0 = hostclock_mono();
	fuse_stream *fs = calloc(1, sizeof *fs);
	if (!fs) {
		fprintf(stderr, "swinglab fuse: %s: out of memory\n", o->path);
		return 1;
	}
	fs->path = o->path;
	fs->out_path = o->out_path;
	fs->no_mag = o->no_mag;
	recording_scan_ops ops = {.ctx = fs, .begin = stream_begin, .parsed = stream_parsed, .node = stream_node,
				  .part = stream_part_fmt, .done = stream_done};
	char err[RECORDING_MSG_LEN];
	recording *rec = NULL;
	int rc = recording_scan(o->path, o->threads, &ops, &rec, err, sizeof err);
	int ret = 1;
	if (rc == 1)
		ret = -1;
	else if (rc < 0)
		fprintf(stderr, "swinglab fuse: %s\n", err[0] ? err : fs->msg);
	else
		ret = stream_finish(fs, rec, o, t0);
	if (fs->out && fs->out != stdout && fclose(fs->out) != 0 && ret == 0) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", o->out_path, strerror(errno));
		ret = 1;
	}
	stream_free(fs);
	recording_free(rec);
	return ret;
}
