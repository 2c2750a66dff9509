/* SPDX-License-Identifier: MIT */
/* swinglab core: the fusion stage of the analysis (see analysis_fuse.h). */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/workpool.h"
#include "core/swing/analysis_fuse.h"

struct fuse_job {
	swl_analysis *a;
	const swl_analysis_opts *opts;
	double rate;
	int rc[SWL_MAX_NODES];  /* per node: 0 or its error */
};

void swl_analysis_fuse_range(swl_node_track *nt, swl_fusion *f, int use_mag, size_t from, size_t to,
			      const swl_sample *src)
{
	for (size_t i = from; i < to; i++) {
		unsigned sat = 0;
		for (int k = 0; k < 3; k++) {
			if (nt->flags[i] & SWL_FLAG_GYRO_SAT(k))
				sat |= 1u << k;
			if (nt->flags[i] & SWL_FLAG_ACC_SAT(k))
				sat |= SWL_FUSION_SAT_ACC(k); /* hold the inclination through clipping */
		}
		if (nt->flags[i] & (SWL_FLAG_ACC_MISSING | SWL_FLAG_GYRO_MISSING)) {
			/* The filter's orientation, untouched since the last
			 * sample fed (identity before the first): also right at
			 * the start of a block of a fuse-only track. */
			nt->q[i] = swl_fusion_get_quat(f);
			continue;
		}
		int mag = use_mag && !(nt->flags[i] & SWL_FLAG_MAG_MISSING);
		const double acc[3] = {nt->acc[i].x, nt->acc[i].y, nt->acc[i].z};
		const double gyr[3] = {nt->gyro[i].x, nt->gyro[i].y, nt->gyro[i].z};
		double mg[3];
		if (mag && src)
			memcpy(mg, src[i - from].mag, sizeof mg);
		else if (mag)
			memcpy(mg, &nt->mag[i], sizeof mg);
		/* A reading that is not a number is no field (swl_fusion_update's rule). */
		if (mag && !(isfinite(mg[0]) && isfinite(mg[1]) && isfinite(mg[2])))
			mag = 0;
		swl_fusion_update_raw(f, acc, gyr, mag ? mg : NULL, sat);
		nt->q[i] = swl_fusion_get_quat(f);
	}
}

static int fuse_node(swl_node_track *nt, double session_rate, const swl_analysis_opts *o)
{
	double rate = swl_analysis_node_rate(&nt->info, session_rate);
	swl_fusion_params p;
	swl_fusion_params_default(&p);
	p.use_mag = o->use_mag && nt->info.has_mag;
	swl_fusion_params_node(&p, &nt->info);
	if (o->smooth) {
		swl_sample *s = malloc(nt->n * sizeof *s);
		if (!s)
			return SWL_ERR_MEM;
		for (size_t i = 0; i < nt->n; i++) {
			s[i].t = nt->t[i];
			s[i].acc[0] = nt->acc[i].x; s[i].acc[1] = nt->acc[i].y; s[i].acc[2] = nt->acc[i].z;
			s[i].gyro[0] = nt->gyro[i].x; s[i].gyro[1] = nt->gyro[i].y; s[i].gyro[2] = nt->gyro[i].z;
			s[i].mag[0] = nt->mag[i].x; s[i].mag[1] = nt->mag[i].y; s[i].mag[2] = nt->mag[i].z;
			s[i].flags = nt->flags[i];
			s[i].node = nt->info.id;
		}
		int rc = swl_fusion_smooth(&p, rate, nt->info.gyro_range_dps, s, nt->n, nt->q, &nt->fusion);
		free(s);
		return rc;
	}
	swl_fusion *f;
	int rc = swl_fusion_new(&p, rate, nt->info.gyro_range_dps, &f);
	if (rc < 0)
		return rc;
	swl_analysis_fuse_range(nt, f, p.use_mag, 0, nt->n, NULL);
	nt->fusion = *swl_fusion_get_stats(f);
	swl_fusion_free(f);
	return 0;
}

static void fuse_one(void *ctx, int k)
{
	struct fuse_job *job = ctx;
	job->rc[k] = fuse_node(&job->a->nodes[k], job->rate, job->opts);
}

int swl_analysis_fuse_all(swl_analysis *a, double rate, const swl_analysis_opts *o)
{
	struct fuse_job job = {.a = a, .opts = o, .rate = rate};
	swl_workpool_run(o->threads, a->n_nodes, fuse_one, &job);
	for (int k = 0; k < a->n_nodes; k++)
		if (job.rc[k] < 0)
			return job.rc[k];
	return 0;
}
