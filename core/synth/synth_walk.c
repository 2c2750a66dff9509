/* SPDX-License-Identifier: MIT */
/* swinglab core: the walking model of the synthesizer: sagittal joint angles over
 * the gait cycle, the walker's pose, and the walk's truth metrics. */
#include <config.h>

#include <math.h>

#include "core/base/error.h"
#include "core/synth/synth_internal.h"

/* ---- walking: sagittal joint angles over the gait cycle -------------------- */

static double vonmises(double p, double c, double k)
{
	return exp(k * (cos(2 * M_PI * (p - c)) - 1.0));
}

/* Hip flexion, knee flexion (deg) and foot pitch (deg, toe up +) at cycle
 * fraction p (0 = initial contact of this leg), amplitude scale amp.
 * Shapes after the normative sagittal curves (Perry): hip +23 at
 * contact, -12 near 50 %, +28 in terminal swing; knee 18 in loading
 * response, 60 in initial swing. The foot lands heel first (toe up 15),
 * is flat from 10 % to 40 % (mid stance: no foot rotation), rises onto the
 * toe to push off (-45 at 60 %) and swings back to toe-up. */
static void gait_angles(double p, double amp, double *hip, double *knee, double *foot)
{
	*hip = 9 + amp * (21 * cos(2 * M_PI * (p - 0.9)) + 4 * cos(4 * M_PI * (p - 0.2)));
	*knee = 4 + amp * (14 * vonmises(p, 0.14, 14) + 56 * vonmises(p, 0.72, 5));
	*foot = amp * (15 * vonmises(p, 0.97, 45) - 45 * vonmises(p, 0.6, 25));
}

/* Smooth ramp 0..1 (quintic smoothstep) and its integral. */
static double ramp(double s) { return s <= 0 ? 0 : s >= 1 ? 1 : s * s * s * (10 - 15 * s + 6 * s * s); }
static double ramp_int(double s)
{
	if (s <= 0)
		return 0;
	if (s >= 1)
		return s - 0.5;
	return s * s * s * s * (2.5 - 3 * s + s * s);
}

/* Walking progress: integral of the speed profile (0 -> 1 -> 0), in
 * units of "seconds at full speed", and the current fraction. */
static double walk_progress(const swl_synth *s, double t, double *frac)
{
	double r = s->ramp_s, E = s->walk_end_s - s->walk_t0;
	t -= s->walk_t0;
	double up = r * ramp_int(t / r);
	double down = r * ramp_int((t - (E - r)) / r);
	if (frac)
		*frac = ramp(t / r) - ramp((t - (E - r)) / r);
	return up - down;
}

void synth_walk_pose(const swl_synth *s, int seg, double t, swl_quat *q, swl_vec3 *o)
{
	double frac;
	double prog = walk_progress(s, t, &frac);
	double amp = s->amp * frac;
	double y = prog * s->p.walk_speed_mps;
	double cyc = prog / s->cycle_s;
	swl_vec3 P = {0, y, 0.92 + 0.015 * frac * cos(4 * M_PI * cyc)};
	if (seg == SEG_PELVIS || seg == SEG_THORAX) {
		double yaw = 4 * DEG * frac * sin(2 * M_PI * cyc);
		*q = swl_quat_from_yaw(seg == SEG_PELVIS ? yaw : -0.6 * yaw);
		*o = seg == SEG_PELVIS ? P : swl_vec3_add(P, swl_vec3_make(0, 0, LUMBAR_UP));
		return;
	}
	int trail = seg == SEG_THIGH_T || seg == SEG_SHANK_T || seg == SEG_FOOT_T;
	double ph = cyc + (trail ? 0.0 : 0.5);
	ph -= floor(ph);
	double hip, knee, foot;
	gait_angles(ph, amp, &hip, &knee, &foot);
	/* With frac = 0 the walker stands: angles return to neutral. */
	hip = (hip - 9) + 9 * frac;
	knee = (knee - 4) + 4 * frac;
	double side = trail ? HIP_X : -HIP_X;
	swl_vec3 H = swl_vec3_add(P, swl_vec3_make(side * 0.9, 0, -HIP_DOWN));
	swl_quat qt = qaxis(1, 0, 0, hip * DEG);
	swl_quat qs = qaxis(1, 0, 0, (hip - knee) * DEG);
	swl_quat qf = qaxis(1, 0, 0, foot * DEG);
	swl_vec3 K = swl_vec3_add(H, swl_quat_rotate(qt, swl_vec3_make(0, 0, -THIGH_LEN)));
	swl_vec3 A = swl_vec3_add(K, swl_quat_rotate(qs, swl_vec3_make(0, 0, -SHANK_LEN)));
	switch (seg) {
	case SEG_THIGH_T: case SEG_THIGH_L: *q = qt; *o = H; break;
	case SEG_SHANK_T: case SEG_SHANK_L: *q = qs; *o = K; break;
	default: *q = qf; *o = A; break;
	}
}

int synth_walk_setup(swl_synth *s)
{
	const swl_synth_params *p = &s->p;
	double v = p->walk_speed_mps;
	/* Stride length grows with speed (0.98 m at 0.6 m/s, 1.37 m at 1.3). */
	s->stride_m = 0.65 + 0.55 * v;
	s->cycle_s = s->stride_m / v;
	s->amp = 0.8 + 0.3 * (v - 0.6) / 0.7;
	s->ramp_s = s->cycle_s;
	s->walk_t0 = 1.0; /* standing still before and after */
	s->walk_end_s = p->duration_s - 1.0;
	if (s->walk_end_s - s->walk_t0 < 3 * s->ramp_s) {
		swl_log(SWL_LOG_ERROR, "synth: walking needs a duration of at least %.1f s at %.2f m/s",
			3 * s->ramp_s + 2.0, v);
		return SWL_ERR_ARG;
	}
	s->duration = p->duration_s;
	int rc;
	/* Truth metrics: speed, cadence, the steady part and its contacts. */
	double steady0 = s->walk_t0 + s->ramp_s, steady1 = s->walk_end_s - s->ramp_s;
	/* Progress at steady0 (for the first contact after it). */
	double prog0 = walk_progress(s, steady0, NULL);
	double c0 = ceil(prog0 / s->cycle_s);
	double first = steady0 + (c0 * s->cycle_s - prog0);
	struct { const char *n; double v; } m[] = {
		{"walk.speed_mps", v},
		{"walk.stride_m", s->stride_m},
		{"walk.cycle_s", s->cycle_s},
		{"walk.cadence_spm", 120.0 / s->cycle_s},
		{"walk.steady_start_s", steady0},
		{"walk.steady_end_s", steady1},
		{"walk.first_contact_s", first},
		{"walk.phase_start_pct.initial_contact", 0},
		{"walk.phase_start_pct.loading_response", 2},
		{"walk.phase_start_pct.mid_stance", 12},
		{"walk.phase_start_pct.terminal_stance", 31},
		{"walk.phase_start_pct.pre_swing", 50},
		{"walk.phase_start_pct.initial_swing", 62},
		{"walk.phase_start_pct.mid_swing", 75},
		{"walk.phase_start_pct.terminal_swing", 87},
	};
	for (size_t i = 0; i < sizeof m / sizeof m[0]; i++)
		if ((rc = synth_add_metric(s, m[i].n, m[i].v)) < 0)
			return rc;
	return 0;
}
