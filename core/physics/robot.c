/* SPDX-License-Identifier: MIT */
/* swinglab core: the two-link swing robot of chapter 5 (see robot.h). */
#include <config.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "core/base/error.h"
#include "core/physics/ode.h"
#include "core/base/rng.h"
#include "core/physics/robot.h"
#include "core/physics/robot_internal.h"

#define DEG (M_PI / 180.0)

/* State vector: th1, th2, dth1, dth2, and the quadrature of tau1^2 (for
 * the RMS torque against the continuous limit). */
#define NSTATE 5
/* Roots: impact (theta rising through 0), top (theta' rising through 0),
 * saturation (tau1_cmd -+ tau1_max), wrist stop (th2 - stop). */
enum { R_IMPACT, R_TOP, R_SAT_HI, R_SAT_LO, R_STOP_LO, R_STOP_HI, R_SING, NROOT };

/* Beyond these the swing has run away (a golf swing stays below 100 rad/s). */
#define SPEED_LIMIT 1e3
#define WRIST_LIMIT (175.0 * DEG)

/*
 * Defaults. Table 5.1 of the thesis is unreadable (it prints an arm
 * 6.65 m long with its centre at 9.06 m), so the link properties are
 * chosen, not read:
 *  - link 1, an aluminium arm 0.4 m long (text and Figure 5.3) with the
 *    wrist hinge block: 1.5 kg (the one legible mass of Table 5.1), centre
 *    0.18 m from the shoulder, 0.02 kg m^2 about its centre (a uniform bar:
 *    m L^2 / 12);
 *  - link 2, a club-like link 0.5 m long: 0.57 kg (Table 5.1's "5.72"
 *    read as 0.572 kg), centre 0.40 m from the wrist (head-heavy like a
 *    club), 0.005 kg m^2 about its centre;
 *  - the gearhead's 88 g cm^2 reflected through 51:1: 0.0229 kg m^2 on the
 *    shoulder (the motor rotor's inertia is not legible in Table 5.2 and is
 *    left out; --motor-inertia sets the total).
 * The wrist stops at -150 deg (cocking) and +150 deg (the club folding
 * the other way) are chosen as well: the thesis gives no numbers.
 */
static const swl_robot_params robot_default = {
	.l1 = 0.4, .m1 = 1.5, .r1 = 0.18, .i1 = 0.02,      /* link 1, the arm */
	.l2 = 0.5, .m2 = 0.57, .r2 = 0.40, .i2 = 0.005,    /* link 2, the club */
	.motor_inertia = 88e-7 * 51.0 * 51.0, .gear_ratio = 51.0, .tau1_cont = 120.0, .tau1_max = 180.0,
	.plane_deg = 90.0, .g = 9.81,
	.wrist_stop_deg = -150.0, .wrist_stop_hi_deg = 150.0, .stop_k = 2000.0, .stop_c = 5.0,
	/* the energy controller, then the braking controller's gains */
	.omega = 4.6862, .ke = 0.04275, .kh = 0.44152,
	.kp1 = 11.8511, .kd1 = 3.148, .kp2 = 1.146, .kd2 = 4.8353,
	.finish1_deg = 215.0, .finish2_deg = 125.0,
	.theta1_0_deg = 0.0, .theta2_0_deg = 0.0, .wrist_speed0 = -0.01, .duration = 2.5, .passive_wrist = 0,
	.rtol = 1e-10, .atol = 1e-12, .sample_dt = 1e-3,
	.energy_target = SWL_ROBOT_THESIS_ENERGY,
};

void swl_robot_params_default(swl_robot_params *p)
{
	*p = robot_default;
}

double swl_robot_energy_for_speed(const swl_robot_params *p, double v)
{
	double l = p->l1 + p->l2;
	return v * v / (2.0 * l * l);
}

double swl_robot_speed_for_energy(const swl_robot_params *p, double e)
{
	return (p->l1 + p->l2) * sqrt(2.0 * (e > 0 ? e : 0.0));
}


static double passive_a1(const swl_robot_params *p, double th2)
{
	double c2 = cos(th2), l1 = p->l1, l2 = p->l2;
	double b2 = p->i2 + p->m2 * p->r2 * p->r2, k = p->m2 * l1 * p->r2;
	double dd = l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2;
	double b = l2 * (l2 + l1 * c2) / dd;
	return b2 - b * (b2 + k * c2); /* a1 det = M22 - b M12 */
}

/* The smallest |theta2| in [0, 175] deg where a1 changes sign, or -1. */
static double passive_singular_angle(const swl_robot_params *p)
{
	double prev = passive_a1(p, 0.0);
	for (int d = 1; d <= 175; d++) {
		double cur = passive_a1(p, d * DEG);
		if ((cur > 0) != (prev > 0)) {
			double lo = (d - 1) * DEG, hi = d * DEG;
			for (int i = 0; i < 50; i++) {
				double mid = 0.5 * (lo + hi);
				if ((passive_a1(p, mid) > 0) == (prev > 0))
					lo = mid;
				else
					hi = mid;
			}
			return 0.5 * (lo + hi) / DEG;
		}
		prev = cur;
	}
	return -1.0;
}

int swl_robot_check(const swl_robot_params *p, char *msg, size_t msglen)
{
	if (msg && msglen)
		msg[0] = '\0';
	const double pos[] = {p->l1, p->l2, p->m1, p->m2, p->tau1_cont, p->tau1_max, p->omega,
			      p->duration, p->rtol, p->atol};
	const char *names[] = {"l1", "l2", "m1", "m2", "tau1_cont", "tau1_max", "omega",
			       "duration", "rtol", "atol"};
	for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
		if (!(pos[i] > 0) || !isfinite(pos[i]))
			return swl_err_arg(msg, msglen, "%s must be a positive number", names[i]);
	const double nonneg[] = {p->r1, p->r2, p->i1, p->i2, p->motor_inertia, p->g, p->ke, p->kh,
				 p->kp1, p->kd1, p->kp2, p->kd2, p->energy_target, p->stop_k,
				 p->stop_c, p->sample_dt};
	const char *nn_names[] = {"r1", "r2", "i1", "i2", "motor_inertia", "g", "ke", "kh", "kp1",
				  "kd1", "kp2", "kd2", "energy_target", "stop_k", "stop_c",
				  "sample_dt"};
	for (size_t i = 0; i < sizeof nonneg / sizeof nonneg[0]; i++)
		if (!(nonneg[i] >= 0) || !isfinite(nonneg[i]))
			return swl_err_arg(msg, msglen, "%s must be a non-negative number", nn_names[i]);
	if (p->r1 > p->l1 || p->r2 > p->l2)
		return swl_err_arg(msg, msglen, "a centre of mass lies beyond its link (r1 <= l1, r2 <= l2)");
	if (p->i2 + p->m2 * p->r2 * p->r2 <= 0)
		return swl_err_arg(msg, msglen, "link 2 has no inertia about the wrist");
	if (!(p->plane_deg >= 0 && p->plane_deg <= 90))
		return swl_err_arg(msg, msglen, "plane_deg must be within 0..90");
	if (p->tau1_max < p->tau1_cont)
		return swl_err_arg(msg, msglen, "tau1_max (intermittent) must be >= tau1_cont (continuous)");
	if (!(p->wrist_stop_deg < 0 && p->wrist_stop_deg > -175))
		return swl_err_arg(msg, msglen, "wrist_stop_deg must be within -175..0");
	if (!(p->wrist_stop_hi_deg > 0 && p->wrist_stop_hi_deg < 175))
		return swl_err_arg(msg, msglen, "wrist_stop_hi_deg must be within 0..175");
	if (p->theta2_0_deg <= p->wrist_stop_deg || p->theta2_0_deg >= p->wrist_stop_hi_deg ||
	    !isfinite(p->theta1_0_deg))
		return swl_err_arg(msg, msglen, "the start posture must have the wrist inside its stop");
	if (!isfinite(p->wrist_speed0) || !isfinite(p->finish1_deg) || !isfinite(p->finish2_deg))
		return swl_err_arg(msg, msglen, "start speed and finish angles must be finite");
	if (p->passive_wrist) {
		/* Eq 5.12 is one equation a1 tau1 + a2 tau2 = (...) for two
		 * torques; eq 5.13 fixes tau1 by the energy law, and eq 5.14
		 * solves for tau2. With tau2 = 0 the target dynamics can be kept
		 * only by solving 5.12 for tau1 = (...)/a1 alone, which discards
		 * the energy law 5.13 and divides by a1. a1 det = M22 - b M12
		 * vanishes at theta2 = 0 exactly when the club head is the
		 * club's centre of percussion about the wrist (I2 + m2 r2^2 =
		 * m2 r2 L2); for a head-heavy club it is negative there and
		 * positive at large cock angles, so every swing that cocks and
		 * releases crosses a1 = 0, where the torque is unbounded. */
		double at = passive_singular_angle(p);
		if (msg && msglen) {
			if (at >= 0)
				snprintf(msg, msglen,
					 "a passive wrist (tau2 = 0) cannot run the energy controller: "
					 "eq 5.14 steers theta with tau2; by the shoulder alone "
					 "tau1 = (...)/a1 is unbounded where a1 = 0, at |theta2| = %.1f deg "
					 "for these links (a swing cocking past it crosses it)", at);
			else
				snprintf(msg, msglen,
					 "a passive wrist (tau2 = 0) cannot run the energy controller: "
					 "eq 5.14 steers theta with tau2; by the shoulder alone the energy "
					 "law (eq 5.13) is lost and the wrist is left uncontrolled");
		}
		return SWL_ERR_UNSUPP;
	}
	return 0;
}

/* ---- model ---------------------------------------------------------------- */

typedef struct robot_ctx {
	const swl_robot_params *p;
	double gs;          /* in-plane gravity */
	double estar;
	double eta1f, eta2f;
	double stop_lo, stop_hi; /* rad */
	int phase;
	int in_stop;        /* -1 in the cocking stop, +1 in the other, 0 free */
	int fail;           /* set by rhs: 1 non-finite torque, 2 run-away speed */
} robot_ctx;

typedef struct robot_dyn {
	double m11, m12, m22, n1, n2;
} robot_dyn;

static void dyn_eval(const swl_robot_params *p, double gs, const double *y, robot_dyn *d)
{
	double th1 = y[0], th2 = y[1], w1 = y[2], w2 = y[3];
	double c2 = cos(th2), s2 = sin(th2);
	double a = p->i1 + p->m1 * p->r1 * p->r1 + p->motor_inertia;
	double b = p->i2 + p->m2 * p->r2 * p->r2;
	double k = p->m2 * p->l1 * p->r2;
	d->m11 = a + b + p->m2 * p->l1 * p->l1 + 2.0 * k * c2;
	d->m12 = b + k * c2;
	d->m22 = b;
	double h = k * s2;
	double s12 = sin(th1 + th2);
	d->n1 = -h * (2.0 * w1 * w2 + w2 * w2) +
		gs * ((p->m1 * p->r1 + p->m2 * p->l1) * sin(th1) + p->m2 * p->r2 * s12);
	d->n2 = h * w1 * w1 + gs * p->m2 * p->r2 * s12;
}

static double in_plane_gravity(const swl_robot_params *p)
{
	return p->g * sin(p->plane_deg * DEG);
}

int swl_robot_accel(const swl_robot_params *p, const double *y, const double *tau, double *qdd)
{
	robot_dyn d;
	dyn_eval(p, in_plane_gravity(p), y, &d);
	double det = d.m11 * d.m22 - d.m12 * d.m12;
	if (!(fabs(det) > 0))
		return SWL_ERR_DIVERGED;
	double f1 = tau[0] - d.n1, f2 = tau[1] - d.n2;
	qdd[0] = (d.m22 * f1 - d.m12 * f2) / det;
	qdd[1] = (d.m11 * f2 - d.m12 * f1) / det;
	return 0;
}

/* Output geometry: theta, b = d alpha / d th2, D. */
static void output_geom(const swl_robot_params *p, const double *y, double *theta, double *dtheta,
			double *bout, double *dout)
{
	double l1 = p->l1, l2 = p->l2, c2 = cos(y[1]), s2 = sin(y[1]);
	double dd = l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2;
	double b = l2 * (l2 + l1 * c2) / dd;
	*theta = y[0] + atan2(l2 * s2, l1 + l2 * c2);
	*dtheta = y[2] + b * y[3];
	if (bout)
		*bout = b;
	if (dout)
		*dout = dd;
}

void swl_robot_output(const swl_robot_params *p, const double *y, double *theta, double *dtheta, double *energy)
{
	double th, dth;
	output_geom(p, y, &th, &dth, NULL, NULL);
	if (theta)
		*theta = th;
	if (dtheta)
		*dtheta = dth;
	if (energy)
		*energy = 0.5 * dth * dth + 0.5 * p->omega * p->omega * th * th;
}

static double clamp(double v, double lim)
{
	return v > lim ? lim : v < -lim ? -lim : v;
}

static int energy_control(const swl_robot_params *p, double gs, double estar, const double *y,
			  double *tau1_cmd, double *tau)
{
	robot_dyn d;
	dyn_eval(p, gs, y, &d);
	double th, dth, b, dd;
	output_geom(p, y, &th, &dth, &b, &dd);
	double det = d.m11 * d.m22 - d.m12 * d.m12;
	double n11 = d.m22 / det, n12 = -d.m12 / det, n22 = d.m11 / det;
	double a1 = n11 + b * n12, a2 = n12 + b * n22;
	double l1 = p->l1, l2 = p->l2;
	double a3 = (l1 * l1 - l2 * l2) * l1 * l2 * sin(y[1]) * y[3] * y[3] / (dd * dd);
	double w2 = p->omega * p->omega;
	double e = 0.5 * dth * dth + 0.5 * w2 * th * th;
	double v = -w2 * th - p->ke * (e - estar) * dth; /* target theta'' */
	double cmd = p->kh * (e - estar) * (y[2] - y[3]); /* eq 5.13 */
	double t1 = clamp(cmd, p->tau1_max);
	*tau1_cmd = cmd;
	tau[0] = t1;
	if (!(fabs(a2) > 1e-300))
		return SWL_ERR_DIVERGED;
	tau[1] = (v + a1 * d.n1 + a2 * d.n2 + a3 - a1 * t1) / a2; /* eq 5.14 */
	return isfinite(tau[1]) ? 0 : SWL_ERR_DIVERGED;
}

int swl_robot_energy_control(const swl_robot_params *p, const double *y, double *tau1_cmd, double *tau)
{
	return energy_control(p, in_plane_gravity(p), p->energy_target, y, tau1_cmd, tau);
}

/* Braking (eqs 5.15-5.17): the absolute angles follow
 * eta'' = -Kd eta' - Kp (eta - eta_f); the torques that give exactly these
 * accelerations are M qdd_d + N (gravity and coupling compensated). */
static void brake_control(const robot_ctx *c, const double *y, double *tau1_cmd, double *tau)
{
	const swl_robot_params *p = c->p;
	robot_dyn d;
	dyn_eval(p, c->gs, y, &d);
	double eta1 = y[0], eta2 = y[0] + y[1], de1 = y[2], de2 = y[2] + y[3];
	double u1 = -p->kd1 * de1 - p->kp1 * (eta1 - c->eta1f);
	double u2 = -p->kd2 * de2 - p->kp2 * (eta2 - c->eta2f);
	double q1 = u1, q2 = u2 - u1;
	double cmd = d.m11 * q1 + d.m12 * q2 + d.n1;
	*tau1_cmd = cmd;
	tau[0] = clamp(cmd, p->tau1_max);
	tau[1] = d.m12 * q1 + d.m22 * q2 + d.n2;
}

static int control(const robot_ctx *c, const double *y, double *tau1_cmd, double *tau)
{
	if (c->phase == SWL_ROBOT_PHASE_ENERGY)
		return energy_control(c->p, c->gs, c->estar, y, tau1_cmd, tau);
	brake_control(c, y, tau1_cmd, tau);
	return 0;
}

static double stop_torque(const robot_ctx *c, const double *y)
{
	if (!c->in_stop)
		return 0.0;
	double s = c->in_stop < 0 ? c->stop_lo : c->stop_hi;
	return c->p->stop_k * (s - y[1]) - c->p->stop_c * y[3];
}

static int accel_full(const robot_ctx *c, const double *y, double *tau1_cmd, double *tau,
		      double *tstop, double *qdd)
{
	if (control(c, y, tau1_cmd, tau) < 0)
		return SWL_ERR_DIVERGED;
	*tstop = stop_torque(c, y);
	double tt[2] = {tau[0], tau[1] + *tstop};
	return swl_robot_accel(c->p, y, tt, qdd);
}

static int rhs(double t, const double *y, double *ydot, void *user)
{
	robot_ctx *c = user;
	double cmd, tau[2], ts, qdd[2];
	(void)t;
	if (fabs(y[2]) > SPEED_LIMIT || fabs(y[3]) > SPEED_LIMIT || fabs(y[1]) > WRIST_LIMIT) {
		c->fail = 2;
		return -1;
	}
	if (accel_full(c, y, &cmd, tau, &ts, qdd) < 0 || !isfinite(qdd[0]) || !isfinite(qdd[1])) {
		c->fail = 1;
		return -1;
	}
	ydot[0] = y[2];
	ydot[1] = y[3];
	ydot[2] = qdd[0];
	ydot[3] = qdd[1];
	ydot[4] = tau[0] * tau[0];
	return 0;
}

static int roots(double t, const double *y, double *g, void *user)
{
	robot_ctx *c = user;
	double th, dth, cmd, tau[2];
	(void)t;
	output_geom(c->p, y, &th, &dth, NULL, NULL);
	if (c->phase == SWL_ROBOT_PHASE_ENERGY) {
		g[R_IMPACT] = th;
		g[R_TOP] = dth;
	} else {
		g[R_IMPACT] = 1.0;
		g[R_TOP] = 1.0;
	}
	if (control(c, y, &cmd, tau) < 0)
		cmd = 0.0;
	g[R_SAT_HI] = cmd - c->p->tau1_max;
	g[R_SAT_LO] = cmd + c->p->tau1_max;
	g[R_STOP_LO] = y[1] - c->stop_lo;
	g[R_STOP_HI] = y[1] - c->stop_hi;
	g[R_SING] = 1.0;
	if (c->phase == SWL_ROBOT_PHASE_ENERGY) {
		/* a2 det = b M11 - M12: where it vanishes eq 5.14 divides by 0 */
		robot_dyn d;
		double b;
		dyn_eval(c->p, c->gs, y, &d);
		output_geom(c->p, y, &th, &dth, &b, NULL);
		g[R_SING] = b * d.m11 - d.m12;
	}
	return 0;
}

/* ---- the run ---------------------------------------------------------------- */

typedef struct run_state {
	robot_ctx c;
	swl_robot_result *res;
	swl_robot_sample_fn fn;
	void *user;
	int sat;            /* currently saturated */
	double sat_since;
} run_state;

static void observe(run_state *rs, double t, const double *y, int event)
{
	const swl_robot_params *p = rs->c.p;
	swl_robot_result *r = rs->res;
	swl_robot_sample s;
	double tau[2] = {0, 0}, qdd[2] = {0, 0}, ts = 0, cmd = 0;
	memset(&s, 0, sizeof s);
	s.t = t;
	s.phase = rs->c.phase;
	s.event = event;
	s.th1 = y[0];
	s.th2 = y[1];
	s.dth1 = y[2];
	s.dth2 = y[3];
	swl_robot_output(p, y, &s.theta, &s.dtheta, &s.energy);
	if (accel_full(&rs->c, y, &cmd, tau, &ts, qdd) < 0) {
		tau[0] = tau[1] = cmd = NAN;
		qdd[0] = qdd[1] = NAN;
	}
	s.tau1_cmd = cmd;
	s.tau1 = tau[0];
	s.tau2 = tau[1];
	s.tau_stop = ts;
	double eta2 = y[0] + y[1], de2 = y[2] + y[3];
	s.vx = p->l1 * y[2] * cos(y[0]) + p->l2 * de2 * cos(eta2);
	s.vy = p->l1 * y[2] * sin(y[0]) + p->l2 * de2 * sin(eta2);
	s.residual = NAN;
	if (rs->c.phase == SWL_ROBOT_PHASE_ENERGY) {
		/* theta'' = th1'' + b th2'' + (db/dth2) th2'^2 */
		double b, dd, th, dth;
		output_geom(p, y, &th, &dth, &b, &dd);
		double l1 = p->l1, l2 = p->l2;
		double dbd2 = l1 * l2 * sin(y[1]) * (l2 * l2 - l1 * l1) / (dd * dd);
		double thdd = qdd[0] + b * qdd[1] + dbd2 * y[3] * y[3];
		double w2 = p->omega * p->omega;
		s.residual = thdd + p->ke * (s.energy - rs->c.estar) * dth + w2 * th;
		if (fabs(s.residual) > r->max_residual)
			r->max_residual = fabs(s.residual);
	}
	int ph = rs->c.phase;
	if (fabs(cmd) > r->peak_tau1_cmd)
		r->peak_tau1_cmd = fabs(cmd);
	if (fabs(tau[0]) > r->peak_tau1)
		r->peak_tau1 = fabs(tau[0]);
	if (fabs(tau[1]) > r->peak_tau2)
		r->peak_tau2 = fabs(tau[1]);
	if (fabs(cmd) > r->phase_peak_tau1_cmd[ph])
		r->phase_peak_tau1_cmd[ph] = fabs(cmd);
	if (fabs(tau[0]) > r->phase_peak_tau1[ph])
		r->phase_peak_tau1[ph] = fabs(tau[0]);
	if (fabs(tau[1]) > r->phase_peak_tau2[ph])
		r->phase_peak_tau2[ph] = fabs(tau[1]);
	if (rs->fn)
		rs->fn(&s, rs->user);
}

static int solver_fail(run_state *rs, swl_ode *ode, double t)
{
	if (rs->c.fail == 2)
		snprintf(rs->res->error, sizeof rs->res->error,
			 "robot: the swing ran away near t = %.6f s (a joint speed above %g rad/s "
			 "or the wrist through its stop)", t, SPEED_LIMIT);
	else if (rs->c.fail)
		snprintf(rs->res->error, sizeof rs->res->error,
			 "robot: the controller diverged near t = %.6f s (non-finite torque)", t);
	else
		snprintf(rs->res->error, sizeof rs->res->error, "robot: at t = %.6f s: %s", t,
			 swl_ode_error(ode));
	return rs->c.fail ? SWL_ERR_DIVERGED : SWL_ERR_SOLVER;
}

/* The run's state and its result, before the start: the controller's
 * targets from p, every event not yet met (NAN). */
static void run_init(run_state *rs, const swl_robot_params *p, swl_robot_result *res, swl_robot_sample_fn fn,
		     void *user)
{
	memset(rs, 0, sizeof *rs);
	rs->c.p = p;
	rs->c.gs = in_plane_gravity(p);
	rs->c.estar = p->energy_target;
	rs->c.eta1f = p->finish1_deg * DEG;
	rs->c.eta2f = (p->finish1_deg + p->finish2_deg) * DEG;
	rs->c.stop_lo = p->wrist_stop_deg * DEG;
	rs->c.stop_hi = p->wrist_stop_hi_deg * DEG;
	rs->c.phase = SWL_ROBOT_PHASE_ENERGY;
	rs->res = res;
	rs->fn = fn;
	rs->user = user;
	res->energy_target = p->energy_target;
	res->impact_time = res->top_time = res->top_to_impact = NAN;
	res->energy_at_impact = res->theta_impact = NAN;
	res->th1_impact = res->th2_impact = res->dth1_impact = res->dth2_impact = NAN;
	res->head_speed = res->head_vx = res->head_vy = NAN;
	res->theta_top = res->th1_top = res->th2_top = NAN;
}

/* The impact at (t, y) into res: posture, energy, head velocity. */
static void record_impact(const swl_robot_params *p, swl_robot_result *res, double t, const double *y)
{
	double th, dth, e;
	swl_robot_output(p, y, &th, &dth, &e);
	res->impact_time = t;
	res->energy_at_impact = e;
	res->theta_impact = th;
	res->th1_impact = y[0];
	res->th2_impact = y[1];
	res->dth1_impact = y[2];
	res->dth2_impact = y[3];
	double eta2 = y[0] + y[1], de2 = y[2] + y[3];
	res->head_vx = p->l1 * y[2] * cos(y[0]) + p->l2 * de2 * cos(eta2);
	res->head_vy = p->l1 * y[2] * sin(y[0]) + p->l2 * de2 * sin(eta2);
	res->head_speed = hypot(res->head_vx, res->head_vy);
	res->top_to_impact = t - res->top_time;
}

/* The shoulder torque's saturation is now on or off at t: the time spent
 * saturated is summed as each spell ends. */
static void set_saturated(run_state *rs, double t, int now)
{
	if (!now == !rs->sat)
		return;
	if (rs->sat)
		rs->res->saturated_time += t - rs->sat_since;
	else
		rs->res->saturated = 1;
	rs->sat = now;
	rs->sat_since = t;
}

/* The roots rr found at (t, y): top, saturation, wrist stop, singularity
 * and impact, each recorded, the controller switched to braking at the
 * impact, the solver restarted where the right-hand side jumps. Returns
 * 0 to go on, 1 when the run ends here (SWL_ROBOT_RUN_TO_IMPACT) or < 0
 * (res->error set). */
static int on_roots(run_state *rs, swl_ode *ode, const int *rr, double t, double *y, int flags)
{
	const swl_robot_params *p = rs->c.p;
	swl_robot_result *res = rs->res;
	int ev = 0, reinit = 0;
	if (rr[R_TOP] > 0 && rs->c.phase == SWL_ROBOT_PHASE_ENERGY) {
		double th, dth;
		swl_robot_output(p, y, &th, &dth, NULL);
		if (th < 0) {
			ev |= SWL_ROBOT_EV_TOP;
			res->top_time = t;
			res->theta_top = th;
			res->th1_top = y[0];
			res->th2_top = y[1];
		}
	}
	if (rr[R_SAT_HI] || rr[R_SAT_LO]) {
		int now = (rr[R_SAT_HI] > 0 || rr[R_SAT_LO] < 0);
		set_saturated(rs, t, now);
		ev |= SWL_ROBOT_EV_SAT;
		reinit = 1;
	}
	if (rr[R_STOP_LO] || rr[R_STOP_HI]) {
		int now = rr[R_STOP_LO] < 0 ? -1 : rr[R_STOP_HI] > 0 ? +1 : 0;
		if (now && !rs->c.in_stop)
			res->stop_contacts++;
		rs->c.in_stop = now;
		ev |= SWL_ROBOT_EV_STOP;
		reinit = 1;
		if (now && (flags & SWL_ROBOT_RUN_ABORT_ON_STOP)) {
			snprintf(res->error, sizeof res->error,
				 "robot: the wrist hit its stop at t = %.6f s", t);
			return SWL_ERR_DIVERGED;
		}
	}
	if (rr[R_SING] && rs->c.phase == SWL_ROBOT_PHASE_ENERGY) {
		snprintf(res->error, sizeof res->error,
			 "robot: the energy controller became singular at t = %.6f s "
			 "(a2 = 0 in eq 5.14: the wrist torque it asks for is unbounded)", t);
		return SWL_ERR_DIVERGED;
	}
	if (rr[R_IMPACT] > 0 && rs->c.phase == SWL_ROBOT_PHASE_ENERGY) {
		ev |= SWL_ROBOT_EV_IMPACT;
		record_impact(p, res, t, y);
		observe(rs, t, y, ev);
		if (flags & SWL_ROBOT_RUN_TO_IMPACT)
			return 1;
		rs->c.phase = SWL_ROBOT_PHASE_BRAKE;
		double cmd, tau[2];
		brake_control(&rs->c, y, &cmd, tau);
		set_saturated(rs, t, fabs(cmd) > p->tau1_max);
		observe(rs, t, y, ev);
		reinit = 1;
	} else if (ev && !(flags & SWL_ROBOT_RUN_TO_IMPACT)) {
		observe(rs, t, y, ev);
	}
	if (reinit && swl_ode_reinit(ode, t, y) < 0)
		return solver_fail(rs, ode, t);
	return 0;
}

int swl_robot_run_flags(const swl_robot_params *p, swl_robot_sample_fn fn, void *user,
			swl_robot_result *res, int flags)
{
	int to_impact = flags & SWL_ROBOT_RUN_TO_IMPACT;
	memset(res, 0, sizeof *res);
	int rc = swl_robot_check(p, res->error, sizeof res->error);
	if (rc < 0)
		return rc;
	run_state rs;
	run_init(&rs, p, res, fn, user);

	double y[NSTATE] = {p->theta1_0_deg * DEG, p->theta2_0_deg * DEG, 0.0, p->wrist_speed0, 0.0};
	swl_ode_opts o;
	swl_ode_opts_default(&o);
	o.rtol = p->rtol;
	o.atol = p->atol;
	o.max_steps = to_impact ? 50000 : 200000;
	o.adams = o.fixed_point = p->adams ? 1 : 0;
	swl_ode *ode = swl_ode_new(NSTATE, NROOT, rhs, roots, &rs.c, &o, 0.0, y);
	if (!ode) {
		snprintf(res->error, sizeof res->error, "robot: cannot create the CVODE solver");
		return SWL_ERR_MEM;
	}
	static const int dir[NROOT] = {+1, +1, 0, 0, 0, 0, 0};
	if (swl_ode_set_root_direction(ode, dir) < 0 || swl_ode_set_stop_time(ode, p->duration) < 0) {
		rc = solver_fail(&rs, ode, 0.0);
		goto out;
	}
	/* The start: saturated or in the stop already? */
	{
		double cmd, tau[2];
		if (energy_control(p, rs.c.gs, rs.c.estar, y, &cmd, tau) < 0) {
			snprintf(res->error, sizeof res->error,
				 "robot: the energy controller is singular at the start posture");
			rc = SWL_ERR_DIVERGED;
			goto out;
		}
		rs.sat = fabs(cmd) > p->tau1_max;
	}
	double dt = to_impact ? 0.0 : (p->sample_dt > 0 ? p->sample_dt : 1e-3);
	int emit = !to_impact;
	double t = 0.0;
	long k = 0;
	if (emit)
		observe(&rs, t, y, SWL_ROBOT_EV_START);
	k = 1;
	for (;;) {
		double tout = dt > 0 ? fmin(k * dt, p->duration) : p->duration;
		int rr[NROOT] = {0};
		int ret = swl_ode_advance(ode, tout, 0, &t, y, rr);
		if (ret < 0) {
			rc = solver_fail(&rs, ode, t);
			goto out;
		}
		if (fabs(y[2]) > 1e4 || fabs(y[3]) > 1e4) {
			snprintf(res->error, sizeof res->error,
				 "robot: the swing diverged at t = %.6f s (joint speed above 1e4 rad/s)", t);
			rc = SWL_ERR_DIVERGED;
			goto out;
		}
		if (ret == 1) {
			rc = on_roots(&rs, ode, rr, t, y, flags);
			if (rc < 0)
				goto out;
			if (rc > 0 || t >= p->duration)
				break;
			continue;
		}
		/* a grid point or the stop time */
		int end = (ret == 2 || t >= p->duration);
		if (emit)
			observe(&rs, t, y, end ? SWL_ROBOT_EV_END : 0);
		k++;
		if (end)
			break;
	}
	if (isnan(res->impact_time)) {
		double e;
		swl_robot_output(p, y, NULL, NULL, &e);
		snprintf(res->error, sizeof res->error,
			 "robot: no impact within %.3f s (theta never rose through 0; E = %.4g, E* = %.4g)",
			 p->duration, e, p->energy_target);
		rc = SWL_ERR_NOIMPACT;
		goto out;
	}
	if (rs.sat)
		res->saturated_time += t - rs.sat_since;
	res->end_time = t;
	res->finish_th1 = y[0];
	res->finish_th2 = y[1];
	res->finish_dth1 = y[2];
	res->finish_dth2 = y[3];
	res->rms_tau1 = t > 0 ? sqrt(y[4] / t) : 0.0;
	rc = 0;
out:
	res->steps = swl_ode_num_steps(ode);
	res->rhs_evals = swl_ode_num_rhs(ode);
	swl_ode_free(ode);
	return rc;
}

int swl_robot_run(const swl_robot_params *p, swl_robot_sample_fn fn, void *user, swl_robot_result *res)
{
	return swl_robot_run_flags(p, fn, user, res, 0);
}

int swl_robot_run_to_impact(const swl_robot_params *p, swl_robot_result *res)
{
	return swl_robot_run_flags(p, NULL, NULL, res, SWL_ROBOT_RUN_TO_IMPACT);
}
