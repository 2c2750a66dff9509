/* SPDX-License-Identifier: MIT */
/* swinglab core: IMU recordings from an optical marker capture
 * (from_markers.h says the model; this file follows its steps). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/rng.h"
#include "core/synth/antialias.h"
#include "core/synth/from_markers.h"
#include "core/synth/synth.h"
#include "core/synth/synth_internal.h"

#define DEG (M_PI / 180.0)
#define FM_RATE_H 0.0005  /* s, half step of the rate's central difference */
#define FM_ACC_H 0.001    /* s, step of the acceleration's second difference */

/* One marker as a natural cubic spline per coordinate over the frames. */
typedef struct fm_track {
	int used;
	double *x[3];   /* smoothed positions, world, m */
	double *m[3];   /* second derivatives at the frames */
} fm_track;

/* End state of a segment, for the settle after the capture. */
typedef struct fm_tail {
	swl_quat q;
	swl_vec3 o, v, w;  /* origin, its velocity (world), body rate */
} fm_tail;

typedef struct fm_node {
	swl_fm_segment seg;
	swl_vec3 offset;   /* sensor position in the segment frame */
	fm_tail tail;
	swl_vec3 gb, ab;   /* bias */
	swl_rng rng;
	swl_antialias_state aw, af, ab_state;
	int started;
} fm_node;

struct swl_fm {
	swl_fm_params p;
	int n_frames, n_points;
	double rate;           /* capture frames per second */
	fm_track *tr;
	int n_nodes;
	fm_node node[SWL_FM_MAX_SEGMENTS];
	swl_session session;
	swl_antialias aa;
	int aa_steps;
	long n_instants, k;
	int j;
	swl_sample buf[SWL_FM_MAX_SEGMENTS];
	swl_quat buf_q[SWL_FM_MAX_SEGMENTS];
	swl_synth_params part;  /* the sensor model's figures (synth_part_read) */
};

void swl_fm_params_default(swl_fm_params *p, double rate_hz)
{
	memset(p, 0, sizeof *p);
	/* The file's axes as they are until the caller says otherwise. */
	p->world_from_file[0] = p->world_from_file[4] = p->world_from_file[8] = 1.0;
	p->max_gap_s = 0.06;
	p->smooth_half_s = 0.022;
	p->lead_s = 1.0;
	p->settle_s = 0.4;
	p->hold_s = 1.0;
	p->rate_hz = rate_hz;
	p->takeaway_m = 0.01;
	/* The synthesizer's part (its defaults), so both make the same node. */
	swl_synth_params sp;
	swl_synth_params_default(&sp, SWL_SYNTH_TOUR);
	p->oversample_hz = sp.oversample_hz;
	p->acc_range_g = sp.acc_range_g;
	p->gyro_range_dps = sp.gyro_range_dps;
	p->gyro_bias_dps = sp.gyro_bias_dps;
	p->gyro_noise_dps_rthz = sp.gyro_noise_dps_rthz;
	p->acc_bias_mps2 = sp.acc_bias_mps2;
	p->acc_noise_ug_rthz = sp.acc_noise_ug_rthz;
	p->mag_noise_ut = sp.mag_noise_ut;
	p->seed = 1;
}

/* ---- trajectories: units, world frame, gaps, smoothing, splines ---------- */

static double units_scale(const char *units)
{
	if (strcmp(units, "mm") == 0)
		return 1e-3;
	if (strcmp(units, "cm") == 0)
		return 1e-2;
	return 1.0;
}

/* Fill the gaps of one coordinate array (valid flags v) that are at most
 * max_gap frames long and have two valid frames on each side: a cubic
 * Hermite through the ends with their velocities, which follows the arc
 * of a turning segment where a straight line would cut its chord. Returns
 * the first frame of a gap that stays open (-1: none) and its length. */
static int fill_gaps(double *x[3], unsigned char *v, int n, int max_gap, int *gap_len)
{
	int open = -1;
	for (int a = 0; a < n;) {
		if (v[a]) {
			a++;
			continue;
		}
		int b = a;
		while (b < n && !v[b])
			b++;
		int len = b - a;
		if (a < 2 || b > n - 2 || len > max_gap || !v[a - 2] || !v[b + 1]) {
			if (open < 0) {
				open = a;
				*gap_len = len;
			}
			a = b;
			continue;
		}
		double h = len + 1.0;
		for (int c = 0; c < 3; c++) {
			double p0 = x[c][a - 1], p1 = x[c][b];
			double m0 = (x[c][a - 1] - x[c][a - 2]) * h, m1 = (x[c][b + 1] - x[c][b]) * h;
			for (int f = a; f < b; f++) {
				double s = (f - a + 1) / h, s2 = s * s, s3 = s2 * s;
				x[c][f] = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
					  (s3 - s2) * m1;
			}
		}
		for (int f = a; f < b; f++)
			v[f] = 1;
		a = b;
	}
	return open;
}

/* Local cubic (Savitzky-Golay) smoothing of half width hw frames, the
 * window shrinking symmetrically near the ends (a shorter fit there, not
 * a padded one). in and out must differ. */
static void smooth_cubic(const double *in, double *out, int n, int hw)
{
	for (int f = 0; f < n; f++) {
		int m = hw;
		if (m > f)
			m = f;
		if (m > n - 1 - f)
			m = n - 1 - f;
		if (m < 2) {
			out[f] = in[f];
			continue;
		}
		double den = (2.0 * m - 1) * (2.0 * m + 1) * (2.0 * m + 3), s = 0;
		for (int i = -m; i <= m; i++)
			s += (3.0 * (3.0 * m * m + 3.0 * m - 1) - 15.0 * i * i) / den * in[f + i];
		out[f] = s;
	}
}

/* Second derivatives of the natural cubic spline through y[0..n) at unit
 * spacing (the Thomas algorithm; work holds n doubles). */
static void spline_fit(const double *y, double *m, double *work, int n)
{
	m[0] = m[n - 1] = 0;
	if (n < 3)
		return;
	/* Rows 1..n-2: m[i-1] + 4 m[i] + m[i+1] = 6 (y[i+1] - 2 y[i] + y[i-1]). */
	work[0] = 0;
	for (int i = 1; i < n - 1; i++) {
		double rhs = 6.0 * (y[i + 1] - 2.0 * y[i] + y[i - 1]);
		double den = 4.0 - work[i - 1];
		work[i] = 1.0 / den;
		m[i] = (rhs - m[i - 1]) / den;
	}
	for (int i = n - 3; i >= 1; i--)
		m[i] -= work[i] * m[i + 1];
}

static double spline_eval(const double *y, const double *m, int n, double u)
{
	if (u <= 0)
		return y[0];
	if (u >= n - 1)
		return y[n - 1];
	int i = (int)u;
	double b = u - i, a = 1.0 - b;
	return a * y[i] + b * y[i + 1] + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) / 6.0;
}

static int track_build(swl_fm *fm, const swl_markers *mk, int k, char *err, size_t errlen)
{
	fm_track *t = &fm->tr[k];
	int n = mk->n_frames;
	double sc = units_scale(mk->units);
	const double *W = fm->p.world_from_file;
	unsigned char *v = malloc((size_t)n);
	double *raw[3], *work = malloc((size_t)n * sizeof *work);
	int rc = v && work ? 0 : SWL_ERR_MEM;
	for (int c = 0; c < 3; c++) {
		raw[c] = malloc((size_t)n * sizeof(double));
		t->x[c] = malloc((size_t)n * sizeof(double));
		t->m[c] = malloc((size_t)n * sizeof(double));
		if (!raw[c] || !t->x[c] || !t->m[c])
			rc = SWL_ERR_MEM;
	}
	t->used = 1;
	for (int f = 0; rc == 0 && f < n; f++) {
		size_t idx = (size_t)f * (size_t)mk->n_points + (size_t)k;
		const double *p = &mk->xyz[3 * idx];
		v[f] = mk->valid[idx] && isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
		for (int c = 0; c < 3; c++)
			raw[c][f] = v[f] ? sc * (W[3 * c] * p[0] + W[3 * c + 1] * p[1] + W[3 * c + 2] * p[2]) : 0.0;
	}
	if (rc == 0) {
		int len = 0, max_gap = (int)floor(fm->p.max_gap_s * mk->rate + 1e-9);
		int open = fill_gaps(raw, v, n, max_gap, &len);
		if (open >= 0) {
			snprintf(err, errlen,
				 "marker %s: missing for %d frames from frame %d (gaps up to %d frames are filled; "
				 "none at the capture's ends)",
				 mk->labels[k] ? mk->labels[k] : "?", len, mk->first_frame + open, max_gap);
			rc = SWL_ERR_DATA;
		}
	}
	int hw = (int)lround(fm->p.smooth_half_s * mk->rate);
	for (int c = 0; rc == 0 && c < 3; c++) {
		smooth_cubic(raw[c], t->x[c], n, hw);
		spline_fit(t->x[c], t->m[c], work, n);
	}
	for (int c = 0; c < 3; c++)
		free(raw[c]);
	free(v);
	free(work);
	return rc;
}

/* ---- poses ------------------------------------------------------------------ */

/* Point position at capture time tc (s from the first frame). */
static swl_vec3 point_capture(const swl_fm *fm, const swl_fm_point *pt, double tc)
{
	double u = tc * fm->rate, s[3] = {0, 0, 0};
	for (int i = 0; i < pt->n; i++) {
		const fm_track *t = &fm->tr[pt->idx[i]];
		for (int c = 0; c < 3; c++)
			s[c] += spline_eval(t->x[c], t->m[c], fm->n_frames, u);
	}
	return swl_vec3_scale(swl_vec3_from(s), 1.0 / pt->n);
}

static swl_quat frame_capture(const swl_fm *fm, const swl_fm_segment *sg, double tc, swl_vec3 *o)
{
	*o = point_capture(fm, &sg->origin, tc);
	swl_vec3 x = swl_vec3_normalize(swl_vec3_sub(point_capture(fm, &sg->axis, tc), *o));
	swl_vec3 z;
	if (sg->roll_from > 0) {
		swl_vec3 ro;
		swl_quat rq = frame_capture(fm, &fm->node[sg->roll_from - 1].seg, tc, &ro);
		swl_vec3 rz = swl_quat_rotate(rq, swl_vec3_make(0, 0, 1));
		z = swl_vec3_normalize(swl_vec3_sub(rz, swl_vec3_scale(x, swl_vec3_dot(rz, x))));
	} else {
		swl_vec3 b = swl_vec3_sub(point_capture(fm, &sg->plane, tc), *o);
		z = swl_vec3_normalize(swl_vec3_cross(x, b));
	}
	swl_vec3 y = swl_vec3_cross(z, x);
	double m[9] = {x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z};
	return swl_quat_normalize(swl_quat_from_matrix(m));
}

/* Rotation vector of conj(a) * b, the shorter way round. */
static swl_vec3 quat_delta(swl_quat a, swl_quat b)
{
	swl_quat d = swl_quat_mul(swl_quat_conj(a), b);
	if (d.w < 0)
		d = (swl_quat){-d.w, -d.x, -d.y, -d.z};
	return swl_quat_to_rotvec(d);
}

/* How far (in s of the last speed) the settle carries on after s seconds:
 * the speed falls by a quintic smooth step over tau, so the motion and its
 * acceleration stay continuous and it stops after tau / 2. */
static double settle_travel(double s, double tau)
{
	if (s <= 0)
		return 0;
	if (s >= tau)
		return 0.5 * tau;
	double x = s / tau, x4 = x * x * x * x;
	return s - tau * (2.5 * x4 - 3.0 * x4 * x + x4 * x * x);
}

/* Segment frame and origin of node i at recording time t. */
static swl_quat node_frame(const swl_fm *fm, int i, double t, swl_vec3 *o)
{
	const fm_node *n = &fm->node[i];
	double tc = t - fm->p.lead_s, end = (fm->n_frames - 1) / fm->rate;
	if (tc <= end)
		return frame_capture(fm, &n->seg, tc < 0 ? 0 : tc, o);
	double d = settle_travel(tc - end, fm->p.settle_s);
	*o = swl_vec3_add(n->tail.o, swl_vec3_scale(n->tail.v, d));
	return swl_quat_normalize(swl_quat_mul(n->tail.q, swl_quat_from_rotvec(swl_vec3_scale(n->tail.w, d))));
}

static swl_quat node_pose(const swl_fm *fm, int i, double t, swl_vec3 *pos)
{
	swl_vec3 o;
	swl_quat q = node_frame(fm, i, t, &o);
	*pos = swl_vec3_add(o, swl_quat_rotate(q, fm->node[i].offset));
	return q;
}

void swl_fm_truth(const swl_fm *fm, int i, double t, swl_quat *q, swl_vec3 *pos, swl_vec3 *rate,
		  swl_vec3 *force)
{
	swl_vec3 p0;
	swl_quat q0 = node_pose(fm, i, t, &p0);
	if (q)
		*q = q0;
	if (pos)
		*pos = p0;
	if (rate) {
		swl_vec3 pa, pb;
		swl_quat qa = node_pose(fm, i, t - FM_RATE_H, &pa), qb = node_pose(fm, i, t + FM_RATE_H, &pb);
		*rate = swl_vec3_scale(quat_delta(qa, qb), 0.5 / FM_RATE_H);
	}
	if (force) {
		swl_vec3 pa, pb;
		node_pose(fm, i, t - FM_ACC_H, &pa);
		node_pose(fm, i, t + FM_ACC_H, &pb);
		swl_vec3 a = swl_vec3_scale(swl_vec3_add(swl_vec3_sub(pa, swl_vec3_scale(p0, 2.0)), pb),
					    1.0 / (FM_ACC_H * FM_ACC_H));
		a.z += SWL_GRAVITY; /* a - g with g = (0, 0, -9.81) in ENU */
		*force = swl_quat_rotate_inv(q0, a);
	}
}

swl_vec3 swl_fm_point_at(const swl_fm *fm, const swl_fm_point *pt, double t)
{
	double tc = t - fm->p.lead_s, end = (fm->n_frames - 1) / fm->rate;
	return point_capture(fm, pt, tc < 0 ? 0 : tc > end ? end : tc);
}

double swl_fm_duration(const swl_fm *fm)
{
	return fm->p.lead_s + (fm->n_frames - 1) / fm->rate + fm->p.settle_s + fm->p.hold_s;
}

double swl_fm_capture_start(const swl_fm *fm) { return fm->p.lead_s; }
double swl_fm_capture_end(const swl_fm *fm) { return fm->p.lead_s + (fm->n_frames - 1) / fm->rate; }
const swl_session *swl_fm_session(const swl_fm *fm) { return &fm->session; }
long swl_fm_sample_count(const swl_fm *fm) { return fm->n_instants; }

/* ---- building the model ----------------------------------------------------- */

static int point_ok(const swl_fm_point *pt, int n_points)
{
	if (pt->n < 1 || pt->n > SWL_FM_POINT_MAX)
		return 0;
	for (int i = 0; i < pt->n; i++)
		if (pt->idx[i] < 0 || pt->idx[i] >= n_points)
			return 0;
	return 1;
}

static int mark_used(swl_fm *fm, const swl_fm_point *pt, const swl_markers *mk, char *err, size_t errlen)
{
	for (int i = 0; i < pt->n; i++) {
		int k = pt->idx[i];
		if (fm->tr[k].used)
			continue;
		int rc = track_build(fm, mk, k, err, errlen);
		if (rc < 0)
			return rc;
	}
	return 0;
}

static int check_params(const swl_fm_params *p, const swl_markers *m, int n_segs, char *err, size_t errlen)
{
	const char *bad = NULL;
	if (n_segs < 1 || n_segs > SWL_FM_MAX_SEGMENTS)
		bad = "1..8 segments";
	else if (!(p->rate_hz >= 50 && p->rate_hz <= 2000))
		bad = "rate 50..2000 Hz";
	else if (!(p->oversample_hz >= p->rate_hz && p->oversample_hz <= 100000))
		bad = "oversampling rate at or above the output rate";
	else if (!(p->max_gap_s >= 0 && p->smooth_half_s >= 0 && p->lead_s >= 0 && p->settle_s > 0 && p->hold_s >= 0))
		bad = "gap, smoothing and timeline lengths not negative (settle positive)";
	else if (!(p->acc_range_g > 0 && p->gyro_range_dps > 0 && p->takeaway_m > 0))
		bad = "positive ranges and takeaway distance";
	else if (!(m->rate > 0) || m->n_frames < 8)
		bad = "a capture of at least 8 frames at a known rate";
	if (bad)
		snprintf(err, errlen, "marker model: needs %s", bad);
	return bad ? SWL_ERR_ARG : 0;
}

/* The settle's start: each node's pose, origin velocity and body rate at
 * the last frame (backward differences over 1/rate: the spline's own end
 * is natural, its curvature there says nothing). */
static void node_tail(swl_fm *fm, int i)
{
	fm_node *n = &fm->node[i];
	double end = (fm->n_frames - 1) / fm->rate, h = 1.0 / fm->rate;
	swl_vec3 ob;
	swl_quat qb = frame_capture(fm, &n->seg, end - h, &ob);
	n->tail.q = frame_capture(fm, &n->seg, end, &n->tail.o);
	n->tail.v = swl_vec3_scale(swl_vec3_sub(n->tail.o, ob), 1.0 / h);
	n->tail.w = swl_vec3_scale(quat_delta(qb, n->tail.q), 1.0 / h);
}

static int node_init(swl_fm *fm, int i, const swl_fm_segment *sg)
{
	fm_node *n = &fm->node[i];
	const swl_fm_params *p = &fm->p;
	n->seg = *sg;
	n->offset = swl_vec3_make(0, 0, 0);
	if (sg->has_anchor) {
		swl_vec3 o;
		swl_quat q = frame_capture(fm, sg, 0, &o);
		swl_vec3 a = swl_quat_rotate_inv(q, swl_vec3_sub(point_capture(fm, &sg->anchor, 0), o));
		n->offset = swl_vec3_make(a.x, 0, 0);
	}
	node_tail(fm, i);
	swl_rng_seed(&n->rng, p->seed * 1000003u + (uint64_t)(i + 1) * 7919u);
	double gb = p->gyro_bias_dps * DEG, ab = p->acc_bias_mps2;
	swl_rng *r = &n->rng;
	n->gb = swl_vec3_make(gb * swl_rng_normal(r), gb * swl_rng_normal(r), gb * swl_rng_normal(r));
	n->ab = swl_vec3_make(ab * swl_rng_normal(r), ab * swl_rng_normal(r), ab * swl_rng_normal(r));
	swl_node_info info;
	swl_node_info_default(&info, (uint8_t)(i + 1));
	info.placement = sg->placement;
	info.acc_range_g = p->acc_range_g;
	info.gyro_range_dps = p->gyro_range_dps;
	info.has_mag = 1;
	return swl_session_set_node(&fm->session, &info) < 0 ? SWL_ERR_ARG : 0;
}

int swl_fm_new(const swl_markers *m, const swl_fm_segment *segs, int n_segs, const swl_fm_params *p,
	       swl_fm **out, char *err, size_t errlen)
{
	*out = NULL;
	int rc = check_params(p, m, n_segs, err, errlen);
	if (rc < 0)
		return rc;
	for (int i = 0; i < n_segs; i++)
		if (!point_ok(&segs[i].origin, m->n_points) || !point_ok(&segs[i].axis, m->n_points) ||
		    !point_ok(&segs[i].plane, m->n_points) ||
		    (segs[i].has_anchor && !point_ok(&segs[i].anchor, m->n_points)) || segs[i].roll_from < 0 ||
		    segs[i].roll_from > n_segs || segs[i].roll_from == i + 1 ||
		    (segs[i].roll_from > 0 && segs[segs[i].roll_from - 1].roll_from > 0)) {
			snprintf(err, errlen, "marker model: segment %d: a point needs 1..4 markers of the %d, "
				 "its roll another segment's that has its own", i + 1, m->n_points);
			return SWL_ERR_ARG;
		}
	swl_fm *fm = calloc(1, sizeof *fm);
	if (!fm || !(fm->tr = calloc((size_t)m->n_points, sizeof *fm->tr))) {
		free(fm);
		return SWL_ERR_MEM;
	}
	fm->p = *p;
	/* The synthesizer's part, with this model's figures: bias, noise,
	 * clipping and counts (none with ideal); no scale error, no field
	 * offset, a magnetometer on every node. */
	swl_synth_params_default(&fm->part, SWL_SYNTH_TOUR);
	fm->part.errors = p->ideal ? 0u : SWL_SYNTH_ERR_BIAS | SWL_SYNTH_ERR_NOISE | SWL_SYNTH_ERR_SAT | SWL_SYNTH_ERR_QUANT;
	fm->part.rate_hz = p->rate_hz;
	fm->part.acc_range_g = p->acc_range_g;
	fm->part.gyro_range_dps = p->gyro_range_dps;
	fm->part.gyro_noise_dps_rthz = p->gyro_noise_dps_rthz;
	fm->part.acc_noise_ug_rthz = p->acc_noise_ug_rthz;
	fm->part.mag_noise_ut = p->mag_noise_ut;
	fm->part.has_mag = 1;
	fm->n_frames = m->n_frames;
	fm->n_points = m->n_points;
	fm->rate = m->rate;
	for (int i = 0; rc == 0 && i < n_segs; i++) {
		rc = mark_used(fm, &segs[i].origin, m, err, errlen);
		if (rc == 0)
			rc = mark_used(fm, &segs[i].axis, m, err, errlen);
		if (rc == 0)
			rc = mark_used(fm, &segs[i].plane, m, err, errlen);
		if (rc == 0 && segs[i].has_anchor)
			rc = mark_used(fm, &segs[i].anchor, m, err, errlen);
	}
	swl_session_init(&fm->session);
	fm->session.rate_hz = p->rate_hz;
	fm->n_nodes = n_segs;
	for (int i = 0; i < n_segs; i++)
		fm->node[i].seg = segs[i]; /* all first: a segment may take its roll from a later one */
	for (int i = 0; rc == 0 && i < n_segs; i++)
		rc = node_init(fm, i, &segs[i]);
	if (rc == 0) {
		fm->aa_steps = (int)ceil(p->oversample_hz / p->rate_hz - 1e-9);
		if (swl_antialias_design(&fm->aa, p->rate_hz, fm->aa_steps) < 0)
			rc = SWL_ERR_ARG;
		fm->n_instants = (long)floor(swl_fm_duration(fm) * p->rate_hz + 1e-9) + 1;
	}
	if (rc < 0) {
		swl_fm_free(fm);
		return rc;
	}
	*out = fm;
	return 0;
}

void swl_fm_free(swl_fm *fm)
{
	if (!fm)
		return;
	for (int k = 0; k < fm->n_points; k++)
		for (int c = 0; c < 3; c++) {
			free(fm->tr[k].x[c]);
			free(fm->tr[k].m[c]);
		}
	free(fm->tr);
	free(fm);
}

/* ---- events from the markers -------------------------------------------------- */

#define FM_SCAN_DT 0.0005 /* s, grid of the event searches (refined after) */

/* The line from point a to point b at t, and its rate of turn about n
 * (rad/s: (d x d') . n / |d|^2, d' by a central difference). */
static swl_vec3 line_at(const swl_fm *fm, const swl_fm_point *a, const swl_fm_point *b, double t)
{
	return swl_vec3_sub(swl_fm_point_at(fm, b, t), swl_fm_point_at(fm, a, t));
}

static double line_rate(const swl_fm *fm, const swl_fm_point *a, const swl_fm_point *b, double t, swl_vec3 n)
{
	swl_vec3 d = line_at(fm, a, b, t);
	swl_vec3 dd = swl_vec3_scale(swl_vec3_sub(line_at(fm, a, b, t + FM_RATE_H), line_at(fm, a, b, t - FM_RATE_H)),
				     0.5 / FM_RATE_H);
	return swl_vec3_dot(swl_vec3_cross(d, dd), n) / swl_vec3_dot(d, d);
}

/* Where the line from a to b reverses between t_from and t_to: its
 * backswing plane holds the line at t_from and at its farthest turn from
 * there; the reversal is where its rate of turn in that plane, having
 * passed half its peak, crosses zero (bisected). A line, not a segment's
 * frame: the forearm's roll and the club's twist do not enter, and a
 * turn near 180 deg has no ambiguous axis. */
static double line_reversal(const swl_fm *fm, const swl_fm_point *a, const swl_fm_point *b, double t_from,
			    double t_to)
{
	swl_vec3 d0 = swl_vec3_normalize(line_at(fm, a, b, t_from));
	double far = t_from, best = 2;
	for (double t = t_from; t <= t_to; t += FM_SCAN_DT) {
		double c = swl_vec3_dot(d0, swl_vec3_normalize(line_at(fm, a, b, t)));
		if (c < best)
			best = c, far = t;
	}
	swl_vec3 n = swl_vec3_normalize(swl_vec3_cross(d0, line_at(fm, a, b, far)));
	double peak = 0;
	for (double t = t_from; t <= far; t += FM_SCAN_DT)
		peak = fmax(peak, line_rate(fm, a, b, t, n));
	double t = t_from;
	while (t <= t_to && line_rate(fm, a, b, t, n) < 0.5 * peak)
		t += FM_SCAN_DT;
	while (t <= t_to && line_rate(fm, a, b, t, n) > 0)
		t += FM_SCAN_DT;
	double lo = t - FM_SCAN_DT, hi = t;
	for (int it = 0; it < 30; it++) {
		double mid = 0.5 * (lo + hi);
		if (line_rate(fm, a, b, mid, n) > 0)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

static int point_tracked(const swl_fm *fm, const swl_fm_point *pt)
{
	if (!point_ok(pt, fm->n_points))
		return 0;
	for (int i = 0; i < pt->n; i++)
		if (!fm->tr[pt->idx[i]].used)
			return 0; /* a marker no segment uses has no track */
	return 1;
}

int swl_fm_find_events(const swl_fm *fm, const swl_fm_point *head, const swl_fm_point *shoulder,
		       const swl_fm_point *hand, const swl_fm_point *grip, swl_fm_events *ev)
{
	memset(ev, 0, sizeof *ev);
	if (!point_tracked(fm, head) || !point_tracked(fm, shoulder) || !point_tracked(fm, hand) ||
	    !point_tracked(fm, grip))
		return SWL_ERR_ARG;
	double t0 = swl_fm_capture_start(fm), t1 = swl_fm_capture_end(fm);
	swl_vec3 h0 = swl_fm_point_at(fm, head, t0);
	double t = t0;
	while (t <= t1 && swl_vec3_norm(swl_vec3_sub(swl_fm_point_at(fm, head, t), h0)) < fm->p.takeaway_m)
		t += FM_SCAN_DT;
	if (t > t1)
		return SWL_ERR_DATA;
	double lo = t - FM_SCAN_DT, hi = t;
	for (int it = 0; it < 30; it++) {
		double mid = 0.5 * (lo + hi);
		if (swl_vec3_norm(swl_vec3_sub(swl_fm_point_at(fm, head, mid), h0)) < fm->p.takeaway_m)
			lo = mid;
		else
			hi = mid;
	}
	ev->takeaway = 0.5 * (lo + hi);
	/* Impact: the head's closest return to its address once it has been
	 * well away (half a metre: past any waggle, short of the top). */
	while (t <= t1 && swl_vec3_norm(swl_vec3_sub(swl_fm_point_at(fm, head, t), h0)) < 0.5)
		t += FM_SCAN_DT;
	ev->impact_miss_m = INFINITY;
	for (; t <= t1; t += 0.1 * FM_SCAN_DT) {
		double d = swl_vec3_norm(swl_vec3_sub(swl_fm_point_at(fm, head, t), h0));
		if (d < ev->impact_miss_m)
			ev->impact_miss_m = d, ev->impact = t;
	}
	/* The head must come back to the ball: within 10 cm of it. */
	if (!(ev->impact_miss_m < 0.1))
		return SWL_ERR_DATA;
	ev->top = line_reversal(fm, shoulder, hand, ev->takeaway, ev->impact);
	ev->club_top = line_reversal(fm, grip, head, ev->takeaway, ev->impact);
	ev->finish = t1 + fm->p.settle_s;
	double zmax = -INFINITY;
	for (t = ev->takeaway; t <= ev->impact; t += FM_SCAN_DT) {
		swl_vec3 p = swl_fm_point_at(fm, hand, t);
		if (p.z > zmax)
			zmax = p.z, ev->hand_highest = t;
	}
	return 0;
}

/* ---- the node: anti-alias filter, then the part's errors ---------------------- */

static void node_read(swl_fm *fm, int i, long k, swl_sample *out, swl_quat *truth)
{
	fm_node *n = &fm->node[i];
	const swl_fm_params *p = &fm->p;
	double T = 1.0 / p->rate_hz, tk = (double)k * T;
	/* The synthesizer's field: 49 uT dipping 60 deg, north = +Y. */
	const swl_vec3 field = {0, 49.0 * cos(60 * DEG), -49.0 * sin(60 * DEG)};
	swl_vec3 w = {0, 0, 0}, f = {0, 0, 0}, b = {0, 0, 0};
	for (int j = 1; j <= fm->aa_steps; j++) {
		double tj = tk - T + j * T / fm->aa_steps;
		swl_quat q;
		swl_vec3 wj, fj;
		swl_fm_truth(fm, i, tj, &q, NULL, &wj, &fj);
		swl_vec3 bj = swl_quat_rotate_inv(q, field);
		if (!n->started) {
			swl_antialias_reset(&fm->aa, &n->aw, wj);
			swl_antialias_reset(&fm->aa, &n->af, fj);
			swl_antialias_reset(&fm->aa, &n->ab_state, bj);
			n->started = 1;
		}
		w = swl_antialias_step(&fm->aa, &n->aw, wj);
		f = swl_antialias_step(&fm->aa, &n->af, fj);
		b = swl_antialias_step(&fm->aa, &n->ab_state, bj);
	}
	memset(out, 0, sizeof *out);
	out->t = tk;
	out->node = (uint8_t)(i + 1);
	const synth_part_errors e = {.gb = n->gb, .ab = n->ab};
	synth_part_read(&fm->part, &e, &n->rng, w, f, b, out);
	swl_vec3 pos;
	*truth = node_pose(fm, i, tk, &pos);
}

int swl_fm_next(swl_fm *fm, swl_sample *out, swl_quat *truth)
{
	if (fm->k >= fm->n_instants)
		return 0;
	if (fm->j == 0)
		for (int i = 0; i < fm->n_nodes; i++)
			node_read(fm, i, fm->k, &fm->buf[i], &fm->buf_q[i]);
	*out = fm->buf[fm->j];
	if (truth)
		*truth = fm->buf_q[fm->j];
	if (++fm->j == fm->n_nodes) {
		fm->j = 0;
		fm->k++;
	}
	return 1;
}
