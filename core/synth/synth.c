/* SPDX-License-Identifier: MIT */
/* swinglab core: the swing and gait synthesizer (see core/synth/synth.h).
 *
 * The golfer is built right-handed in a canonical frame (facing +Y, target
 * -X) and mirrored in x = 0 for a left-handed golfer. Every joint
 * coordinate ("dof") is a C2 piecewise quintic through knots (t, x, x',
 * x''); angles are stored in degrees, lengths in metres. Orientations are
 * closed-form functions of the dofs; rates and accelerations come from
 * central differences of those closed forms with tiny steps.
 *
 * This file assembles a synthesizer (checks, nodes, the timeline of the
 * golf or walking model, the truth tables) and owns its life cycle; the
 * parts it calls are listed in core/synth/synth_internal.h. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/grow.h"
#include "core/base/rng.h"
#include "core/synth/synth_internal.h"

/* ---- the truth tables -------------------------------------------------------- */

int synth_add_event(swl_synth *s, const char *name, double t)
{
	if (swl_grow((void **)&s->ev, &s->cap_ev, (size_t)s->n_ev + 1, sizeof *s->ev, 32) < 0)
		return SWL_ERR_MEM;
	s->ev[s->n_ev].t = t;
	snprintf(s->ev[s->n_ev].name, sizeof s->ev[s->n_ev].name, "%s", name);
	s->n_ev++;
	return 0;
}

int synth_add_metric(swl_synth *s, const char *name, double v)
{
	if (swl_grow((void **)&s->met, &s->cap_met, (size_t)s->n_met + 1, sizeof *s->met, 64) < 0)
		return SWL_ERR_MEM;
	snprintf(s->met[s->n_met].name, sizeof s->met[s->n_met].name, "%s", name);
	s->met[s->n_met].value = v;
	s->n_met++;
	return 0;
}
int swl_synth_new(const swl_synth_params *p, swl_synth **out)
{
	*out = NULL;
	int rc = synth_check_params(p);
	if (rc < 0)
		return rc;
	swl_synth *s = calloc(1, sizeof *s);
	if (!s)
		return SWL_ERR_MEM;
	s->p = *p;
	s->walk = p->preset == SWL_SYNTH_WALK;
	s->mirror = p->handedness == SWL_LEFT_HANDED ? -1.0 : 1.0;
	swl_rng_seed(&s->rng, p->seed);
	s->aa_steps = (int)ceil(p->oversample_hz / p->rate_hz - 1e-9);
	if (s->aa_steps < 1)
		s->aa_steps = 1;
	swl_antialias_design(&s->aa, p->rate_hz, s->aa_steps);
	s->pelvis_tilt = 0.45 * p->spine_tilt_deg;

	swl_session_init(&s->session);
	s->session.rate_hz = p->rate_hz;
	s->session.handedness = p->handedness;
	if (!s->walk) {
		snprintf(s->session.club, sizeof s->session.club, "%s", p->club);
		s->session.club_length_m = p->club_length_m;
	}
	for (int i = 0; i < p->n_nodes; i++) {
		for (int j = 0; j < i; j++)
			if (p->placement[j] == p->placement[i]) {
				swl_log(SWL_LOG_ERROR, "synth: placement '%s' given twice", swl_placement_name(p->placement[i]));
				swl_synth_free(s);
				return SWL_ERR_ARG;
			}
		if ((rc = synth_node_place(s, i, p->placement[i])) < 0) {
			swl_synth_free(s);
			return rc;
		}
		synth_sensor_init(s, i);
		swl_node_info info;
		swl_node_info_default(&info, (uint8_t)(i + 1));
		info.placement = p->placement[i];
		/* Without clipping the node reads rates beyond the part's
		 * range; the header then declares a range that holds them (the
		 * range is what readers detect saturation by). */
		double widen = (p->errors & SWL_SYNTH_ERR_SAT) ? 1.0 : SWL_SYNTH_NOSAT_RANGE;
		info.acc_range_g = p->acc_range_g * widen;
		info.gyro_range_dps = p->gyro_range_dps * widen;
		info.has_mag = p->has_mag;
		swl_session_set_node(&s->session, &info);
	}

	/* Earth field: ENU, magnetic north east of Y by the declination. */
	double I = p->mag_incl_deg * DEG, Dc = p->mag_decl_deg * DEG;
	s->field = swl_vec3_make(p->mag_field_ut * cos(I) * sin(Dc), p->mag_field_ut * cos(I) * cos(Dc),
				 -p->mag_field_ut * sin(I));

	if (s->walk) {
		rc = synth_walk_setup(s);
	} else {
		/* Swing plane through the shoulder and the ball: from the reach. */
		double reach = ARM_LEN + p->club_length_m;
		/* Shoulder height at address (thorax tilted, pelvis tilted). */
		swl_quat qp = qaxis(1, 0, 0, -s->pelvis_tilt * DEG);
		swl_quat qt = qaxis(1, 0, 0, -p->spine_tilt_deg * DEG);
		swl_vec3 L = swl_vec3_add(swl_vec3_make(0, 0, PELVIS_HEIGHT), swl_quat_rotate(qp, swl_vec3_make(0, 0, LUMBAR_UP)));
		swl_vec3 S = swl_vec3_add(L, swl_quat_rotate(qt, swl_vec3_make(-SHOULDER_X, 0, SHOULDER_UP)));
		double plane = p->plane_deg > 0 ? p->plane_deg * DEG : asin(fmin(0.99, (S.z - 0.02) / reach));
		s->plane = plane;
		s->plane_u = swl_vec3_make(0, cos(plane), -sin(plane));
		s->plane_n = swl_vec3_make(0, -sin(plane), -cos(plane));
		s->arm0 = swl_quat_from_two_vectors(swl_vec3_make(0, 0, -1), s->plane_u);
		s->ball = swl_vec3_add(S, swl_vec3_scale(s->plane_u, reach));
		rc = synth_golf_timeline(s);
		if (rc >= 0) {
			/* Steel on the ground between the feet and the ball, on the
			 * hands' path: strong at address and impact, weak at the top. */
			swl_vec3 b = s->ball;
			s->dipole_pos = swl_vec3_make(b.x * s->mirror, 0.55, 0.0);
			s->dipole_m = swl_vec3_scale(swl_vec3_normalize(swl_vec3_make(0.6, 0.5, -1)), p->mag_dipole_am2);
			if ((rc = synth_add_metric(s, "session.plane_deg", plane / DEG)) >= 0)
				rc = synth_add_metric(s, "session.club_length_m", p->club_length_m);
		}
	}
	if (rc < 0) {
		swl_synth_free(s);
		return rc;
	}
	if (p->calib_s > 0 && (rc = synth_calibration_motion(s)) < 0) {
		swl_synth_free(s);
		return rc;
	}
	s->n_instants = (long)floor(s->duration * p->rate_hz + 1e-9) + 1;
	*out = s;
	return 0;
}
void swl_synth_free(swl_synth *s)
{
	if (!s)
		return;
	for (int d = 0; d < D_COUNT; d++)
		free(s->d[d].k);
	free(s->ev);
	free(s->met);
	free(s->impacts);
	free(s);
}

const swl_session *swl_synth_session(const swl_synth *s) { return &s->session; }
double swl_synth_duration(const swl_synth *s) { return s->duration; }
long swl_synth_sample_count(const swl_synth *s) { return s->n_instants; }

int swl_synth_events(const swl_synth *s, const swl_synth_event **ev)
{
	*ev = s->ev;
	return s->n_ev;
}

int swl_synth_metrics(const swl_synth *s, const swl_synth_metric **m)
{
	*m = s->met;
	return s->n_met;
}

