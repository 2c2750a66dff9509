/* SPDX-License-Identifier: MIT */
/* swinglab core: joint angles of a whole recording, fused causally with
 * the heading marks the joints need (see analysis.h, "joint rows"). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/workpool.h"
#include "core/swing/analysis.h"

#define DEG (M_PI / 180.0)

int swl_analysis_joint_find(const swl_session *ses, swl_joint_column *jc)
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
			if (pi < 0 || di < 0 || n >= SWL_ANALYSIS_MAX_JOINTS)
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

/* ---- causal fusion with the heading marks ---------------------------------- */

typedef struct node_job {
	const swl_joint_rows *rows;
	const swl_node_info *info;
	const size_t *idx;         /* rows of this node, in order */
	size_t n;
	int use_mag;
	double rate, calib_end;    /* t_s where the calibration window ends */
	swl_fusion_stats stats;
	int rc;
} node_job;

static void fuse_marked_node(void *ctx, int i)
{
	node_job *j = &((node_job *)ctx)[i];
	swl_fusion_params p;
	swl_fusion_params_default(&p);
	p.use_mag = j->use_mag;
	swl_fusion_params_node(&p, j->info);
	swl_fusion *f = NULL;
	j->rc = swl_fusion_new(&p, j->rate, j->info->gyro_range_dps, &f);
	if (j->rc != 0)
		return;
	const swl_sample *all = j->rows->samples;
	const swl_joint_rows *w = j->rows;
	int started = 0, marked = 0;
	swl_fusion_mark mk;
	for (size_t k = 0; k < j->n; k++) {
		size_t r = j->idx[k];
		if (swl_fusion_update(f, &all[r]))
			started = 1;
		w->q[r] = swl_fusion_get_quat(f);
		w->valid[r] = (unsigned char)started;
		if (!marked || all[r].t <= j->calib_end) {
			swl_fusion_mark_get(f, &mk);
			marked = 1;
			w->shift[r] = 0.0f;
		} else {
			w->shift[r] = (float)swl_fusion_mark_heading(f, &mk);
		}
	}
	j->stats = *swl_fusion_get_stats(f);
	swl_fusion_free(f);
}

int swl_analysis_joint_fuse(const swl_session *ses, swl_joint_rows *w, double rate, int use_mag, double calib_s,
			    int threads, swl_fusion_stats *stats, int *bad_node)
{
	size_t n = w->n;
	size_t *idx = malloc((n ? n : 1) * sizeof *idx);
	if (!idx)
		return SWL_ERR_MEM;
	/* Rows per node (a counting sort by session index), one job per node
	 * with rows, the jobs on the worker pool. */
	size_t count[SWL_MAX_NODES + 1] = {0}, start[SWL_MAX_NODES + 1], fill[SWL_MAX_NODES + 1];
	for (size_t r = 0; r < n; r++)
		count[w->slot[w->samples[r].node]]++;
	size_t acc = 0;
	for (int i = 0; i <= SWL_MAX_NODES; i++) {
		start[i] = fill[i] = acc;
		acc += count[i];
	}
	for (size_t r = 0; r < n; r++)
		idx[fill[w->slot[w->samples[r].node]]++] = r;
	node_job jobs[SWL_MAX_NODES];
	int nj = 0, node_of[SWL_MAX_NODES];
	for (int i = 0; i < ses->n_nodes; i++)
		if (count[i] > 0) {
			node_of[nj] = i;
			jobs[nj++] = (node_job){.rows = w, .info = &ses->nodes[i], .idx = idx + start[i], .n = count[i],
						.use_mag = use_mag && ses->nodes[i].has_mag, .rate = rate,
						.calib_end = (n ? w->samples[0].t : 0.0) + calib_s};
		}
	swl_workpool_run(threads, nj, fuse_marked_node, jobs);
	free(idx);
	for (int i = 0; i < ses->n_nodes; i++)
		memset(&stats[i], 0, sizeof stats[i]);
	for (int k = 0; k < nj; k++) {
		if (jobs[k].rc != 0) {
			*bad_node = node_of[k];
			return jobs[k].rc;
		}
		stats[node_of[k]] = jobs[k].stats;
	}
	return 0;
}

/* ---- the angles ------------------------------------------------------------- */

/* Calibration: the mean orientation of each node over the address window
 * (the first calib_s seconds; a node without a fused sample there takes
 * its first one), signs aligned so that q and -q add up. */
static void joints_calibrate(const swl_joint_rows *w, double calib_s, double facing_deg, swl_joint_column *jc,
			     int n_joint)
{
	double t0 = w->n ? w->samples[0].t : 0.0;
	swl_quat sum[SWL_MAX_NODES];
	int have[SWL_MAX_NODES] = {0};
	for (int k = 0; k < SWL_MAX_NODES; k++)
		sum[k] = (swl_quat){0, 0, 0, 0};
	for (size_t r = 0; r < w->n; r++) {
		int si = w->slot[w->samples[r].node];
		if (si >= SWL_MAX_NODES || !w->valid[r])
			continue;
		if (w->samples[r].t - t0 > calib_s && have[si])
			continue;
		swl_quat x = w->q[r];
		if (have[si] && x.w * sum[si].w + x.x * sum[si].x + x.y * sum[si].y + x.z * sum[si].z < 0)
			x = (swl_quat){-x.w, -x.x, -x.y, -x.z};
		sum[si].w += x.w;
		sum[si].x += x.x;
		sum[si].y += x.y;
		sum[si].z += x.z;
		have[si] = 1;
	}
	for (int k = 0; k < n_joint; k++)
		swl_joint_calibrate(&jc[k].j, swl_quat_normalize(sum[jc[k].prox]), swl_quat_normalize(sum[jc[k].dist]),
				    facing_deg * DEG);
}

void swl_analysis_joint_angles(const swl_joint_rows *w, double calib_s, double facing_deg, swl_joint_column *jc,
			       int n_joint, float *ang)
{
	joints_calibrate(w, calib_s, facing_deg, jc, n_joint);
	swl_quat cur[SWL_MAX_NODES];
	float cur_sh[SWL_MAX_NODES] = {0};
	int cur_ok[SWL_MAX_NODES] = {0};
	for (size_t r = 0; r < w->n; r++) {
		int si = w->slot[w->samples[r].node];
		if (si < SWL_MAX_NODES && w->valid[r]) {
			cur[si] = w->q[r];
			cur_ok[si] = 1;
			if (w->shift)
				cur_sh[si] = w->shift[r];
		}
		for (int k = 0; k < n_joint; k++) {
			float *out = &ang[(r * (size_t)n_joint + (size_t)k) * 3];
			if (!cur_ok[jc[k].prox] || !cur_ok[jc[k].dist]) {
				out[0] = out[1] = out[2] = NAN;
				continue;
			}
			double a[3];
			/* the address headings, as the offset learnt since says */
			if (w->shift)
				swl_joint_shift_address(&jc[k].j, cur_sh[jc[k].prox], cur_sh[jc[k].dist]);
			swl_joint_angles(&jc[k].j, cur[jc[k].prox], cur[jc[k].dist], a);
			for (int i = 0; i < 3; i++)
				out[i] = (float)(a[i] / DEG);
		}
	}
}
