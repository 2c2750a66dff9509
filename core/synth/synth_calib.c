/* SPDX-License-Identifier: MIT */
/* swinglab core: the synthesizer's calibration motion (swl_synth_params.calib_s)
 * and the offsets core/calib fits to it. */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/rng.h"
#include "core/sensor/calib.h"
#include "core/synth/synth_internal.h"


/* The calibration motion of swl_synth_params.calib_s: each node, in the
 * hand, first turns through figure eights for calib_s seconds (about an
 * axis that wanders over the sphere, 2 rad/s), then is laid on each of
 * its six faces in turn (1 s to turn there, 1.5 s held), as accelerometer
 * calibrations ask: in the earth's field only, about its own origin. Its
 * readings have the node's sensor errors (offsets, scale and
 * misalignment, noise, counts; the magnetometer has no scale error in
 * this model); the noise comes from a generator of its own, so the
 * session's samples are those of a run without calibration. The offsets
 * core/calib fits to them go into the header. */
#define CAL_FACE_S 2.5
#define CAL_TURN_S 1.0

/* Orientation of the six faces (sensor +z, -z, +x, -x, +y, -y up), each
 * turned about the vertical by a different heading. */
static swl_quat calib_face(int k)
{
	static const double ax[6][4] = {
		{1, 0, 0, 0}, {1, 0, 0, 180}, {0, 1, 0, -90}, {0, 1, 0, 90}, {1, 0, 0, 90}, {1, 0, 0, -90}};
	swl_quat up = ax[k][3] == 0 ? SWL_QUAT_IDENTITY : qaxis(ax[k][0], ax[k][1], ax[k][2], ax[k][3] * DEG);
	return swl_quat_mul(qaxis(0, 0, 1, 50.0 * k * DEG), up);
}

int synth_calibration_motion(swl_synth *s)
{
	const swl_synth_params *p = &s->p;
	size_t n8 = (size_t)(p->calib_s * p->rate_hz), nf = (size_t)(6 * CAL_FACE_S * p->rate_hz), n = n8 + nf;
	double (*m)[3] = malloc(n * sizeof *m), (*a)[3] = malloc(n * sizeof *a), (*g)[3] = malloc(n * sizeof *g),
	       (*work)[3] = malloc(n * sizeof *work);
	int rc = m && a && g && work ? 0 : SWL_ERR_MEM;
	double dt = 1.0 / p->rate_hz;
	for (int i = 0; i < p->n_nodes && rc == 0; i++) {
		node_state *ns = &s->node[i];
		swl_rng r;
		swl_rng_seed(&r, p->seed * 2000003u + (uint64_t)(i + 1) * 104729u);
		swl_quat q = SWL_QUAT_IDENTITY, from = q;
		for (size_t k = 0; k < n; k++) {
			swl_vec3 w;
			if (k < n8) {
				/* Figure eights: incommensurate periods, a phase per node. */
				double t = (double)k * dt, a1 = 0.9 * t + 1.3 * i, a2 = 0.37 * t + 0.7 * i;
				w = swl_vec3_scale(swl_vec3_make(cos(a1) * sin(a2 + 0.4), sin(a1) * sin(a2 + 0.4), cos(a2 + 0.4)), 2.0);
				q = swl_quat_normalize(swl_quat_mul(q, swl_quat_from_rotvec(swl_vec3_scale(w, dt))));
			} else {
				/* Six faces: a minimum-jerk-like turn, then the hold. */
				double t = (double)(k - n8) * dt;
				int face = (int)(t / CAL_FACE_S);
				double ph = t - face * CAL_FACE_S;
				if (face > 5)
					face = 5;
				if (k == n8 || (ph < dt * 0.5 && face > 0))
					from = q;
				double tau = fmin(1.0, ph / CAL_TURN_S), sm = tau - sin(2.0 * M_PI * tau) / (2.0 * M_PI);
				swl_quat to = calib_face(face);
				if (from.w * to.w + from.x * to.x + from.y * to.y + from.z * to.z < 0)
					to = (swl_quat){-to.w, -to.x, -to.y, -to.z};
				swl_quat qn = swl_quat_slerp(from, to, sm);
				swl_vec3 rv = swl_quat_to_rotvec(swl_quat_mul(swl_quat_conj(q), qn));
				w = swl_vec3_scale(rv, 1.0 / dt);
				q = qn;
			}
			swl_sample x;
			memset(&x, 0, sizeof x);
			synth_sensor_read(s, ns, &r, w, swl_quat_rotate(swl_quat_conj(q), swl_vec3_make(0, 0, SWL_GRAVITY)),
				    swl_quat_rotate(swl_quat_conj(q), s->field), &x);
			memcpy(m[k], x.mag, sizeof m[k]);
			memcpy(a[k], x.acc, sizeof a[k]);
			memcpy(g[k], x.gyro, sizeof g[k]);
		}
		swl_node_info *info = &s->session.nodes[i];
		swl_calib cal;
		if (p->has_mag) {
			rc = swl_calib_fit((const double(*)[3])m, n, &cal);
			if (rc < 0) {
				swl_log(SWL_LOG_ERROR, "synth: the calibration motion of node %d does not determine its magnetometer offset (coverage %.2f)", i + 1, cal.coverage);
				break;
			}
			info->has_mag_offset = 1;
			memcpy(info->mag_offset, cal.offset, sizeof cal.offset);
			info->mag_field_ut = cal.radius;
		}
		rc = swl_calib_fit_acc((const double(*)[3])a, (const double(*)[3])g, n, work, &cal);
		if (rc < 0) {
			swl_log(SWL_LOG_ERROR, "synth: the calibration motion of node %d does not determine its accelerometer offset (%zu held samples, coverage %.2f, g %.3f)", i + 1, cal.n, cal.coverage, cal.radius);
			break;
		}
		info->has_acc_offset = 1;
		memcpy(info->acc_offset, cal.offset, sizeof cal.offset);
	}
	free(m);
	free(a);
	free(g);
	free(work);
	return rc;
}

