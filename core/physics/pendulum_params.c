/* SPDX-License-Identifier: MIT */
/* swinglab core: the double pendulum's parameters and configuration
 * (defaults and checks), its mass matrix and shoulder torque, and the
 * closed form of the constant-acceleration downswing (see pendulum.h).
 * No solver here: the runs are in core/physics/pendulum.c. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/base/error.h"
#include "core/physics/pendulum.h"

/* ---- parameters ---------------------------------------------------------- */

/* Table 3.1 of the thesis as data; the struct's other fields are zero. */
static const swl_pend_params pend_default = {
	.m1 = 7.312, .l1 = 0.615, .r1 = 0.326, .j1 = 1.150, .j1_about_com = 0, /* the arm */
	.m2 = 0.394, .l2 = 1.105, .r2 = 0.753, .j2 = 0.077,                    /* the club */
	.g = 9.81, .plane_deg = 60.0, .gravity = 1,
};

void swl_pend_params_default(swl_pend_params *p)
{
	*p = pend_default;
}

/* The downswing's defaults as data (the model's parameters are
 * pend_default); the struct's other fields are zero. */
static const swl_pend_config pend_config_default = {
	.q1 = 100.0, .shoulder = SWL_PEND_SHOULDER_CONSTANT, .shoulder_slope = 300.0,
	.cock_deg = 90.0, .top_deg = 135.0,
	.wrist = SWL_PEND_WRIST_NATURAL, .hold_limit = -30.0, .wrist_torque = 30.0,
	.release_deg = NAN, .onset_deg = NAN, .offset_deg = NAN, /* none: the angle options */
	.criterion = SWL_PEND_IMPACT_VERTICAL, .t_max = 3.0,
};

void swl_pend_config_default(swl_pend_config *c)
{
	*c = pend_config_default;
	c->p = pend_default;
}


int swl_pend_config_check(const swl_pend_config *c, char *msg, size_t n)
{
	const swl_pend_params *p = &c->p;
	const struct {
		const char *name;
		double v;
		int positive; /* 1: > 0; 0: >= 0 */
	} f[] = {
		{"m1", p->m1, 1}, {"m2", p->m2, 1}, {"l1", p->l1, 1}, {"l2", p->l2, 1},
		{"r1", p->r1, 0}, {"r2", p->r2, 1}, {"j1", p->j1, 0}, {"j2", p->j2, 0},
		{"g", p->g, 0}, {"t_max", c->t_max, 1},
	};
	if (msg && n)
		msg[0] = '\0';
	for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
		if (!isfinite(f[i].v))
			return swl_err_arg(msg, n, "%s must be a finite number", f[i].name);
		if (f[i].positive ? !(f[i].v > 0) : !(f[i].v >= 0))
			return swl_err_arg(msg, n, "%s must be %s (got %g)", f[i].name,
				   f[i].positive ? "positive" : "non-negative", f[i].v);
	}
	if (!isfinite(p->plane_deg) || p->plane_deg < 0 || p->plane_deg > 90)
		return swl_err_arg(msg, n, "the swing plane must be in [0, 90] deg (got %g)", p->plane_deg);
	if (!isfinite(c->cock_deg) || !(c->cock_deg > 0 && c->cock_deg < 180))
		return swl_err_arg(msg, n, "the cock angle must be in (0, 180) deg (got %g)", c->cock_deg);
	if (!isfinite(c->top_deg) || c->top_deg < -360 || c->top_deg > 360)
		return swl_err_arg(msg, n, "the top angle must be in [-360, 360] deg (got %g)", c->top_deg);
	if (!isfinite(c->q1) || !isfinite(c->shoulder_slope) || !isfinite(c->wrist_torque) ||
	    !isfinite(c->hold_limit))
		return swl_err_arg(msg, n, "torques must be finite numbers");
	if (!(c->hold_limit < 0))
		return swl_err_arg(msg, n, "the hold limit must be negative (got %g N m)", c->hold_limit);
	if (c->shoulder < SWL_PEND_SHOULDER_CONSTANT || c->shoulder > SWL_PEND_SHOULDER_TABLE)
		return swl_err_arg(msg, n, "unknown shoulder torque pattern %d", c->shoulder);
	if (c->wrist < SWL_PEND_WRIST_NATURAL || c->wrist > SWL_PEND_WRIST_DELAYED_ACTIVE)
		return swl_err_arg(msg, n, "unknown wrist action %d", c->wrist);
	if (c->criterion != SWL_PEND_IMPACT_VERTICAL && c->criterion != SWL_PEND_IMPACT_MAX_SPEED)
		return swl_err_arg(msg, n, "unknown impact criterion %d", c->criterion);
	if (c->shoulder == SWL_PEND_SHOULDER_TABLE) {
		if (c->table_n < 1 || c->table_n > SWL_PEND_TABLE_MAX)
			return swl_err_arg(msg, n, "the shoulder torque table needs 1 to %d points (got %d)",
				   SWL_PEND_TABLE_MAX, c->table_n);
		for (int i = 0; i < c->table_n; i++) {
			if (!isfinite(c->table_t[i]) || !isfinite(c->table_q[i]))
				return swl_err_arg(msg, n, "shoulder torque table point %d is not finite", i + 1);
			if (i > 0 && !(c->table_t[i] > c->table_t[i - 1]))
				return swl_err_arg(msg, n, "shoulder torque table: times must increase (point %d)", i + 1);
		}
	}
	double angles[3] = {c->release_deg, c->onset_deg, c->offset_deg};
	for (int i = 0; i < 3; i++)
		if (isinf(angles[i]))
			return swl_err_arg(msg, n, "release/onset/offset angles must be finite or unset");
	if (!isnan(c->onset_deg) && !isnan(c->offset_deg) && !(c->offset_deg > c->onset_deg))
		return swl_err_arg(msg, n, "the offset angle (%g) must be beyond the onset angle (%g)",
			   c->offset_deg, c->onset_deg);
	if (c->top_deg - c->cock_deg >= 270.0)
		return swl_err_arg(msg, n, "the shaft is already past vertical at the top (top %g - cock %g >= 270)",
			   c->top_deg, c->cock_deg);
	return 0;
}

double swl_pend_j1_shoulder(const swl_pend_params *p)
{
	return p->j1_about_com ? p->j1 + p->m1 * p->r1 * p->r1 : p->j1;
}

static void mass_matrix(const swl_pend_params *p, double j1s, double c2, double m[4])
{
	double a = p->m2 * p->l1 * p->r2 * c2;
	double m22 = p->j2 + p->m2 * p->r2 * p->r2;
	m[0] = j1s + m22 + p->m2 * p->l1 * p->l1 + 2 * a;
	m[1] = m[2] = m22 + a;
	m[3] = m22;
}

void swl_pend_mass_matrix(const swl_pend_params *p, double th2, double m[4])
{
	mass_matrix(p, swl_pend_j1_shoulder(p), cos(th2), m);
}

double swl_pend_shoulder_torque(const swl_pend_config *c, double t)
{
	switch (c->shoulder) {
	case SWL_PEND_SHOULDER_INCREASING:
		return c->q1 + c->shoulder_slope * t;
	case SWL_PEND_SHOULDER_DECREASING:
		return c->q1 - c->shoulder_slope * t;
	case SWL_PEND_SHOULDER_TABLE: {
		int n = c->table_n;
		if (t <= c->table_t[0])
			return c->table_q[0];
		if (t >= c->table_t[n - 1])
			return c->table_q[n - 1];
		int lo = 0, hi = n - 1; /* table_t[lo] < t < table_t[hi] */
		while (hi - lo > 1) {
			int mid = (lo + hi) / 2;
			if (c->table_t[mid] <= t)
				lo = mid;
			else
				hi = mid;
		}
		double u = (t - c->table_t[lo]) / (c->table_t[hi] - c->table_t[lo]);
		return c->table_q[lo] + u * (c->table_q[hi] - c->table_q[lo]);
	}
	default:
		return c->q1;
	}
}

/* ---- closed form ------------------------------------------------------------ */

int swl_pend_closed_form(const swl_pend_params *p, double alpha, double q0, swl_pend_closed *out)
{
	if (!(p->m2 > 0 && p->r2 > 0 && p->l1 > 0) || !(alpha > 0 && alpha < M_PI) || !(q0 > 0))
		return SWL_ERR_ARG;
	double j1s = swl_pend_j1_shoulder(p), m[4];
	out->r2e = p->r2 + p->j2 / (p->m2 * p->r2);
	out->phi_r = (out->r2e / p->l1 + cos(alpha)) / sin(alpha);
	mass_matrix(p, j1s, cos(-alpha), m);
	out->j0 = m[0];
	mass_matrix(p, j1s, 1.0, m);
	out->jr = m[0];
	out->accel = q0 / out->j0;
	out->t_w = sqrt(out->phi_r / out->accel);
	out->w1_w = sqrt(out->phi_r * out->accel);
	out->delta = out->phi_r / 2;
	out->energy = q0 * out->delta;
	out->w1_r = sqrt(2 * out->energy / out->jr);
	out->v_hr = (p->l1 + p->l2) * out->w1_r;
	return out->phi_r > 0 ? 0 : SWL_ERR_ARG;
}
