/* SPDX-License-Identifier: MIT */
/* swinglab fuse, the whole-file path (see cmd_fuse.h): --smooth,
 * --joints, pipes and files without a rate. The whole recording is
 * loaded; swl_analysis (fuse-only) fuses every node, in parallel threads,
 * or for a causal --joints its joint rows (swl_analysis_joint_fuse: each
 * filter keeps the heading marks the joints need); then the joint columns
 * (swl_analysis_joint_angles); then the rows are formatted in parallel
 * chunks and written in order. */
#include <config.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/workpool.h"
#include "core/base/error.h"
#include "core/swing/analysis.h"
#include "io/hostclock.h"
#include "tui/commands/cmd_fuse.h"

typedef struct whole {
	const cmd_fuse_opts *o;
	recording *rec;
	swl_joint_rows rows;
	long missing, saturated;
	double t_start, t_read, t_fuse, t_joint;
	swl_joint_column jc[SWL_ANALYSIS_MAX_JOINTS];
	int n_joint;
	float *ang;                /* n_joint * 3 per row, or NULL */
	FILE *out;
} whole;

/* ---- fusion through the analysis ---------------------------------------- */

/* Every node through swl_analysis_run in its fuse-only mode, the tracks'
 * orientations put back in input order: nan (valid 0) before a node's
 * first sample with acc and gyro. */
static int fuse_by_analysis(whole *w)
{
	const recording *rec = w->rec;
	const swl_session *ses = &rec->session;
	swl_analysis_opts ao;
	swl_analysis_opts_default(&ao);
	ao.use_mag = !w->o->no_mag;
	ao.smooth = w->o->smooth;
	ao.threads = w->o->threads;
	ao.fuse_only = 1;
	swl_analysis *a;
	int rc = swl_analysis_run(ses, rec->samples, rec->n_samples, &ao, &a);
	if (rc < 0) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", w->o->path, swl_strerror(rc));
		return rc;
	}
	size_t cur[SWL_MAX_NODES] = {0};
	int started[SWL_MAX_NODES] = {0};
	for (size_t r = 0; r < rec->n_samples; r++) {
		int si = w->rows.slot[rec->samples[r].node];
		w->rows.valid[r] = 0;
		if (si >= SWL_MAX_NODES)
			continue;
		const swl_node_track *nt = &a->nodes[si];
		size_t i = cur[si]++;
		started[si] |= !(nt->flags[i] & (SWL_FLAG_ACC_MISSING | SWL_FLAG_GYRO_MISSING));
		w->rows.q[r] = nt->q[i];
		w->rows.valid[r] = (unsigned char)started[si];
	}
	for (int k = 0; k < ses->n_nodes; k++)
		if (a->nodes[k].n > 0) {
			w->saturated += a->nodes[k].fusion.gyro_saturated;
			cmd_fuse_warn_field(w->o->path, &ses->nodes[k], &a->nodes[k].fusion);
		}
	w->missing = a->missing_samples;
	swl_analysis_free(a);
	return 0;
}

/* ---- the causal filters with heading marks (--joints) --------------------- */

static int fuse_marked(whole *w, double rate)
{
	const swl_session *ses = &w->rec->session;
	swl_fusion_stats stats[SWL_MAX_NODES];
	int bad = 0;
	int rc = swl_analysis_joint_fuse(ses, &w->rows, rate, !w->o->no_mag, w->o->calib_s, w->o->threads, stats, &bad);
	if (rc == SWL_ERR_MEM) {
		fprintf(stderr, "swinglab fuse: %s: out of memory\n", w->o->path);
		return rc;
	}
	if (rc != 0) {
		fprintf(stderr, "swinglab fuse: %s: node %d: %s\n", w->o->path, ses->nodes[bad].id, swl_strerror(rc));
		return rc;
	}
	for (int k = 0; k < ses->n_nodes; k++) {
		if (stats[k].fed == 0 && stats[k].missing == 0) /* no row of this node */
			continue;
		w->missing += stats[k].missing;
		w->saturated += stats[k].gyro_saturated;
		cmd_fuse_warn_field(w->o->path, &ses->nodes[k], &stats[k]);
	}
	return 0;
}

/* ---- the steps ------------------------------------------------------------ */

/* The orientation of every row. */
static int whole_fuse(whole *w)
{
	const recording *rec = w->rec;
	const swl_session *ses = &rec->session;
	size_t n = rec->n_samples;
	int marks = w->o->joints && !w->o->smooth;
	w->rows.samples = rec->samples;
	w->rows.n = n;
	w->rows.q = malloc((n ? n : 1) * sizeof *w->rows.q);
	w->rows.valid = calloc(n ? n : 1, 1);
	w->rows.shift = marks ? malloc((n ? n : 1) * sizeof *w->rows.shift) : NULL;
	if (!w->rows.q || !w->rows.valid || (marks && !w->rows.shift)) {
		fprintf(stderr, "swinglab fuse: %s: out of memory\n", w->o->path);
		return SWL_ERR_MEM;
	}
	memset(w->rows.slot, SWL_MAX_NODES, sizeof w->rows.slot);
	for (int i = 0; i < ses->n_nodes; i++)
		w->rows.slot[ses->nodes[i].id] = (unsigned char)i;
	/* The rate analyze uses too (core/swing/analysis.h): the header's,
	 * else one estimate from the first node's time stamps. */
	double rate = swl_analysis_rate(ses, rec->samples, n);
	if (!(rate > 0)) {
		fprintf(stderr, "swinglab fuse: %s: no rate_hz header and too few samples to estimate the rate\n",
			w->o->path);
		return SWL_ERR_ARG;
	}
	if (n == 0)
		return 0; /* a header alone: no row to fuse */
	return marks ? fuse_marked(w, rate) : fuse_by_analysis(w);
}

/* The joint columns of --joints (none is no error: said on stderr). */
static int whole_joints(whole *w)
{
	const swl_session *ses = &w->rec->session;
	w->n_joint = w->o->joints ? swl_analysis_joint_find(ses, w->jc) : 0;
	if (w->o->joints && w->n_joint == 0)
		fprintf(stderr, "swinglab fuse: %s: no joint has both of its nodes; no joint columns\n", w->o->path);
	if (w->n_joint == 0)
		return 0;
	for (int k = 0; k < ses->n_nodes; k++)
		if (!ses->nodes[k].has_mag) {
			fprintf(stderr, "swinglab fuse: %s: node %d has no magnetometer: its heading "
				"is relative and its joint angles are mixed up\n", w->o->path, ses->nodes[k].id);
			break;
		}
	size_t n = w->rec->n_samples;
	w->ang = malloc((n ? n : 1) * (size_t)w->n_joint * 3 * sizeof *w->ang);
	if (!w->ang) {
		fprintf(stderr, "swinglab fuse: %s: out of memory\n", w->o->path);
		return SWL_ERR_MEM;
	}
	swl_analysis_joint_angles(&w->rows, w->o->calib_s, w->o->facing_deg, w->jc, w->n_joint, w->ang);
	return 0;
}

/* ---- output ------------------------------------------------------------------ */

typedef struct fmt_job {
	const whole *w;
	size_t from, to;           /* rows */
	char *buf;
	size_t len;
	int rc;
} fmt_job;

static void format_rows(void *ctx, int i)
{
	fmt_job *f = &((fmt_job *)ctx)[i];
	const whole *w = f->w;
	int n_ang = w->n_joint * 3;
	size_t per_row = CMD_FUSE_ROW_MAX + 1 + (size_t)n_ang * CMD_FUSE_ANG_MAX;
	f->buf = malloc((f->to - f->from) * per_row + 1);
	if (!f->buf) {
		f->rc = SWL_ERR_MEM;
		return;
	}
	char *p = f->buf;
	for (size_t r = f->from; r < f->to; r++) {
		p = cmd_fuse_put_row(p, &w->rec->samples[r], w->rows.valid[r] ? &w->rows.q[r] : NULL);
		for (int a = 0; a < n_ang; a++) {
			*p++ = ',';
			p = cmd_fuse_put_fixed(p, w->ang[r * (size_t)n_ang + (size_t)a], 3);
		}
		*p++ = '\n';
	}
	f->len = (size_t)(p - f->buf);
	f->rc = 0;
}

/* Formatted chunks of `threads` at a time, written in order. */
static int write_chunks(whole *w)
{
	const size_t chunk = 1u << 20, n = w->rec->n_samples;
	fmt_job fj[SWL_WORKPOOL_MAX_THREADS];
	int rc = 0;
	for (size_t r0 = 0; r0 < n && rc == 0;) {
		int nf = 0;
		for (; nf < w->o->threads && r0 < n; nf++) {
			fj[nf] = (fmt_job){.w = w, .from = r0, .to = r0 + chunk < n ? r0 + chunk : n};
			r0 = fj[nf].to;
		}
		swl_workpool_run(w->o->threads, nf, format_rows, fj);
		for (int k = 0; k < nf; k++) {
			if (rc == 0 && fj[k].rc != 0) {
				fprintf(stderr, "swinglab fuse: %s: out of memory\n", w->o->path);
				rc = SWL_ERR_MEM;
			} else if (rc == 0 && fwrite(fj[k].buf, 1, fj[k].len, w->out) != fj[k].len) {
				fprintf(stderr, "swinglab fuse: %s: %s\n", w->o->out_path ? w->o->out_path : "stdout",
					strerror(errno));
				rc = SWL_ERR_IO;
			}
			free(fj[k].buf);
		}
	}
	return rc;
}

/* Header, then the rows. */
static int whole_write(whole *w)
{
	const char *out_path = w->o->out_path;
	w->out = out_path ? fopen(out_path, "w") : stdout;
	if (!w->out) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", out_path, strerror(errno));
		return SWL_ERR_IO;
	}
	fputs("t_s,node,qw,qx,qy,qz", w->out);
	for (int k = 0; k < w->n_joint; k++)
		for (int i = 0; i < 3; i++)
			fprintf(w->out, ",%s_%s_deg", w->jc[k].name, swl_joint_angle_name(w->jc[k].j.kind, i));
	fputc('\n', w->out);
	int rc = write_chunks(w);
	if (rc == 0 && (fflush(w->out) != 0 || ferror(w->out))) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", out_path ? out_path : "stdout", strerror(errno));
		rc = SWL_ERR_IO;
	}
	return rc;
}

static void whole_timing(const whole *w)
{
	double t_end = hostclock_mono();
	size_t n = w->rec->n_samples;
	fprintf(stderr, "swinglab fuse: %zu samples: read %.3f s, fuse %.3f s (%.0f ns/sample), "
		"joints %.3f s, format+write %.3f s, total %.3f s\n", n, w->t_read - w->t_start,
		w->t_fuse - w->t_read, n ? (w->t_fuse - w->t_read) / (double)n * 1e9 : 0.0, w->t_joint - w->t_fuse,
		t_end - w->t_joint, t_end - w->t_start);
}

int cmd_fuse_whole_run(const cmd_fuse_opts *o)
{
	whole w = {.o = o, .t_start = hostclock_mono()};
	char err[RECORDING_MSG_LEN];
	if (recording_load_threads(o->path, o->threads, &w.rec, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab fuse: %s\n", err);
		return 1;
	}
	cmd_fuse_say_bad_lines(w.rec);
	w.t_read = hostclock_mono();
	int ret = 1;
	if (whole_fuse(&w) == 0) {
		w.t_fuse = hostclock_mono();
		if (whole_joints(&w) == 0) {
			w.t_joint = hostclock_mono();
			if (whole_write(&w) == 0) {
				cmd_fuse_say_missing(o->path, w.missing, w.saturated);
				if (o->timing)
					whole_timing(&w);
				ret = 0;
			}
		}
	}
	if (w.out && w.out != stdout && fclose(w.out) != 0 && ret == 0) {
		fprintf(stderr, "swinglab fuse: %s: %s\n", o->out_path, strerror(errno));
		ret = 1;
	}
	free(w.rows.q);
	free(w.rows.valid);
	free(w.rows.shift);
	free(w.ang);
	recording_free(w.rec);
	return ret;
}
