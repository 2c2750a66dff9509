/* SPDX-License-Identifier: MIT */
/* swinglab core: the golf timeline of the synthesizer: address, waggles, full and
 * half swings, walking back to the ball, and the metrics of every swing
 * computed from the truth as `analyze` defines them. */
#include <config.h>

#include <math.h>
#include <stdio.h>

#include "core/base/error.h"
#include "core/base/grow.h"
#include "core/base/rng.h"
#include "core/synth/synth_internal.h"


/* Hold every dof at its current value until t. */
static int hold_all(swl_synth *s, double t)
{
	for (int d = 0; d < D_COUNT; d++) {
		if (synth_dof_last_t(&s->d[d]) >= t)
			continue;
		int rc = synth_dof_add(&s->d[d], t, synth_dof_last_x(&s->d[d]), 0, 0);
		if (rc < 0)
			return rc;
	}
	return 0;
}

static double address_value(const swl_synth *s, int d)
{
	return d == D_TILT ? s->p.spine_tilt_deg : 0.0;
}

/* Move every dof to the address pose over [t0, t1] (min-jerk). */
static int to_address(swl_synth *s, double t0, double t1)
{
	int rc = hold_all(s, t0);
	for (int d = 0; rc >= 0 && d < D_COUNT; d++)
		rc = synth_dof_add(&s->d[d], t1, address_value(s, d), 0, 0);
	return rc < 0 ? rc : 0;
}

/* Waggles at address: the hands cock and uncock the club. Ends at rest. */
static int waggle(swl_synth *s, double t0, int count, double amp)
{
	int rc = hold_all(s, t0);
	double t = t0;
	for (int w = 0; rc >= 0 && w < count; w++) {
		double a = amp * (0.8 + 0.4 * swl_rng_uniform(&s->rng));
		double period = 0.9 + 0.3 * swl_rng_uniform(&s->rng);
		rc = synth_dof_add(&s->d[D_HINGE], t + 0.45 * period, a, 0, 0);
		if (rc >= 0) rc = synth_dof_add(&s->d[D_ARM], t + 0.45 * period, 0.3 * a, 0, 0);
		if (rc >= 0) rc = synth_dof_add(&s->d[D_ROLL], t + 0.45 * period, 0.4 * a, 0, 0);
		if (rc >= 0) rc = synth_dof_add(&s->d[D_HINGE], t + period, 0, 0, 0);
		if (rc >= 0) rc = synth_dof_add(&s->d[D_ARM], t + period, 0, 0, 0);
		if (rc >= 0) rc = synth_dof_add(&s->d[D_ROLL], t + period, 0, 0, 0);
		t += period;
	}
	if (rc >= 0)
		rc = hold_all(s, t);
	return rc < 0 ? rc : 0;
}

/* Turn of segment seg between two instants: |twist about Z| (cli.md). */
static double seg_turn_deg(const swl_synth *s, int seg, double t0, double t1)
{
	swl_quat a, b;
	swl_vec3 o;
	synth_seg_pose(s, seg, t0, &a, &o);
	synth_seg_pose(s, seg, t1, &b, &o);
	swl_quat r = swl_quat_mul(b, swl_quat_conj(a));
	return fabs(swl_quat_twist_angle(r, swl_vec3_make(0, 0, 1))) / DEG;
}

/* Solve for the top knot value so that the segment's turn (takeaway to
 * top) equals target: secant iteration on a smooth monotonic function. */
static void calibrate_turn(swl_synth *s, int d, int ki, int seg, double take, double top, double target)
{
	knot *k = &s->d[d].k[ki];
	double x0 = target, x1 = target * 1.05;
	k->x = x0;
	double f0 = seg_turn_deg(s, seg, take, top) - target;
	for (int it = 0; it < 40 && fabs(f0) > 1e-10; it++) {
		k->x = x1;
		double f1 = seg_turn_deg(s, seg, take, top) - target;
		if (f1 == f0)
			break;
		double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
		x0 = x1;
		f0 = f1;
		x1 = x2;
	}
	k->x = x0;
}

/* The kinematic sequence of a skilled golfer's downswing (sources in
 * doc/accuracy-events.md): where in the downswing (top 0, impact 1) the
 * pelvis, thorax and lead arm reach their peak rates; the club peaks at
 * impact. */
#define PEAK_PELVIS 0.68
#define PEAK_THORAX 0.75
#define PEAK_ARM 0.88
/* At impact the lead arm is this far past its address angle in the swing
 * plane (the hands lead the ball, about 9 cm at the hands for the 0.6 m
 * arm), and the club leans forward by this much (deg). */
#define ARM_LEAD_DEG 8.0
#define SHAFT_LEAN_DEG 4.0

struct swing_shape {
	double B, D;            /* backswing, downswing, s */
	double shoulder, hip, thigh, arm, hinge, roll, sway;
	double release, pelvis_lead, thorax_lead;
	int half;               /* a practice half swing: slow, no ball */
};

/* Downswing piece from rest at the top to the impact knot: the impact rate
 * follows from the shape ratio rho = travel / (rate * duration) (0.5:
 * accelerating all the way, ~1.1: peak mid-way). */
static double impact_rate(double travel, double dur, double rho)
{
	return travel / (rho * dur);
}

/* A downswing piece from rest that peaks before its end: one quintic
 * over dur covering travel x, from rest (rate and acceleration 0), whose
 * rate has its maximum at the fraction sp of the piece and ends at frac
 * of that maximum. Its end rate and acceleration, *v and *a, follow from
 * the two conditions, which are linear in them: with the quintic Hermite
 * basis h0 (end value), h1 (end rate), h2 (end acceleration) on [0, 1],
 * x(s) = X h0 + V h1 + A h2 (V, A in units of the piece), and
 * x''(sp) = 0, x'(1) = frac x'(sp). One smooth piece: the slowing before
 * impact begins without a jump in the jerk, as a body's does. */
static void peaked_piece(double x, double dur, double sp, double frac, double *v, double *a)
{
	double s2 = sp * sp, s3 = s2 * sp, s4 = s3 * sp;
	double h0d = 30 * s2 - 60 * s3 + 30 * s4, h0dd = 60 * sp - 180 * s2 + 120 * s3;
	double h1d = -12 * s2 + 28 * s3 - 15 * s4, h1dd = -24 * sp + 84 * s2 - 60 * s3;
	double h2d = 1.5 * s2 - 4 * s3 + 2.5 * s4, h2dd = 3 * sp - 12 * s2 + 10 * s3;
	/* V h1dd + A h2dd = -x h0dd;  V (1 - frac h1d) - A frac h2d = frac x h0d */
	double m11 = h1dd, m12 = h2dd, r1 = -x * h0dd;
	double m21 = 1.0 - frac * h1d, m22 = -frac * h2d, r2 = frac * x * h0d;
	double det = m11 * m22 - m12 * m21;
	double V = (r1 * m22 - m12 * r2) / det, A = (m11 * r2 - m21 * r1) / det;
	*v = V / dur;
	*a = A / (dur * dur);
}

/* One full (or half) swing starting at takeaway t0. Returns its finish
 * time in *tf and the event times. */
static int add_swing(swl_synth *s, double t0, const struct swing_shape *w, double ev[4])
{
	dof *d = s->d;
	double tt = t0 + w->B, ti = tt + w->D;
	int rc = hold_all(s, t0);
	if (rc < 0)
		return rc;
	double k = w->half ? 0.5 : 1.0;
	/* Backswing: club and arms first, the body follows a little later. */
	int top_pelvis, top_thorax, top_thigh;
	double tp_top = tt - w->pelvis_lead, tth_top = tt - w->thorax_lead;
	if ((rc = synth_dof_add(&d[D_ARM], tt, w->arm * k, 0, 0)) < 0) return rc;
	if ((rc = synth_dof_add(&d[D_ROLL], tt, w->roll * k, 0, 0)) < 0) return rc;
	if ((rc = synth_dof_add(&d[D_HINGE], t0 + 0.75 * w->B, w->hinge * k, 0, 0)) < 0) return rc;
	if ((rc = top_thorax = synth_dof_add(&d[D_THORAX], tth_top, w->shoulder * k, 0, 0)) < 0) return rc;
	if ((rc = top_pelvis = synth_dof_add(&d[D_PELVIS], tp_top, w->hip * k, 0, 0)) < 0) return rc;
	if ((rc = top_thigh = synth_dof_add(&d[D_THIGH_T], tp_top, w->thigh * k, 0, 0)) < 0) return rc;
	if ((rc = synth_dof_add(&d[D_THIGH_L], tp_top, 0.4 * w->thigh * k, 0, 0)) < 0) return rc;
	if ((rc = synth_dof_add(&d[D_SWAY], tp_top, w->sway * k, 0, 0)) < 0) return rc;

	/* Downswing to impact (values at impact, travel, shape). The
	 * kinematic sequence (doc/accuracy-events.md): pelvis, thorax and
	 * lead arm each reach their peak rate before impact (peak: the
	 * fraction of the downswing where; at_impact: the rate at impact
	 * over the peak; peaked_piece) and slow down as the next segment
	 * speeds up; the
	 * hinge's release keeps accelerating the club to impact, so the
	 * club's rate peaks there. At impact the hands lead the ball (the
	 * lead arm ARM_LEAD_DEG past its address angle, the club leaning
	 * forward by the rest of the hinge) and the pelvis and thorax are
	 * open. */
	struct { int d; double t_start, x_imp, rho, x_fin, peak, at_impact; } ds[] = {
		{D_PELVIS, tp_top, -48, 1.05, -90, PEAK_PELVIS, 0.6},
		{D_THORAX, tth_top, -35, 0.85, -120, PEAK_THORAX, 0.7},
		{D_THIGH_T, tp_top, -20, 1.0, -70, 0, 0},
		{D_THIGH_L, tp_top, -15, 1.0, -35, 0, 0},
		{D_ARM, tt, -ARM_LEAD_DEG, 0.62, -175, PEAK_ARM, 0.92},
		{D_ROLL, tt, 0, 0.7, -70, 0, 0},
		{D_HINGE, tt + w->release * w->D, ARM_LEAD_DEG - SHAFT_LEAN_DEG, 0.5, -80, 0, 0},
		{D_SWAY, tp_top, -0.05, 1.0, -0.09, 0, 0},
	};
	int nds = (int)(sizeof ds / sizeof ds[0]);
	double tf = ti;
	for (int i = 0; i < nds; i++) {
		dof *q = &d[ds[i].d];
		double top = synth_dof_last_x(q);
		double ximp = ds[i].x_imp * k, xfin = ds[i].x_fin * k;
		double hdur = w->half ? 1.8 : 1.0;
		double tstart = ds[i].t_start, timp = tt + w->D * hdur;
		if (ds[i].d == D_HINGE && tstart > synth_dof_last_t(q))
			if ((rc = synth_dof_add(q, tstart, top, 0, 0)) < 0) return rc;
		double travel = top - ximp, v, a_imp = 0.0;
		double tpk = tt + ds[i].peak * w->D * hdur;
		if (ds[i].peak > 0 && tpk > tstart + 0.02 && tpk < timp)
			peaked_piece(-travel, timp - tstart, (tpk - tstart) / (timp - tstart), ds[i].at_impact, &v,
				     &a_imp);
		else
			v = -impact_rate(travel, timp - tstart, ds[i].rho);
		if ((rc = synth_dof_add(q, timp, ximp, v, a_imp)) < 0) return rc;
		/* Follow-through: decelerate to the finish with no reversal. */
		double dfin = xfin - ximp;
		double dur = fabs(v) > 1e-9 ? 2.0 * dfin / v : 0.5;
		if (dur < 0.05)
			dur = 0.05;
		if (w->half)
			dur *= 1.5;
		dur = synth_follow_duration(q, xfin, dur);
		double tfin = timp + dur;
		if ((rc = synth_dof_add(q, tfin, xfin, 0, 0)) < 0) return rc;
		/* A peaked piece's slowing rarely meets a follow-through of
		 * any length without a kink: there the acceleration at impact
		 * gives way (the peak moves a little; doc/accuracy-events.md
		 * has where it ends up). */
		if (ds[i].peak > 0)
			synth_smooth_knot(q, q->n - 2);
		if (tfin > tf)
			tf = tfin;
	}
	/* Spine stands up through the follow-through; pelvis dips then rises. */
	double tilt = s->p.spine_tilt_deg;
	int ki_tilt, ki_drop;
	if ((rc = ki_tilt = synth_dof_add(&d[D_TILT], ti, tilt - 4 * k, -20 * k, 0)) < 0) return rc;
	if ((rc = synth_dof_add(&d[D_TILT], tf, tilt - (tilt - 12) * k, 0, 0)) < 0) return rc;
	if ((rc = synth_dof_add(&d[D_DROP], tt, 0.01 * k, 0, 0)) < 0) return rc;
	if ((rc = ki_drop = synth_dof_add(&d[D_DROP], ti, 0.025 * k, 0, 0)) < 0) return rc;
	if ((rc = synth_dof_add(&d[D_DROP], tf, -0.02 * k, 0, 0)) < 0) return rc;
	/* No kink at impact in the trunk either (synth_follow_duration). */
	synth_smooth_knot(&d[D_TILT], ki_tilt);
	synth_smooth_knot(&d[D_DROP], ki_drop);
	/* Trail heel rises from just before impact to the finish. */
	if (!w->half) {
		if ((rc = synth_dof_add(&d[D_HEEL], ti - 0.08, 0, 0, 0)) < 0) return rc;
		if ((rc = synth_dof_add(&d[D_HEEL], ti + 0.1, 10, 120, 0)) < 0) return rc;
		if ((rc = synth_dof_add(&d[D_HEEL], tf, 40, 0, 0)) < 0) return rc;
	}
	if ((rc = hold_all(s, tf)) < 0)
		return rc;

	if (!w->half) {
		calibrate_turn(s, D_PELVIS, top_pelvis, SEG_PELVIS, t0, tt, w->hip);
		calibrate_turn(s, D_THORAX, top_thorax, SEG_THORAX, t0, tt, w->shoulder);
		calibrate_turn(s, D_THIGH_T, top_thigh, SEG_THIGH_T, t0, tt, w->thigh);
	}
	ev[0] = t0;
	ev[1] = tt;
	ev[2] = ti;
	ev[3] = tf;
	return 0;
}

static void swing_shape_from(swl_synth *s, struct swing_shape *w, int vary_it)
{
	const swl_synth_params *p = &s->p;
	double v = vary_it ? 1.0 : 0.0;
	w->B = p->backswing_s * (1 + v * p->variability * swl_rng_normal(&s->rng));
	w->D = p->downswing_s * (1 + v * p->variability * swl_rng_normal(&s->rng));
	w->shoulder = p->shoulder_turn_deg * (1 + v * p->variability * swl_rng_normal(&s->rng));
	w->hip = p->hip_turn_deg * (1 + v * p->variability * swl_rng_normal(&s->rng));
	w->thigh = p->thigh_turn_deg * (1 + v * p->variability * swl_rng_normal(&s->rng));
	w->arm = p->arm_top_deg * (1 + v * 0.5 * p->variability * swl_rng_normal(&s->rng));
	w->hinge = p->hinge_top_deg * (1 + v * p->variability * swl_rng_normal(&s->rng));
	w->roll = p->roll_top_deg;
	w->sway = p->sway_m;
	w->release = p->release;
	w->pelvis_lead = p->pelvis_lead_s;
	w->thorax_lead = p->thorax_lead_s;
	w->half = 0;
}

/* ---- metrics from the truth --------------------------------------------------- */

static int swing_metrics(swl_synth *s, int sw, const double ev[4])
{
	char name[SWL_SYNTH_NAME_LEN];
	int rc = 0;
#define MET(fmt_suffix, val) do { \
		snprintf(name, sizeof name, "swing%d.%s", sw, fmt_suffix); \
		if ((rc = synth_add_metric(s, name, (val))) < 0) return rc; } while (0)
	double bs = ev[1] - ev[0], ds = ev[2] - ev[1];
	MET("backswing_s", bs);
	MET("downswing_s", ds);
	MET("tempo_ratio", bs / ds);
	/* Turns from the nodes' truth quaternions, as analyze defines them. */
	int ith = swl_session_find_placement(&s->session, SWL_PLACE_THORAX);
	int ipe = swl_session_find_placement(&s->session, SWL_PLACE_PELVIS);
	int ithi = swl_session_find_placement(&s->session, SWL_PLACE_TRAIL_THIGH);
	if (ithi < 0)
		ithi = swl_session_find_placement(&s->session, SWL_PLACE_LEAD_THIGH);
	double turn[3] = {NAN, NAN, NAN};
	int idx[3] = {ith, ipe, ithi};
	for (int i = 0; i < 3; i++) {
		if (idx[i] < 0)
			continue;
		swl_quat a, b;
		swl_vec3 o;
		synth_node_pose(s, &s->node[idx[i]], ev[0], &a, &o);
		synth_node_pose(s, &s->node[idx[i]], ev[1], &b, &o);
		turn[i] = fabs(swl_quat_twist_angle(swl_quat_mul(b, swl_quat_conj(a)), swl_vec3_make(0, 0, 1))) / DEG;
	}
	if (ith >= 0) MET("shoulder_turn_deg", turn[0]);
	if (ipe >= 0) MET("hip_turn_deg", turn[1]);
	if (ithi >= 0) MET("thigh_turn_deg", turn[2]);
	double lower = ithi >= 0 ? turn[2] : turn[1];
	if (ith >= 0 && (ithi >= 0 || ipe >= 0))
		MET("turn_ratio", lower / turn[0]);
	if (ith >= 0 && ipe >= 0)
		MET("x_factor_deg", turn[0] - turn[1]);
	/* Peak angular speed of every node in the downswing, 0.1 ms grid. */
	double peak[SWL_SYNTH_MAX_NODES], tpk[SWL_SYNTH_MAX_NODES];
	int n = s->p.n_nodes;
	for (int i = 0; i < n; i++) {
		peak[i] = -1;
		tpk[i] = ev[1];
		for (double t = ev[1]; t <= ev[2] + 1e-12; t += 1e-4) {
			double w = swl_vec3_norm(synth_node_rate(s, &s->node[i], t));
			if (w > peak[i]) {
				peak[i] = w;
				tpk[i] = t;
			}
		}
		snprintf(name, sizeof name, "swing%d.peak_speed_dps.%s", sw, swl_placement_name(s->node[i].place));
		if ((rc = synth_add_metric(s, name, peak[i] / DEG)) < 0)
			return rc;
		snprintf(name, sizeof name, "swing%d.peak_time_s.%s", sw, swl_placement_name(s->node[i].place));
		if ((rc = synth_add_metric(s, name, tpk[i])) < 0)
			return rc;
	}
	/* Sequence: rank (1 = first) of each node's peak time. */
	for (int i = 0; i < n; i++) {
		int rank = 1;
		for (int j = 0; j < n; j++)
			if (tpk[j] < tpk[i] || (tpk[j] == tpk[i] && j < i))
				rank++;
		snprintf(name, sizeof name, "swing%d.sequence.%s", sw, swl_placement_name(s->node[i].place));
		if ((rc = synth_add_metric(s, name, rank)) < 0)
			return rc;
	}
#undef MET
	return 0;
}

/* Walking back to address: n steps straight back from the ball (-Y,
 * n - 1 strides of 30 cm), then n steps forward again, one foot at a time (lifted 6 cm, 0.5 s a
 * step), the pelvis over the middle of the feet; the hands keep the club
 * at address. Starts and ends at rest; returns the end time. */
static int walk_back(swl_synth *s, double t0, int n, double *t_end)
{
	const double len = 0.30, dur = 0.5, lift = 0.06;
	if (n < 2)
		n = 2;
	int rc = hold_all(s, t0);
	double t = t0, foot[2] = {0, 0};
	for (int k = 0; rc >= 0 && k < 2 * n; k++) {
		int back = k < n;
		int f = k % 2; /* 0 trail, 1 lead */
		int dy = f ? D_LEAD_Y : D_TRAIL_Y, dz = f ? D_LEAD_LIFT : D_TRAIL_LIFT;
		/* Each foot passes the other; the last step of each way closes
		 * the stance again: n - 1 strides back, as many forward. */
		int j = back ? k : k - n;
		double target = back ? -len * (j + 1) : -len * (n - 1) + len * (j + 1);
		if (j == n - 1)
			target = foot[1 - f];
		foot[f] = target;
		if ((rc = synth_dof_add(&s->d[dz], t + 0.5 * dur, lift, 0, 0)) < 0) break;
		if ((rc = synth_dof_add(&s->d[dz], t + dur, 0, 0, 0)) < 0) break;
		if ((rc = synth_dof_add(&s->d[dy], t + dur, target, 0, 0)) < 0) break;
		if ((rc = synth_dof_add(&s->d[D_WALK_Y], t + dur, 0.5 * (foot[0] + foot[1]), 0, 0)) < 0) break;
		t += dur;
		if (k == n - 1)
			t += 1.0; /* a new ball from the pile */
		if ((rc = hold_all(s, t)) < 0) break;
	}
	*t_end = t;
	return rc < 0 ? rc : 0;
}

int synth_golf_timeline(swl_synth *s)
{
	const swl_synth_params *p = &s->p;
	int rc;
	for (int d = 0; d < D_COUNT; d++)
		if ((rc = synth_dof_add(&s->d[d], 0.0, address_value(s, d), 0, 0)) < 0)
			return rc;
	double t = p->address_s;
	int sw = 0;
	int want = p->session_min > 0 ? 1000000 : p->swings;
	double end_limit = p->session_min > 0 ? p->session_min * 60.0 : INFINITY;
	while (sw < want) {
		struct swing_shape w;
		double ev[4];
		if (p->session_min > 0) {
			/* A practice routine: a half swing now and then, waggles, swing. */
			if (t + 25.0 > end_limit)
				break;
			if (swl_rng_uniform(&s->rng) < 0.5) {
				swing_shape_from(s, &w, 1);
				w.half = 1;
				w.B *= 1.3;
				if ((rc = add_swing(s, t, &w, ev)) < 0)
					return rc;
				t = ev[3] + 0.6;
				if ((rc = to_address(s, t, t + p->return_s)) < 0)
					return rc;
				t += p->return_s + 1.5 + 2.0 * swl_rng_uniform(&s->rng);
			}
			int nw = 1 + (int)(3 * swl_rng_uniform(&s->rng));
			if ((rc = waggle(s, t, nw, 25)) < 0)
				return rc;
			t = synth_dof_last_t(&s->d[D_HINGE]) + 0.8 + swl_rng_uniform(&s->rng);
		} else if (p->waggles > 0) {
			if ((rc = waggle(s, t, p->waggles, 25)) < 0)
				return rc;
			t = synth_dof_last_t(&s->d[D_HINGE]) + 0.8;
		}
		swing_shape_from(s, &w, sw > 0 || p->session_min > 0);
		if ((rc = add_swing(s, t, &w, ev)) < 0)
			return rc;
		sw++;
		const char *names[4] = {"takeaway", "top", "impact", "finish"};
		for (int e = 0; e < 4; e++)
			if ((rc = synth_add_event(s, names[e], ev[e])) < 0)
				return rc;
		if (swl_grow((void **)&s->impacts, &s->cap_imp, (size_t)s->n_imp + 1, sizeof *s->impacts, 8) < 0)
			return SWL_ERR_MEM;
		s->impacts[s->n_imp++] = ev[2];
		t = ev[3] + p->finish_hold_s;
		if ((rc = to_address(s, t, t + p->return_s)) < 0)
			return rc;
		t += p->return_s;
		if (p->walk_steps > 0 && (rc = walk_back(s, t, p->walk_steps, &t)) < 0)
			return rc;
		if (p->session_min > 0)
			t += 4.0 + 6.0 * swl_rng_uniform(&s->rng); /* a new ball, a look at the target */
		else
			t += p->address_s;
	}
	if ((rc = hold_all(s, t)) < 0)
		return rc;
	s->duration = p->session_min > 0 ? fmax(t, end_limit) : t;
	/* Metrics after all knots exist: evaluate on the final timeline. */
	for (int i = 0; i < sw; i++) {
		double ev[4];
		for (int e = 0; e < 4; e++)
			ev[e] = s->ev[4 * i + e].t;
		if ((rc = swing_metrics(s, i + 1, ev)) < 0)
			return rc;
	}
	if ((rc = synth_add_metric(s, "session.swings", sw)) < 0)
		return rc;
	return 0;
}

