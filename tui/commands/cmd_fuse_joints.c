/* SPDX-License-Identifier: MIT */
/* swinglab fuse --joints: the joint-angle columns (see cmd_fuse.h). */
#include <config.h>

#include <math.h>
#include <stdio.h>

#include "tui/commands/cmd_fuse.h"

#define DEG (M_PI / 180.0)

int cmd_fuse_joints_find(const swl_session *ses, cmd_fuse_joint *jc)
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
			if (pi < 0 || di < 0 || n >= CMD_FUSE_MAX_JOINTS)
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

/* Calibration: the mean orientation of each node over the address window
 * (the first calib_s seconds; a node without a fused sample there takes
 * its first one), signs aligned so that q and -q add up. */
static void joints_calibrate(const cmd_fuse_rows *w, const cmd_fuse_opts *o, cmd_fuse_joint *jc, int n_joint)
{
	const recording *rec = w->rec;
	double t0 = rec->n_samples ? rec->samples[0].t : 0.0;
	swl_quat sum[SWL_MAX_NODES];
	int have[SWL_MAX_NODES] = {0};
	for (int k = 0; k < SWL_MAX_NODES; k++)
		sum[k] = (swl_quat){0, 0, 0, 0};
	for (size_t r = 0; r < rec->n_samples; r++) {
		int si = w->slot[rec->samples[r].node];
		if (si >= SWL_MAX_NODES || !w->valid[r])
			continue;
		if (rec->samples[r].t - t0 > o->calib_s && have[si])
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
				    o->facing_deg * DEG);
}

void cmd_fuse_joints_angles(const cmd_fuse_rows *w, const cmd_fuse_opts *o, cmd_fuse_joint *jc, int n_joint,
			    float *ang)
{
	joints_calibrate(w, o, jc, n_joint);
	const recording *rec = w->rec;
	swl_quat cur[SWL_MAX_NODES];
	float cur_sh[SWL_MAX_NODES] = {0};
	int cur_ok[SWL_MAX_NODES] = {0};
	for (size_t r = 0; r < rec->n_samples; r++) {
		int si = w->slot[rec->samples[r].node];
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
