/* SPDX-License-Identifier: MIT */
/* Unit tests: swing-phase detection, metrics, gait and the whole-recording
 * analysis, on analytic motions and on synthesized swings with truth. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/swing/analysis.h"
#include "core/base/rng.h"
#include "core/synth/synth.h"
#include "tests/testutil.h"

#define DEG (M_PI / 180.0)

/* ---- an analytic arm: rotation about one world axis ---------------------- */

/* Minimum-jerk blend from 0 to 1 over [0, 1], and its derivative. */
static double mj(double u) { return u <= 0 ? 0 : u >= 1 ? 1 : u * u * u * (10 - 15 * u + 6 * u * u); }
static double mjd(double u) { return u <= 0 || u >= 1 ? 0 : 30 * u * u * (1 - u) * (1 - u); }

struct seg { double t0, dur, from, to; };

/* Angle and rate of a piecewise minimum-jerk profile. */
static void profile(const struct seg *s, int n, double t, double *ang, double *rate)
{
	*ang = s[0].from;
	*rate = 0;
	for (int i = 0; i < n; i++) {
		if (t < s[i].t0)
			break;
		double u = (t - s[i].t0) / s[i].dur;
		*ang = s[i].from + (s[i].to - s[i].from) * mj(u);
		*rate = (s[i].to - s[i].from) * mjd(u) / s[i].dur;
	}
}

/* Where the profile's angle comes back down through 0 in [lo, hi]
 * (bisection): the arm back at its address angle. */
static double profile_return(const struct seg *s, int n, double lo, double hi)
{
	for (int it = 0; it < 60; it++) {
		double a, w, t = 0.5 * (lo + hi);
		profile(s, n, t, &a, &w);
		if (a > 0)
			lo = t;
		else
			hi = t;
	}
	return 0.5 * (lo + hi);
}

/* Feed a detector an arm rotating about world axis (1,0,0)... with the
 * given profile; sensor frame = world frame rotated by the angle. Returns
 * swings found; events in *first. The profile is one rigid rotation, the
 * club's with the node: the node is placed on the club (its return
 * through the address angle is the club head back at the ball). */
static int run_profile(const struct seg *segs, int nseg, double t_end, double rate, int shock_at_impact,
		       double impact_t, swl_swing *first, int *rejected)
{
	swl_phase *ph = swl_phase_new(rate, NULL);
	ck_assert_ptr_nonnull(ph);
	swl_phase_set_placement(ph, SWL_PLACE_CLUB);
	swl_vec3 axis = swl_vec3_normalize(swl_vec3_make(0.3, -0.4, 0.866));
	int swings = 0;
	*rejected = 0;
	swl_phase_event ev[8];
	for (long k = 0;; k++) {
		double t = k / rate;
		int ne;
		if (t > t_end) {
			ne = swl_phase_finish(ph, ev, 8);
		} else {
			double a, w;
			profile(segs, nseg, t, &a, &w);
			swl_quat q = swl_quat_from_axis_angle(axis, a);
			swl_sample s = {.t = t, .node = 1};
			swl_vec3 wb = swl_vec3_scale(swl_quat_rotate_inv(q, axis), w); /* body rate */
			swl_vec3 g = swl_quat_rotate_inv(q, swl_vec3_make(0, 0, SWL_GRAVITY));
			if (shock_at_impact && t >= impact_t && t < impact_t + 1.5 / rate)
				g = swl_vec3_add(g, swl_vec3_make(0, 300.0, 0)); /* the ball */
			s.gyro[0] = wb.x; s.gyro[1] = wb.y; s.gyro[2] = wb.z;
			s.acc[0] = g.x; s.acc[1] = g.y; s.acc[2] = g.z;
			ne = swl_phase_add(ph, &s, q, ev, 8);
		}
		for (int e = 0; e < ne; e++) {
			if (ev[e].type == SWL_EVENT_SWING) {
				if (swings == 0)
					*first = ev[e].swing;
				swings++;
			}
			if (ev[e].type == SWL_EVENT_REJECTED)
				(*rejected)++;
		}
		if (t > t_end)
			break;
	}
	swl_phase_free(ph);
	return swings;
}

START_TEST(detector_on_analytic_swing)
{
	/* address 1 s; backswing 2.6 rad in 0.9 s; downswing to -1.0 in 0.3 s
	 * (through address at the impact); follow to -3.0 in 1.0 s; still. */
	const struct seg segs[] = {
		{1.0, 0.9, 0.0, 2.6},
		{1.9, 0.3, 2.6, -1.0},
		{2.2, 1.0, -1.0, -3.0},
	};
	/* The arm passes the address angle during the downswing: impact. */
	double t_imp = profile_return(segs, 3, 1.9, 2.2);
	const double rates[] = {100.0, 1000.0};
	for (int r = 0; r < 2; r++) {
		swl_swing sw;
		int rej;
		int n = run_profile(segs, 3, 5.0, rates[r], 1, t_imp, &sw, &rej);
		ck_assert_int_eq(n, 1);
		ck_assert_int_eq(rej, 0);
		ck_assert_double_le(fabs(sw.takeaway - 1.0), 0.04);
		ck_assert_double_le(fabs(sw.top - 1.9), 0.005);
		ck_assert_int_eq(sw.impact_from_shock, 1);
		ck_assert_double_le(fabs(sw.impact - t_imp), 1.0 / rates[r]);
		ck_assert_double_le(fabs(sw.finish - 3.2), 0.08);
		ck_assert_double_eq_tol(sw.backswing_amp_rad, 2.6, 0.05);
	}
}
END_TEST

START_TEST(detector_rejects_waggles_and_half_swings)
{
	/* A waggle (0.3 rad), a half swing (1.2 rad, slow), then a full swing. */
	const struct seg segs[] = {
		{1.0, 0.4, 0.0, 0.3}, {1.4, 0.4, 0.3, 0.0},
		{3.0, 0.7, 0.0, 1.2}, {3.7, 0.5, 1.2, -0.5}, {4.2, 0.8, -0.5, 0.0},
		{6.5, 0.9, 0.0, 2.6}, {7.4, 0.3, 2.6, -1.0}, {7.7, 1.0, -1.0, -3.0},
	};
	swl_swing sw;
	int rej;
	int n = run_profile(segs, 8, 10.0, 100.0, 0, 0.0, &sw, &rej);
	ck_assert_int_eq(n, 1);
	ck_assert_double_le(fabs(sw.takeaway - 6.5), 0.04);
	ck_assert_int_eq(sw.impact_from_shock, 0);
	/* No shock: the impact is the club's return through its address
	 * angle (no longer the speed peak, 7.55, which a real swing's
	 * kinematic sequence puts before impact), within a sample. */
	double t_ret = profile_return(segs, 8, 7.4, 7.7);
	ck_assert_int_eq(sw.impact_from, SWL_IMPACT_RETURN);
	ck_assert_double_le(fabs(sw.impact - t_ret), 0.01);
	ck_assert(sw.impact_confidence > 0.5 && sw.impact_confidence <= 1.0);
	ck_assert_int_ge(rej, 1); /* the half swing was seen and withdrawn */
}
END_TEST

START_TEST(detector_cut_off_swing_is_not_counted)
{
	const struct seg segs[] = {{1.0, 0.9, 0.0, 2.6}, {1.9, 0.3, 2.6, -1.0}, {2.2, 1.0, -1.0, -3.0}};
	swl_swing sw;
	int rej;
	/* The data ends in the follow-through. */
	int n = run_profile(segs, 3, 2.6, 100.0, 1, 2.05, &sw, &rej);
	ck_assert_int_eq(n, 0);
	ck_assert_int_eq(rej, 1);
}
END_TEST

START_TEST(stats_mean_sd_trend)
{
	const double v[] = {1, 2, NAN, 3, 4};
	swl_stat st;
	swl_stat_compute(v, 5, &st);
	ck_assert_int_eq(st.n, 4);
	ck_assert_double_eq_tol(st.mean, 2.5, 1e-12);
	ck_assert_double_eq_tol(st.sd, sqrt(5.0 / 3.0), 1e-12);
	/* Swing indices 0, 1, 3, 4 with values 1, 2, 3, 4: Sxy 7 / Sxx 10. */
	ck_assert_double_eq_tol(st.trend, 0.7, 1e-12);
	ck_assert_double_eq(st.min, 1.0);
	ck_assert_double_eq(st.max, 4.0);
}
END_TEST

START_TEST(turn_is_twist_about_world_z)
{
	/* A thorax node strapped on crooked turns 80 deg about world Z. */
	double t[3] = {0.0, 0.5, 1.0};
	swl_quat strap = swl_quat_from_axis_angle(swl_vec3_make(1, 1, 0), 0.7);
	swl_quat q[3];
	for (int i = 0; i < 3; i++)
		q[i] = swl_quat_mul(swl_quat_from_yaw(-80.0 * DEG * i / 2.0), strap);
	swl_track tr = {.placement = SWL_PLACE_THORAX, .n = 3, .t = t, .q = q};
	ck_assert_double_eq_tol(fabs(swl_track_twist(&tr, 0.0, 1.0)) / DEG, 80.0, 1e-9);
	ck_assert_double_eq_tol(fabs(swl_track_twist(&tr, 0.0, 0.5)) / DEG, 40.0, 1e-9);
	/* Between samples: slerp. */
	ck_assert_double_eq_tol(fabs(swl_track_twist(&tr, 0.0, 0.25)) / DEG, 20.0, 1e-6);
}
END_TEST

/* ---- synthesized recordings with truth ----------------------------------- */

struct synth_run {
	swl_session session;
	swl_sample *s;
	size_t n;
	swl_synth_event ev[256];
	int n_ev;
	swl_synth_metric m[512];
	int n_m;
};

static void synth_run(swl_synth_params *p, struct synth_run *r)
{
	swl_synth *sy;
	ck_assert_int_eq(swl_synth_new(p, &sy), 0);
	r->session = *swl_synth_session(sy);
	long cap = swl_synth_sample_count(sy) * swl_synth_session(sy)->n_nodes; /* per node */
	ck_assert(cap > 0);
	r->s = malloc((size_t)cap * sizeof *r->s);
	ck_assert_ptr_nonnull(r->s);
	r->n = 0;
	swl_quat truth;
	while (r->n < (size_t)cap && swl_synth_next(sy, &r->s[r->n], &truth) == 1)
		r->n++;
	const swl_synth_event *ev;
	r->n_ev = swl_synth_events(sy, &ev);
	if (r->n_ev > 256)
		r->n_ev = 256;
	if (r->n_ev > 0)
		memcpy(r->ev, ev, (size_t)r->n_ev * sizeof *ev);
	const swl_synth_metric *m;
	r->n_m = swl_synth_metrics(sy, &m);
	if (r->n_m > 512)
		r->n_m = 512;
	if (r->n_m > 0)
		memcpy(r->m, m, (size_t)r->n_m * sizeof *m);
	swl_synth_free(sy);
}

static double truth_event(const struct synth_run *r, const char *name, int swing)
{
	int k = 0;
	for (int i = 0; i < r->n_ev; i++)
		if (strcmp(r->ev[i].name, name) == 0 && k++ == swing)
			return r->ev[i].t;
	return NAN;
}

static double truth_metric(const struct synth_run *r, int swing, const char *name)
{
	char key[SWL_SYNTH_NAME_LEN];
	snprintf(key, sizeof key, "swing%d.%s", swing + 1, name);
	for (int i = 0; i < r->n_m; i++)
		if (strcmp(r->m[i].name, key) == 0)
			return r->m[i].value;
	return NAN;
}

static int truth_swings(const struct synth_run *r)
{
	int k = 0;
	for (int i = 0; i < r->n_ev; i++)
		if (strcmp(r->ev[i].name, "impact") == 0)
			k++;
	return k;
}

/* Events and turns of every swing against the truth, with the issue's
 * targets: impact within one sample at 100 Hz, top 20 ms, takeaway 40 ms,
 * turns 2 deg, tempo 0.05. */
static void check_against_truth(swl_synth_params *p, int expect_turns)
{
	struct synth_run r;
	synth_run(p, &r);
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &a), 0);
	int nt = truth_swings(&r);
	ck_assert_int_gt(nt, 0);
	ck_assert_msg(a->n_swings == nt, "found %d swings, truth has %d", a->n_swings, nt);
	double dt = 1.0 / p->rate_hz;
	for (int i = 0; i < a->n_swings; i++) {
		const swl_swing_metrics *m = &a->swings[i];
		double e_imp = fabs(m->ev.impact - truth_event(&r, "impact", i));
		double e_top = fabs(m->ev.top - truth_event(&r, "top", i));
		double e_ta = fabs(m->ev.takeaway - truth_event(&r, "takeaway", i));
		ck_assert_msg(e_imp <= fmax(dt, 0.001) + 1e-9, "swing %d impact off by %.4f s", i + 1, e_imp);
		ck_assert_msg(e_top <= 0.020, "swing %d top off by %.4f s", i + 1, e_top);
		ck_assert_msg(e_ta <= 0.040, "swing %d takeaway off by %.4f s", i + 1, e_ta);
		double tr = truth_metric(&r, i, "tempo_ratio");
		if (isfinite(tr))
			ck_assert_msg(fabs(m->tempo_ratio - tr) <= 0.05, "swing %d tempo %.3f vs %.3f",
				      i + 1, m->tempo_ratio, tr);
		if (expect_turns) {
			double ts = truth_metric(&r, i, "shoulder_turn_deg");
			ck_assert_msg(fabs(m->shoulder_turn_deg - ts) <= 2.0, "swing %d shoulder %.2f vs %.2f",
				      i + 1, m->shoulder_turn_deg, ts);
			double th = truth_metric(&r, i, "thigh_turn_deg");
			if (isfinite(th))
				ck_assert_msg(fabs(m->thigh_turn_deg - th) <= 2.0, "swing %d thigh %.2f vs %.2f",
					      i + 1, m->thigh_turn_deg, th);
		}
	}
	swl_analysis_free(a);
	free(r.s);
}

START_TEST(synth_mid_level_driver)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.swings = 3;
	p.seed = 11;
	check_against_truth(&p, 1);
}
END_TEST

START_TEST(synth_novice_left_handed)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_NOVICE);
	p.handedness = SWL_LEFT_HANDED;
	p.swings = 2;
	p.seed = 12;
	check_against_truth(&p, 1);
}
END_TEST

START_TEST(synth_tour_1khz)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_TOUR);
	p.rate_hz = 1000;
	p.swings = 1;
	p.seed = 13;
	check_against_truth(&p, 1);
}
END_TEST

START_TEST(synth_wrist_only)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.swings = 2;
	p.seed = 14;
	p.n_nodes = 1;
	p.placement[0] = SWL_PLACE_LEAD_WRIST;
	check_against_truth(&p, 0);
	/* And what a lone wrist cannot know is NAN (null in JSON). */
	struct synth_run r;
	synth_run(&p, &r);
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &a), 0);
	ck_assert_int_ge(a->n_swings, 1);
	ck_assert(isnan(a->swings[0].shoulder_turn_deg));
	ck_assert(isnan(a->swings[0].hip_turn_deg));
	ck_assert(isnan(a->swings[0].turn_ratio));
	ck_assert(isfinite(a->swings[0].tempo_ratio));
	/* The wrist's own numbers: its peak speed (a sequence of one), its
	 * travel with the estimate's error, and a cruder club-speed estimate
	 * from the arm's rate; no hinge without a hand node. */
	struct synth_run rf;
	swl_synth_params pf;
	swl_synth_params_default(&pf, SWL_SYNTH_MID);
	pf.swings = 2;
	pf.seed = 14; /* the same swings, every node */
	synth_run(&pf, &rf);
	swl_analysis *af;
	ck_assert_int_eq(swl_analysis_run(&rf.session, rf.s, rf.n, NULL, &af), 0);
	ck_assert_int_eq(af->n_swings, a->n_swings);
	for (int i = 0; i < a->n_swings; i++) {
		const swl_swing_metrics *m = &a->swings[i], *f = &af->swings[i];
		ck_assert_int_eq(m->n_peaks, 1);
		ck_assert_int_eq(m->peaks[0].placement, SWL_PLACE_LEAD_WRIST);
		ck_assert_int_eq(m->sequence_ok, -1);
		ck_assert(isnan(m->hinge_top_deg) && isnan(m->release_t) && isnan(m->x_factor_deg));
		ck_assert(isnan(m->thigh.sway_cm) && isnan(m->shoulder.sway_cm));
		ck_assert(isfinite(m->wrist.sway_cm) && isfinite(m->wrist.error_cm));
		ck_assert_int_eq(m->wrist.flagged, -1);
		/* The same tempo and wrist peak as with every node. */
		ck_assert_double_eq_tol(m->tempo_ratio, f->tempo_ratio, 0.03);
		double fw = NAN;
		for (int k = 0; k < f->n_peaks; k++)
			if (f->peaks[k].placement == SWL_PLACE_LEAD_WRIST)
				fw = f->peaks[k].speed_dps;
		ck_assert_double_eq_tol(m->peaks[0].speed_dps, fw, 0.03 * fw);
		ck_assert_int_eq(m->club_speed_from_hand, 0);
		ck_assert_int_eq(f->club_speed_from_hand, 1);
		ck_assert_msg(fabs(m->club_speed_mps - f->club_speed_mps) < 0.2 * f->club_speed_mps,
			      "club speed from the arm %.1f, from the hand %.1f m/s", m->club_speed_mps, f->club_speed_mps);
		/* Checks: the tempo check is there, with every level's band. */
		int found = 0;
		for (int k = 0; k < m->n_checks; k++) {
			const swl_check *c = &m->checks[k];
			ck_assert_str_ne(c->id, "shoulder_turn_90");
			if (strcmp(c->id, "tempo_3_to_1") != 0)
				continue;
			found = 1;
			ck_assert(c->tolerance_level[SWL_LEVEL_TOUR] < c->tolerance_level[SWL_LEVEL_MID]);
			ck_assert(c->tolerance_level[SWL_LEVEL_MID] < c->tolerance_level[SWL_LEVEL_NOVICE]);
			ck_assert_double_eq(c->tolerance, c->tolerance_level[SWL_LEVEL_MID]);
			for (int l = 0; l < SWL_LEVEL_COUNT; l++)
				ck_assert_int_eq(c->pass_level[l], fabs(c->value - c->target) <= c->tolerance_level[l]);
		}
		ck_assert(found);
		/* Every node: the thigh's and the trunk's sway are flagged or not. */
		ck_assert(f->thigh.flagged == 0 || f->thigh.flagged == 1);
		ck_assert(f->shoulder.flagged == 0 || f->shoulder.flagged == 1);
		ck_assert(isfinite(f->thigh.band_cm));
	}
	swl_analysis_free(af);
	free(rf.s);
	swl_analysis_free(a);
	free(r.s);
}
END_TEST

START_TEST(synth_long_session_no_false_swings)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.session_min = 2.0;
	p.seed = 15;
	struct synth_run r;
	synth_run(&p, &r);
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &a), 0);
	ck_assert_int_eq(a->n_swings, truth_swings(&r));
	swl_analysis_free(a);
	free(r.s);
}
END_TEST

START_TEST(synth_walking_cadence)
{
	const double speeds[] = {0.6, 0.8, 1.3};
	for (int i = 0; i < 3; i++) {
		swl_synth_params p;
		swl_synth_params_default(&p, SWL_SYNTH_WALK);
		p.walk_speed_mps = speeds[i];
		p.duration_s = 20;
		p.seed = 16 + (uint64_t)i;
		struct synth_run r;
		synth_run(&p, &r);
		swl_analysis *a;
		ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &a), 0);
		ck_assert_int_eq(a->n_swings, 0); /* walking is not a swing */
		ck_assert_int_ge(a->n_legs, 1);
		double truth_cycle = NAN, truth_cadence = NAN;
		for (int k = 0; k < r.n_m; k++) {
			if (strcmp(r.m[k].name, "walk.cycle_s") == 0)
				truth_cycle = r.m[k].value;
			if (strcmp(r.m[k].name, "walk.cadence_spm") == 0)
				truth_cadence = r.m[k].value;
		}
		ck_assert(isfinite(truth_cycle) && isfinite(truth_cadence));
		ck_assert_int_ge(a->legs[0].summary.n_strides, 5);
		/* Stride time within 1 % and cadence within 1 step/min of the model. */
		ck_assert_msg(fabs(a->legs[0].summary.stride_time_s - truth_cycle) < 0.01 * truth_cycle,
			      "%.1f m/s: stride %.4f s vs truth %.4f s", speeds[i],
			      a->legs[0].summary.stride_time_s, truth_cycle);
		ck_assert_msg(fabs(a->legs[0].summary.cadence_spm - truth_cadence) < 1.0,
			      "%.1f m/s: cadence %.2f vs truth %.2f", speeds[i], a->legs[0].summary.cadence_spm, truth_cadence);
		/* Stance takes about 60 % of a normal gait cycle (Perry). */
		ck_assert_msg(a->legs[0].summary.stance_pct > 50 && a->legs[0].summary.stance_pct < 70,
			      "stance %.1f %%", a->legs[0].summary.stance_pct);
		swl_analysis_free(a);
		free(r.s);
	}
}
END_TEST

/* The metric definitions themselves, on the truth orientations (no fusion
 * error): the wrist hinge is the synthesizer's hinge coordinate. */
START_TEST(synth_hinge_on_truth_orientations)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.swings = 2;
	p.seed = 5;
	p.variability = 0;
	swl_synth *sy;
	ck_assert_int_eq(swl_synth_new(&p, &sy), 0);
	const swl_session *ses = swl_synth_session(sy);
	long cap = swl_synth_sample_count(sy) * ses->n_nodes;
	swl_sample *s = malloc((size_t)cap * sizeof *s);
	swl_quat *tq = malloc((size_t)cap * sizeof *tq);
	long n = 0;
	while (n < cap && swl_synth_next(sy, &s[n], &tq[n]) == 1)
		n++;
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_run(ses, s, (size_t)n, NULL, &a), 0);
	ck_assert_int_eq(a->n_swings, 2);
	for (int k = 0; k < a->n_nodes; k++) {
		size_t j = 0;
		for (long i = 0; i < n; i++)
			if (s[i].node == a->nodes[k].info.id)
				a->nodes[k].q[j++] = tq[i];
	}
	swl_track tr[SWL_MAX_NODES];
	for (int k = 0; k < a->n_nodes; k++)
		swl_analysis_track(a, k, &tr[k]);
	const swl_synth_event *tev;
	int ntev = swl_synth_events(sy, &tev), k_imp = 0;
	for (int i = 0; i < a->n_swings; i++) {
		/* At the true impact: the hinge releases at ~1300 dps there, so
		 * a detected impact a few ms off is degrees off. */
		swl_swing ev = a->swings[i].ev;
		for (int e = 0; e < ntev; e++)
			if (strcmp(tev[e].name, "impact") == 0 && k_imp++ == i)
				ev.impact = tev[e].t;
		k_imp = 0;
		swl_swing_metrics m;
		ck_assert_int_eq(swl_metrics_compute(&ev, tr, a->n_nodes, NULL, &m), 0);
		ck_assert_double_eq_tol(m.hinge_address_deg, 0.0, 1e-9);
		ck_assert_double_eq_tol(m.hinge_top_deg, p.hinge_top_deg, 0.5);
		/* Not square at impact any more: the hands lead the ball by 8
		 * deg of the lead arm and the club leans forward 4 deg, so 4
		 * deg of the hinge coordinate are left (core/synth/synth.c
		 * ARM_LEAD_DEG - SHAFT_LEAN_DEG); it was 0 within 1.5. The
		 * metric measures it about the hinge axis of the top, where
		 * the forearm was rolled roll_top_deg: 4 cos(80 deg) = 0.69. */
		ck_assert_double_eq_tol(m.hinge_impact_deg, 4.0 * cos(p.roll_top_deg * DEG), 0.3);
		ck_assert(m.release_t > m.ev.top && m.release_t < m.ev.impact);
	}
	swl_analysis_free(a);
	swl_synth_free(sy);
	free(s);
	free(tq);
}
END_TEST

/* A left-handed golfer is the mirror image of a right-handed one: the same
 * swings (same seed) must give the same events, tempo, turns, sequence and
 * checks, each as close to the truth. */
START_TEST(synth_left_handed_mirrors_right)
{
	struct synth_run r[2];
	swl_analysis *a[2];
	for (int h = 0; h < 2; h++) {
		swl_synth_params p;
		swl_synth_params_default(&p, SWL_SYNTH_MID);
		p.handedness = h ? SWL_LEFT_HANDED : SWL_RIGHT_HANDED;
		p.swings = 2;
		p.seed = 21;
		check_against_truth(&p, 1);
		synth_run(&p, &r[h]);
		ck_assert_int_eq(swl_analysis_run(&r[h].session, r[h].s, r[h].n, NULL, &a[h]), 0);
	}
	ck_assert_int_eq(r[1].session.handedness, SWL_LEFT_HANDED);
	ck_assert_int_eq(a[0]->n_swings, 2);
	ck_assert_int_eq(a[1]->n_swings, 2);
	for (int i = 0; i < 2; i++) {
		const swl_swing_metrics *R = &a[0]->swings[i], *L = &a[1]->swings[i];
		/* The same truth events, the same placement of them. */
		ck_assert_double_eq_tol(truth_event(&r[0], "impact", i), truth_event(&r[1], "impact", i), 1e-9);
		ck_assert_double_eq_tol(L->ev.takeaway, R->ev.takeaway, 0.005);
		ck_assert_double_eq_tol(L->ev.top, R->ev.top, 0.003);
		ck_assert_double_eq_tol(L->ev.impact, R->ev.impact, 0.001);
		ck_assert_double_eq_tol(L->tempo_ratio, R->tempo_ratio, 0.03);
		ck_assert_double_eq_tol(L->shoulder_turn_deg, R->shoulder_turn_deg, 2.0);
		ck_assert_double_eq_tol(L->hip_turn_deg, R->hip_turn_deg, 2.0);
		ck_assert_double_eq_tol(L->thigh_turn_deg, R->thigh_turn_deg, 2.0);
		ck_assert_double_eq_tol(L->x_factor_deg, R->x_factor_deg, 2.5);
		ck_assert_double_eq_tol(L->hinge_top_deg, R->hinge_top_deg, 5.0);
		ck_assert_double_eq_tol(L->club_speed_mps, R->club_speed_mps, 0.05 * R->club_speed_mps);
		ck_assert_int_eq(L->n_peaks, R->n_peaks);
		for (int k = 0; k < R->n_peaks; k++) {
			ck_assert_int_eq(L->peaks[k].placement, R->peaks[k].placement); /* same sequence */
			ck_assert_double_eq_tol(L->peaks[k].speed_dps, R->peaks[k].speed_dps, 0.05 * R->peaks[k].speed_dps);
		}
		ck_assert_int_eq(L->sequence_ok, R->sequence_ok);
		ck_assert_int_eq(L->n_checks, R->n_checks);
		for (int k = 0; k < R->n_checks; k++) {
			ck_assert_str_eq(L->checks[k].id, R->checks[k].id);
			ck_assert_int_eq(L->checks[k].pass, R->checks[k].pass);
		}
	}
	for (int h = 0; h < 2; h++) {
		swl_analysis_free(a[h]);
		free(r[h].s);
	}
}
END_TEST

/* Live: each event leaves the detector with the sample that decides it,
 * a bounded time after the event itself. Replays a synthesized session's
 * driver node, with its fused orientations, through a fresh detector and
 * notes the time stamp of the sample each event came out with. */
START_TEST(detector_decision_latency)
{
	const int presets[] = {SWL_SYNTH_MID, SWL_SYNTH_TOUR, SWL_SYNTH_NOVICE};
	double worst[SWL_EVENT_COUNT] = {0};
	for (int ps = 0; ps < 3; ps++) {
		swl_synth_params p;
		swl_synth_params_default(&p, presets[ps]);
		p.swings = 2;
		p.seed = 31 + (uint64_t)ps;
		struct synth_run r;
		synth_run(&p, &r);
		swl_analysis *a;
		ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &a), 0);
		ck_assert_int_ge(a->driver, 0);
		const swl_node_track *d = &a->nodes[a->driver];
		swl_phase *ph = swl_phase_new(p.rate_hz, NULL);
		ck_assert_ptr_nonnull(ph);
		int swings = 0;
		swl_phase_event ev[8];
		for (size_t i = 0; i < d->n; i++) {
			swl_sample s = {.t = d->t[i], .flags = d->flags[i], .node = d->info.id};
			s.acc[0] = d->acc[i].x; s.acc[1] = d->acc[i].y; s.acc[2] = d->acc[i].z;
			s.gyro[0] = d->gyro[i].x; s.gyro[1] = d->gyro[i].y; s.gyro[2] = d->gyro[i].z;
			int ne = swl_phase_add(ph, &s, d->q[i], ev, 8);
			for (int e = 0; e < ne; e++) {
				double lat;
				if (ev[e].type == SWL_EVENT_SWING)
					lat = d->t[i] - ev[e].swing.finish, swings++;
				else if (ev[e].type == SWL_EVENT_ADDRESS || ev[e].type == SWL_EVENT_REJECTED)
					continue;
				else
					lat = d->t[i] - ev[e].t;
				ck_assert_msg(lat >= 0.0, "%s decided before it happened", swl_event_name(ev[e].type));
				if (lat > worst[ev[e].type])
					worst[ev[e].type] = lat;
			}
		}
		ck_assert_int_eq(swings, truth_swings(&r));
		swl_phase_free(ph);
		swl_analysis_free(a);
		free(r.s);
	}
	/* The bounds the README states: the top 50 ms after the reversal (the
	 * samples of its fit), the impact 80 ms after the speed peak, the
	 * swing when the finish has been still for 0.3 s. */
	printf("# decision latency (s after the event): takeaway %.3f top %.3f impact %.3f finish %.3f swing %.3f\n",
	       worst[SWL_EVENT_TAKEAWAY], worst[SWL_EVENT_TOP], worst[SWL_EVENT_IMPACT], worst[SWL_EVENT_FINISH],
	       worst[SWL_EVENT_SWING]);
	ck_assert_double_le(worst[SWL_EVENT_TAKEAWAY], 0.35);
	ck_assert_double_le(worst[SWL_EVENT_TOP], 0.07);
	ck_assert_double_le(worst[SWL_EVENT_IMPACT], 0.20);
	ck_assert_double_le(worst[SWL_EVENT_FINISH], 0.45);
	ck_assert_double_le(worst[SWL_EVENT_SWING], 0.45);
}
END_TEST

/* ---- the causal feed with a sliding window equals the whole-file run ---- */

/* Bitwise the same double (NANs alike). */
static int same(double x, double y)
{
	return memcmp(&x, &y, sizeof x) == 0;
}


static void assert_same_translation(const swl_translation *x, const swl_translation *y, int i)
{
	ck_assert_msg(x->placement == y->placement && same(x->sway_cm, y->sway_cm) && same(x->lift_cm, y->lift_cm) &&
		      same(x->at_impact_cm, y->at_impact_cm) && same(x->error_cm, y->error_cm) &&
		      same(x->band_cm, y->band_cm) && x->flagged == y->flagged,
		      "swing %d: translation %.6f vs %.6f cm", i + 1, x->sway_cm, y->sway_cm);
}

/* Swing i of two analyses, every value a renderer reads, bit for bit
 * (not the structs' padding or the unused slots past n_peaks and
 * n_checks, whose bytes are nobody's result). */
static void assert_same_swing(const swl_swing_metrics *x, const swl_swing_metrics *y, int i)
{
	const double vx[] = {x->ev.address, x->ev.takeaway, x->ev.top, x->ev.impact, x->ev.finish,
			     x->backswing_s, x->downswing_s, x->tempo_ratio, x->shoulder_turn_deg,
			     x->hip_turn_deg, x->thigh_turn_deg, x->turn_ratio, x->x_factor_deg,
			     x->x_factor_stretch_deg, x->hinge_address_deg, x->hinge_top_deg,
			     x->hinge_impact_deg, x->release_t, x->release_hinge_deg, x->club_speed_mps};
	const double vy[] = {y->ev.address, y->ev.takeaway, y->ev.top, y->ev.impact, y->ev.finish,
			     y->backswing_s, y->downswing_s, y->tempo_ratio, y->shoulder_turn_deg,
			     y->hip_turn_deg, y->thigh_turn_deg, y->turn_ratio, y->x_factor_deg,
			     y->x_factor_stretch_deg, y->hinge_address_deg, y->hinge_top_deg,
			     y->hinge_impact_deg, y->release_t, y->release_hinge_deg, y->club_speed_mps};
	for (size_t v = 0; v < sizeof vx / sizeof vx[0]; v++)
		ck_assert_msg(same(vx[v], vy[v]), "swing %d value %zu: %.9f vs %.9f", i + 1, v, vx[v], vy[v]);
	ck_assert_int_eq(x->ev.impact_from_shock, y->ev.impact_from_shock);
	ck_assert_int_eq(x->ev.impact_from, y->ev.impact_from);
	ck_assert(same(x->ev.impact_confidence, y->ev.impact_confidence));
	ck_assert_int_eq(x->ev.saturated, y->ev.saturated);
	ck_assert_int_eq(x->n_peaks, y->n_peaks);
	for (int k = 0; k < x->n_peaks; k++) {
		ck_assert_int_eq(x->peaks[k].placement, y->peaks[k].placement);
		ck_assert(same(x->peaks[k].speed_dps, y->peaks[k].speed_dps) && same(x->peaks[k].t, y->peaks[k].t));
		ck_assert_int_eq(x->peaks[k].saturated, y->peaks[k].saturated);
		if (k + 1 < x->n_peaks)
			ck_assert(same(x->gain[k], y->gain[k]) && same(x->lag_s[k], y->lag_s[k]));
	}
	ck_assert_int_eq(x->sequence_ok, y->sequence_ok);
	ck_assert_int_eq(x->club_speed_from_hand, y->club_speed_from_hand);
	assert_same_translation(&x->thigh, &y->thigh, i);
	assert_same_translation(&x->wrist, &y->wrist, i);
	assert_same_translation(&x->shoulder, &y->shoulder, i);
	ck_assert_int_eq(x->n_checks, y->n_checks);
	for (int k = 0; k < x->n_checks; k++) {
		ck_assert_str_eq(x->checks[k].id, y->checks[k].id);
		ck_assert(same(x->checks[k].value, y->checks[k].value));
		ck_assert_int_eq(x->checks[k].pass, y->checks[k].pass);
		ck_assert(same(x->checks[k].target, y->checks[k].target) &&
			  same(x->checks[k].tolerance, y->checks[k].tolerance));
	}
}

/* Every number analyze prints, bit for bit. */
static void assert_same_analysis(const swl_analysis *a, const swl_analysis *b)
{
	ck_assert_int_eq(a->n_swings, b->n_swings);
	ck_assert_int_eq(a->n_rejected, b->n_rejected);
	ck_assert_int_eq(a->driver, b->driver);
	ck_assert_int_eq(a->samples, b->samples);
	ck_assert_int_eq(a->missing_samples, b->missing_samples);
	ck_assert_int_eq(a->saturated_samples, b->saturated_samples);
	for (int r = 0; r < 8; r++)
		ck_assert_int_eq(a->rejected_by[r], b->rejected_by[r]);
	for (int i = 0; i < a->n_swings; i++)
		assert_same_swing(&a->swings[i], &b->swings[i], i);
	for (int m = 0; m < SWL_METRIC_COUNT; m++)
		ck_assert(same(a->summary[m].mean, b->summary[m].mean) && same(a->summary[m].sd, b->summary[m].sd) &&
			  same(a->summary[m].trend, b->summary[m].trend));
	ck_assert_int_eq(a->n_legs, b->n_legs);
	for (int l = 0; l < a->n_legs; l++) {
		ck_assert_int_eq(a->legs[l].n_strides, b->legs[l].n_strides);
		ck_assert(same(a->legs[l].summary.stride_time_s, b->legs[l].summary.stride_time_s));
		for (int k = 0; k < a->legs[l].n_strides; k++)
			ck_assert(same(a->legs[l].strides[k].ic, b->legs[l].strides[k].ic) &&
				  same(a->legs[l].strides[k].to, b->legs[l].strides[k].to) &&
				  same(a->legs[l].strides[k].vt, b->legs[l].strides[k].vt));
	}
}

/* Feed r to swl_analysis_begin/_add in pieces of `chunk` interleaved
 * samples, with swl_analysis_flush after each, and check the result is
 * the whole-file run's. Returns the most samples one track held. */
static size_t windowed_equals_run(const struct synth_run *r, size_t chunk, swl_analysis **out)
{
	swl_analysis *whole;
	ck_assert_int_eq(swl_analysis_run(&r->session, r->s, r->n, NULL, &whole), 0);
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_begin(&r->session, NULL, 0, &a), 0);
	swl_sample *part[SWL_MAX_NODES];
	size_t np[SWL_MAX_NODES], held = 0;
	for (int k = 0; k < SWL_MAX_NODES; k++) {
		part[k] = malloc(chunk * sizeof *part[k]);
		ck_assert_ptr_nonnull(part[k]);
	}
	for (size_t i0 = 0; i0 < r->n; i0 += chunk) {
		memset(np, 0, sizeof np);
		for (size_t i = i0; i < r->n && i < i0 + chunk; i++) {
			int k = swl_session_node_index(&r->session, r->s[i].node);
			ck_assert_int_ge(k, 0);
			part[k][np[k]++] = r->s[i];
		}
		for (int k = 0; k < r->session.n_nodes; k++) {
			ck_assert_int_eq(swl_analysis_add(a, k, part[k], np[k]), 0);
			if (a->nodes[k].n > held)
				held = a->nodes[k].n;
		}
		ck_assert_int_eq(swl_analysis_flush(a), 0);
	}
	ck_assert_int_eq(swl_analysis_end(a, &r->session, (long)r->n), 0);
	for (int k = 0; k < SWL_MAX_NODES; k++)
		free(part[k]);
	assert_same_analysis(a, whole);
	/* What a track dropped and holds adds up to the node's samples. */
	for (int k = 0; k < a->n_nodes; k++)
		ck_assert_uint_eq(a->nodes[k].off + a->nodes[k].n, whole->nodes[k].n);
	swl_analysis_free(whole);
	*out = a;
	return held;
}

START_TEST(horizon_bounds_every_later_swing)
{
	/* swl_phase_horizon after a sample is never later than the address
	 * of a swing reported after it (and the takeaway lies at most half a
	 * sample before that address): what the window keeps suffices. */
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.session_min = 2.0;
	p.seed = 15;
	struct synth_run r;
	synth_run(&p, &r);
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &a), 0);
	const swl_node_track *d = &a->nodes[a->driver];
	swl_phase *ph = swl_phase_new(r.session.rate_hz, NULL);
	ck_assert_ptr_nonnull(ph);
	ck_assert(swl_phase_horizon(ph) == -INFINITY);
	double hmax = -INFINITY, dt = 1.0 / r.session.rate_hz;
	int swings = 0, rose = 0;
	swl_phase_event ev[8];
	for (size_t i = 0; i <= d->n; i++) {
		int ne;
		if (i < d->n) {
			swl_sample s = {.t = d->t[i], .flags = d->flags[i], .node = d->info.id};
			memcpy(s.acc, &d->acc[i], sizeof s.acc);
			memcpy(s.gyro, &d->gyro[i], sizeof s.gyro);
			ne = swl_phase_add(ph, &s, d->q[i], ev, 8);
		} else {
			ne = swl_phase_finish(ph, ev, 8);
		}
		for (int e = 0; e < ne; e++) {
			if (ev[e].type != SWL_EVENT_SWING)
				continue;
			swings++;
			ck_assert_msg(ev[e].swing.address >= hmax, "swing %d: address %.3f before the horizon %.3f",
				      swings, ev[e].swing.address, hmax);
			ck_assert_double_ge(ev[e].swing.takeaway, ev[e].swing.address - 0.5 * dt - 1e-9);
		}
		double h = swl_phase_horizon(ph);
		if (h > hmax) {
			hmax = h;
			rose++;
		}
		if (i < d->n)
			ck_assert_double_le(h, d->t[i]);
	}
	ck_assert_int_eq(swings, a->n_swings);
	ck_assert_int_ge(swings, 3);
	ck_assert_int_gt(rose, 100); /* it follows the session, not stuck at the start */
	swl_phase_free(ph);
	swl_analysis_free(a);
	free(r.s);
}
END_TEST

START_TEST(settle_limit_past_two_seconds_changes_nothing)
{
	/* The flush completes a swing before the next one is known when no
	 * address can come within SETTLE_LIMIT_S (2 s) of its finish: then
	 * the settling limit finish + 2 s and any later one must accept the
	 * same settling (within 1.5 s of the finish) or none. Random
	 * follow-throughs at 16 to 1000 Hz, with finish_time 0.3 s. */
	swl_rng rng;
	swl_rng_seed(&rng, 99);
	const double rates[] = {16, 50, 100, 1000};
	int accepted = 0;
	for (int trial = 0; trial < 400; trial++) {
		double rate = rates[trial % 4], dt = 1.0 / rate;
		size_t n = (size_t)(6.0 * rate);
		double *t = malloc(n * sizeof *t);
		swl_vec3 *g = malloc(n * sizeof *g);
		ck_assert(t && g);
		/* Impact at 0, finish of the driver at 0.8 s; this node moves
		 * in bursts until a random time, with noise at rest. */
		double stop = 0.5 + 3.0 * swl_rng_uniform(&rng);
		double burst = 0.1 + 0.6 * swl_rng_uniform(&rng);
		for (size_t i = 0; i < n; i++) {
			t[i] = -0.5 + (double)i * dt;
			double u = t[i] < stop ? fabs(sin(M_PI * t[i] / burst)) * (0.4 + 3.0 * swl_rng_uniform(&rng)) : 0.0;
			g[i] = swl_vec3_make(u + 0.05 * swl_rng_normal(&rng), 0.05 * swl_rng_normal(&rng), 0.02);
		}
		double fin = 0.8, zero = 0.0;
		swl_vec3 bias = {0, 0, 0.02};
		double e2 = swl_phase_settle_time(t, g, n, zero, fin + 2.0, bias, NULL);
		double e_far = swl_phase_settle_time(t, g, n, zero, fin + 2.0 + 3.0 * swl_rng_uniform(&rng), bias, NULL);
		int acc2 = isfinite(e2) && e2 < fin + 1.5, acc_far = isfinite(e_far) && e_far < fin + 1.5;
		ck_assert_msg(acc2 == acc_far && (!acc2 || e2 == e_far),
			      "trial %d at %g Hz: %.4f vs %.4f", trial, rate, e2, e_far);
		accepted += acc2;
		free(t);
		free(g);
	}
	ck_assert_int_gt(accepted, 50);
	ck_assert_int_lt(accepted, 350);
}
END_TEST

START_TEST(window_long_session_same_as_whole)
{
	/* Two minutes of swings, waggles and walking, every node: the tracks
	 * hold a few seconds, and every number is the whole run's. */
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.session_min = 2.0;
	p.seed = 15;
	struct synth_run r;
	synth_run(&p, &r);
	const size_t chunks[] = {97};
	for (int c = 0; c < 1; c++) {
		swl_analysis *a;
		size_t held = windowed_equals_run(&r, chunks[c], &a);
		size_t per_node = r.n / (size_t)r.session.n_nodes;
		ck_assert_int_ge(a->n_swings, 3);
		printf("# window, pieces of %zu: a track held at most %zu of its %zu samples\n", chunks[c], held, per_node);
		ck_assert_msg(held < per_node / 4, "a track held %zu of %zu samples", held, per_node);
		for (int k = 0; k < a->n_nodes; k++)
			ck_assert_uint_gt(a->nodes[k].off, per_node / 2);
		swl_analysis_free(a);
	}
	free(r.s);
}
END_TEST

START_TEST(window_swings_same_as_whole)
{
	/* Left-handed novice, a tour player at 1 kHz, a lone wrist. */
	swl_synth_params p[3];
	swl_synth_params_default(&p[0], SWL_SYNTH_NOVICE);
	p[0].handedness = SWL_LEFT_HANDED;
	p[0].swings = 3;
	p[0].seed = 12;
	swl_synth_params_default(&p[1], SWL_SYNTH_TOUR);
	p[1].rate_hz = 1000;
	p[1].swings = 2;
	p[1].seed = 13;
	swl_synth_params_default(&p[2], SWL_SYNTH_MID);
	p[2].swings = 3;
	p[2].seed = 14;
	p[2].n_nodes = 1;
	p[2].placement[0] = SWL_PLACE_LEAD_WRIST;
	for (int i = 0; i < 3; i++) {
		struct synth_run r;
		synth_run(&p[i], &r);
		swl_analysis *a;
		windowed_equals_run(&r, 211, &a);
		ck_assert_int_eq(a->n_swings, truth_swings(&r));
		ck_assert_uint_gt(a->nodes[0].off, 0);
		swl_analysis_free(a);
		free(r.s);
	}
}
END_TEST

/* A live session file declares each node at its first sample: fed so,
 * with the session growing node by node (the thumb first, then the
 * wrist, which takes over as the driver), the windowed analysis finds
 * what the whole run finds. */
START_TEST(window_nodes_declared_at_first_sample)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.swings = 2;
	p.seed = 15;
	p.placement[0] = SWL_PLACE_LEAD_THUMB; /* drives until the wrist comes */
	p.placement[1] = SWL_PLACE_LEAD_WRIST;
	struct synth_run r;
	synth_run(&p, &r);
	swl_analysis *whole;
	ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &whole), 0);
	ck_assert_int_eq(whole->n_swings, truth_swings(&r));
	ck_assert_int_ne(whole->driver, 0);
	swl_session grown = r.session;
	grown.n_nodes = 0;
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_begin(&grown, NULL, 0, &a), 0);
	ck_assert_int_eq(a->driver, -1);
	for (size_t i = 0; i < r.n; i++) {
		int k = swl_session_node_index(&r.session, r.s[i].node);
		ck_assert_int_ge(k, 0);
		if (k >= grown.n_nodes) {
			ck_assert_int_eq(k, grown.n_nodes);
			grown.n_nodes = k + 1;
			ck_assert_int_eq(swl_analysis_add_session(a, &grown), 0);
		}
		ck_assert_int_eq(swl_analysis_add(a, k, &r.s[i], 1), 0);
		if (i % 500 == 499)
			ck_assert_int_eq(swl_analysis_flush(a), 0);
	}
	ck_assert_int_eq(swl_analysis_end(a, &r.session, (long)r.n), 0);
	ck_assert_int_eq(a->driver, whole->driver);
	assert_same_analysis(a, whole);
	swl_analysis_free(a);
	swl_analysis_free(whole);
	free(r.s);
}
END_TEST

START_TEST(window_folds_a_long_address)
{
	/* 40 s still at address and a 20 s finish hold: the window keeps
	 * about max_backswing_s + 5 s of the stillness (its older samples
	 * summed for the rest bias), not all of it, and every number is the
	 * whole run's. */
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.swings = 2;
	p.seed = 21;
	p.address_s = 40.0;
	p.finish_hold_s = 20.0;
	struct synth_run r;
	synth_run(&p, &r);
	swl_analysis *a;
	size_t held = windowed_equals_run(&r, 157, &a);
	double rate = r.session.rate_hz;
	printf("# window over a 40 s address: a track held at most %zu samples (%.1f s)\n", held, (double)held / rate);
	ck_assert_int_eq(a->n_swings, 2);
	ck_assert_msg((double)held < 20.0 * rate, "a track held %zu samples", held);
	/* The first address is longer than what a track held. */
	ck_assert_double_gt(a->swings[0].ev.takeaway - a->swings[0].ev.address, (double)held / rate + 5.0);
	swl_analysis_free(a);
	free(r.s);
}
END_TEST

START_TEST(window_keeps_gait_tracks_whole)
{
	/* Walking with a wrist node: the leg's nodes stay whole (the gait is
	 * not streamed), the wrist's is a window, and the strides are the
	 * whole run's. */
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_WALK);
	p.duration_s = 20;
	p.seed = 17;
	struct synth_run r;
	synth_run(&p, &r);
	/* The walk has legs only: a copy of the foot's samples becomes a
	 * lead wrist node. */
	int foot = swl_session_find_placement(&r.session, SWL_PLACE_TRAIL_FOOT);
	ck_assert_int_ge(foot, 0);
	swl_node_info wi = r.session.nodes[foot];
	wi.id = 40;
	wi.placement = SWL_PLACE_LEAD_WRIST;
	ck_assert_int_ge(swl_session_set_node(&r.session, &wi), 0);
	swl_sample *s2 = malloc(2 * r.n * sizeof *s2);
	ck_assert_ptr_nonnull(s2);
	size_t n2 = 0;
	for (size_t i = 0; i < r.n; i++) {
		s2[n2++] = r.s[i];
		if (r.s[i].node == r.session.nodes[foot].id) {
			s2[n2] = r.s[i];
			s2[n2++].node = 40;
		}
	}
	free(r.s);
	r.s = s2;
	r.n = n2;
	swl_analysis *a;
	windowed_equals_run(&r, 500, &a);
	ck_assert_int_ge(a->n_legs, 1);
	ck_assert_int_ge(a->legs[0].n_strides, 5);
	const int legs[] = {SWL_PLACE_TRAIL_THIGH, SWL_PLACE_TRAIL_SHANK, SWL_PLACE_TRAIL_FOOT};
	for (int j = 0; j < 3; j++) {
		int k = swl_session_find_placement(&a->session, legs[j]);
		ck_assert_int_ge(k, 0);
		ck_assert_uint_eq(a->nodes[k].off, 0);
	}
	int w = swl_session_find_placement(&a->session, SWL_PLACE_LEAD_WRIST);
	ck_assert_int_ge(w, 0);
	ck_assert_uint_gt(a->nodes[w].off, 1000);
	swl_analysis_free(a);
	free(r.s);
}
END_TEST

/* What the live feed's callbacks were told, in order. */
#define LOG_MAX 512
struct event_log {
	int n;
	struct {
		char kind;           /* 'p' phase, 'c' calibrated, 's' swing */
		int type;            /* the phase event's */
		double t;
	} e[LOG_MAX];
	int n_swings;
	swl_swing_metrics m[16];
};

static void log_phase(void *user, const swl_phase_event *ev)
{
	struct event_log *l = user;
	ck_assert_int_lt(l->n, LOG_MAX);
	l->e[l->n].kind = 'p';
	l->e[l->n].type = ev->type;
	l->e[l->n++].t = ev->t;
}

static void log_calibrated(void *user, double t)
{
	struct event_log *l = user;
	ck_assert_int_lt(l->n, LOG_MAX);
	l->e[l->n].kind = 'c';
	l->e[l->n].type = -1;
	l->e[l->n++].t = t;
}

static void log_swing(void *user, const swl_swing_metrics *m)
{
	struct event_log *l = user;
	ck_assert_int_lt(l->n, LOG_MAX);
	ck_assert_int_lt(l->n_swings, 16);
	memcpy(&l->m[l->n_swings++], m, sizeof *m);
	l->e[l->n].kind = 's';
	l->e[l->n].type = -1;
	l->e[l->n++].t = m->ev.impact;
}

/* The live use: a multi-node session fed one sample at a time
 * (swl_analysis_feed) tells each swing's events in their order, zeroes
 * the joints right after each address, and passes each swing's metrics
 * to the callback once, as swl_analysis_run finds them on the same
 * samples; the accessors give the newest orientations. */
START_TEST(live_feed_callbacks_match_run)
{
	swl_synth_params p;
	swl_synth_params_default(&p, SWL_SYNTH_MID);
	p.swings = 3;
	p.seed = 31;
	struct synth_run r;
	synth_run(&p, &r);
	swl_analysis *whole;
	ck_assert_int_eq(swl_analysis_run(&r.session, r.s, r.n, NULL, &whole), 0);
	ck_assert_int_eq(whole->n_swings, truth_swings(&r));
	static struct event_log log;
	memset(&log, 0, sizeof log);
	swl_analysis_events ev = {.user = &log, .phase = log_phase, .calibrated = log_calibrated, .swing = log_swing};
	swl_analysis_opts o;
	swl_analysis_opts_default(&o);
	o.events = &ev;
	swl_analysis *a;
	ck_assert_int_eq(swl_analysis_begin(&r.session, &o, 0, &a), 0);
	int joints_seen = 0;
	for (size_t i = 0; i < r.n; i++) {
		int k = swl_session_node_index(&r.session, r.s[i].node);
		ck_assert_int_eq(swl_analysis_feed(a, k, &r.s[i]), 0);
		swl_quat q;
		int field;
		ck_assert_int_eq(swl_analysis_node_state(a, k, &q, &field), 1);
		ck_assert(memcmp(&q, &a->nodes[k].q[a->nodes[k].n - 1], sizeof q) == 0);
		if (i % 997 == 0) {
			swl_analysis_joint jt[SWL_JOINT_KIND_COUNT];
			joints_seen |= swl_analysis_joints(a, jt, SWL_JOINT_KIND_COUNT) > 0;
		}
	}
	/* The wrist (lead wrist and thumb), zeroed at the last address. */
	swl_analysis_joint jt[SWL_JOINT_KIND_COUNT];
	ck_assert_int_gt(swl_analysis_joints(a, jt, SWL_JOINT_KIND_COUNT), 0);
	ck_assert_int_eq(jt[0].calibrated, 1);
	/* Every swing is told before the end (the feed flushes itself). */
	ck_assert_int_eq(log.n_swings, whole->n_swings);
	ck_assert_int_eq(swl_analysis_end(a, &r.session, (long)r.n), 0);
	ck_assert_int_eq(log.n_swings, whole->n_swings);
	assert_same_analysis(a, whole);
	for (int i = 0; i < whole->n_swings; i++)
		assert_same_swing(&log.m[i], &whole->swings[i], i);
	/* Per swing: address, calibrated at once at its time, takeaway, top,
	 * impact, finish, the swing event (a later address may come first
	 * when the golfer addresses again); its metrics after its swing
	 * event, in between the next swing's events. */
	static const int order[] = {SWL_EVENT_ADDRESS, -1, SWL_EVENT_TAKEAWAY, SWL_EVENT_TOP,
				    SWL_EVENT_IMPACT, SWL_EVENT_FINISH, SWL_EVENT_SWING};
	int seq[LOG_MAX], ns = 0, sw = 0, told = 0;
	for (int i = 0; i < log.n; i++) {
		if (log.e[i].kind != 's') {
			seq[ns++] = i;
			if (log.e[i].kind == 'p' && log.e[i].type == SWL_EVENT_SWING)
				sw++;
			continue;
		}
		ck_assert_int_lt(told, sw);
		ck_assert(same(log.e[i].t, whole->swings[told].ev.impact));
		told++;
	}
	for (int i = 0, swings = 0; i < ns; i++) {
		if (log.e[seq[i]].kind != 'p' || log.e[seq[i]].type != SWL_EVENT_SWING)
			continue;
		ck_assert_int_ge(i, 6);
		for (int j = 0; j < 7; j++) {
			int at = seq[i - 6 + j];
			int want = order[j] < 0 ? 'c' : 'p';
			ck_assert_int_eq(log.e[at].kind, want);
			if (order[j] >= 0)
				ck_assert_int_eq(log.e[at].type, order[j]);
			if (j > 0)
				ck_assert(log.e[at].t >= log.e[seq[i - 6 + j - 1]].t);
		}
		ck_assert(log.e[seq[i - 5]].t == log.e[seq[i - 6]].t);
		ck_assert(same(log.e[seq[i - 2]].t, whole->swings[swings++].ev.impact));
	}
	ck_assert_int_eq(sw, whole->n_swings);
	ck_assert_int_eq(told, whole->n_swings);
	ck_assert(joints_seen);
	swl_analysis_free(a);
	swl_analysis_free(whole);
	free(r.s);
}
END_TEST

static Suite *analysis_suite(void)
{
	Suite *s = suite_create("analysis");
	TCase *tp = tcase_create("phase");
	tcase_add_test(tp, detector_on_analytic_swing);
	tcase_add_test(tp, detector_rejects_waggles_and_half_swings);
	tcase_add_test(tp, detector_cut_off_swing_is_not_counted);
	tcase_add_test(tp, stats_mean_sd_trend);
	tcase_add_test(tp, turn_is_twist_about_world_z);
	suite_add_tcase(s, tp);
	TCase *ts = tcase_create("synth");
	tcase_set_timeout(ts, 300);
	tcase_add_test(ts, synth_mid_level_driver);
	tcase_add_test(ts, synth_novice_left_handed);
	tcase_add_test(ts, synth_tour_1khz);
	tcase_add_test(ts, synth_wrist_only);
	tcase_add_test(ts, synth_long_session_no_false_swings);
	tcase_add_test(ts, synth_walking_cadence);
	tcase_add_test(ts, synth_hinge_on_truth_orientations);
	tcase_add_test(ts, synth_left_handed_mirrors_right);
	tcase_add_test(ts, detector_decision_latency);
	tcase_add_test(ts, horizon_bounds_every_later_swing);
	tcase_add_test(ts, settle_limit_past_two_seconds_changes_nothing);
	tcase_add_test(ts, window_long_session_same_as_whole);
	tcase_add_test(ts, window_swings_same_as_whole);
	tcase_add_test(ts, window_nodes_declared_at_first_sample);
	tcase_add_test(ts, window_folds_a_long_address);
	tcase_add_test(ts, window_keeps_gait_tracks_whole);
	tcase_add_test(ts, live_feed_callbacks_match_run);
	suite_add_tcase(s, ts);
	return s;
}

SWL_TEST_MAIN(analysis_suite)
