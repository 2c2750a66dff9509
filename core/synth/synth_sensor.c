/* SPDX-License-Identifier: MIT */
/* swinglab core: the synthesizer's sensor: each node's error state, the impact
 * shock, what the part reads through its errors (scale, misalignment,
 * offsets, noise, clipping, counts, jitter, anti-alias filter), and the
 * sample stream. */
#include <config.h>

#include <math.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/rng.h"
#include "core/synth/synth_internal.h"

/* ---- the error state of a node ---------------------------------------------- */

void synth_sensor_init(swl_synth *s, int i)
{
	node_state *n = &s->node[i];
	/* One generator per node, from the seed and the node. */
	const swl_synth_params *p = &s->p;
	swl_rng_seed(&n->rng, p->seed * 1000003u + (uint64_t)(i + 1) * 7919u);
	swl_rng *r = &n->rng;
	swl_vec3 ax = swl_vec3_normalize(swl_vec3_make(swl_rng_normal(r), swl_rng_normal(r), swl_rng_normal(r)));
	swl_vec3 gx = swl_vec3_normalize(swl_vec3_make(swl_rng_normal(r), swl_rng_normal(r), swl_rng_normal(r)));
	n->shock_acc_dir = ax;
	n->shock_gyro_dir = gx;
	double gb = p->gyro_bias_dps * DEG, ab = p->acc_bias_mps2, mb = p->mag_bias_ut;
	n->gb = swl_vec3_make(gb * swl_rng_normal(r), gb * swl_rng_normal(r), gb * swl_rng_normal(r));
	n->ab = swl_vec3_make(ab * swl_rng_normal(r), ab * swl_rng_normal(r), ab * swl_rng_normal(r));
	n->mb = swl_vec3_make(mb * swl_rng_normal(r), mb * swl_rng_normal(r), mb * swl_rng_normal(r));
	for (int m = 0; m < 2; m++) {
		double *M = m ? n->sa : n->sg;
		for (int a = 0; a < 3; a++)
			for (int b = 0; b < 3; b++)
				M[a * 3 + b] = a == b ? 1.0 + p->scale_err * swl_rng_normal(r)
						      : p->misalign_deg * DEG * swl_rng_normal(r);
	}
}


/* ---- the sensor ------------------------------------------------------------------ */

/* Impact shock at time t (accelerometer m/s^2, gyro rad/s along the node's
 * directions): a damped 180 Hz ring for 60 ms after each impact. */
static void shock(const swl_synth *s, const node_state *n, double t, swl_vec3 *acc, swl_vec3 *gyro)
{
	*acc = swl_vec3_make(0, 0, 0);
	*gyro = swl_vec3_make(0, 0, 0);
	if (n->shock_scale <= 0)
		return;
	for (int i = 0; i < s->n_imp; i++) {
		double dt = t - s->impacts[i];
		if (dt < 0 || dt > 0.06)
			continue;
		double env = exp(-dt / 0.006) * sin(2 * M_PI * 180 * dt);
		double a = s->p.shock_g * SWL_GRAVITY * n->shock_scale * env;
		*acc = swl_vec3_add(*acc, swl_vec3_scale(n->shock_acc_dir, a));
		*gyro = swl_vec3_add(*gyro, swl_vec3_scale(n->shock_gyro_dir, 0.15 * s->p.shock_g * n->shock_scale * env));
	}
}

/* Clip to the 16-bit range of the part (counts -32768..32767 of fs/32768,
 * as the node protocol sends them) and flag, then quantise to counts. */
static double apply_axis(double v, double fs, unsigned err, int *sat)
{
	double lsb = fs / 32768.0;
	*sat = 0;
	if (err & SWL_SYNTH_ERR_SAT) {
		if (v >= 32767.0 * lsb) {
			*sat = 1;
			return 32767.0 * lsb;
		}
		if (v <= -32768.0 * lsb) {
			*sat = 1;
			return -32768.0 * lsb;
		}
	}
	if (err & SWL_SYNTH_ERR_QUANT) {
		/* Counts of the part's resolution; beyond its 16 bits only
		 * when clipping is off (then the value is not clipped here
		 * either). */
		double c = nearbyint(v / lsb);
		if (err & SWL_SYNTH_ERR_SAT) {
			if (c > 32767)
				c = 32767;
			if (c < -32768)
				c = -32768;
		}
		return c * lsb;
	}
	return v;
}

static swl_vec3 mat_vec(const double m[9], swl_vec3 v)
{
	return swl_vec3_make(m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
			     m[6] * v.x + m[7] * v.y + m[8] * v.z);
}

/* What a part reads for the true body rate w, specific force f and field
 * b (sensor frame), through its errors as p->errors selects: scale and
 * misalignment (e->sg, e->sa; NULL: none), offsets (e->gb, e->ab, e->mb),
 * white noise (drawn from r: gyroscope, then accelerometer, then
 * magnetometer), clipping and counts. Fills the readings and the
 * saturation and missing-magnetometer flags of *out (which the caller
 * zeroed); the bias random walk is the caller's. The one sensor model of
 * the synthesizer and of the marker capture's nodes (from_markers.c). */
void synth_part_read(const swl_synth_params *p, const synth_part_errors *e, swl_rng *r, swl_vec3 w, swl_vec3 f,
		     swl_vec3 b, swl_sample *out)
{
	unsigned err = p->errors;
	if ((err & SWL_SYNTH_ERR_SCALE) && e->sg && e->sa) {
		w = mat_vec(e->sg, w);
		f = mat_vec(e->sa, f);
	}
	if (err & SWL_SYNTH_ERR_BIAS) {
		w = swl_vec3_add(w, e->gb);
		f = swl_vec3_add(f, e->ab);
		b = swl_vec3_add(b, e->mb);
	}
	if (err & SWL_SYNTH_ERR_NOISE) {
		/* Noise density over the output bandwidth (rate / 2). */
		double bw = sqrt(0.5 * p->rate_hz);
		double sg = p->gyro_noise_dps_rthz * DEG * bw, sa = p->acc_noise_ug_rthz * 1e-6 * SWL_GRAVITY * bw;
		double sm = p->mag_noise_ut;
		w = swl_vec3_add(w, swl_vec3_make(sg * swl_rng_normal(r), sg * swl_rng_normal(r), sg * swl_rng_normal(r)));
		f = swl_vec3_add(f, swl_vec3_make(sa * swl_rng_normal(r), sa * swl_rng_normal(r), sa * swl_rng_normal(r)));
		b = swl_vec3_add(b, swl_vec3_make(sm * swl_rng_normal(r), sm * swl_rng_normal(r), sm * swl_rng_normal(r)));
	}
	double gfs = p->gyro_range_dps * DEG, afs = p->acc_range_g * SWL_GRAVITY;
	double gv[3] = {w.x, w.y, w.z}, av[3] = {f.x, f.y, f.z}, mv[3] = {b.x, b.y, b.z};
	for (int a = 0; a < 3; a++) {
		int sat;
		out->gyro[a] = apply_axis(gv[a], gfs, err, &sat);
		if (sat)
			out->flags |= SWL_FLAG_GYRO_SAT(a);
		out->acc[a] = apply_axis(av[a], afs, err, &sat);
		if (sat)
			out->flags |= SWL_FLAG_ACC_SAT(a);
		/* Magnetometer: +-4915 uT in 0.15 uT counts (AK8963-like). */
		out->mag[a] = apply_axis(mv[a], 0.15 * 32768.0, err, &sat);
	}
	if (!p->has_mag) {
		out->flags |= SWL_FLAG_MAG_MISSING;
		out->mag[0] = out->mag[1] = out->mag[2] = NAN;
	}
}

/* What node n of s reads: its own errors through the part model. */
void synth_sensor_read(const swl_synth *s, const node_state *n, swl_rng *r, swl_vec3 w, swl_vec3 f, swl_vec3 b,
			swl_sample *out)
{
	const synth_part_errors e = {.sg = n->sg, .sa = n->sa, .gb = n->gb, .ab = n->ab, .mb = n->mb};
	synth_part_read(&s->p, &e, r, w, f, b, out);
}

static void make_sample(swl_synth *s, int i, long k, swl_sample *out, swl_quat *truth)
{
	node_state *n = &s->node[i];
	const swl_synth_params *p = &s->p;
	unsigned err = p->errors;
	double T = 1.0 / p->rate_hz;
	double tk = (double)k * T;
	swl_rng *r = &n->rng;
	double tt = tk;
	if (err & SWL_SYNTH_ERR_JITTER)
		tt += p->jitter_us * 1e-6 * swl_rng_normal(r);
	/* The node reads its sensing elements aa_steps times a period, at
	 * the ends of equal sub-periods of (t_k - T, t_k], and its low-pass
	 * (core/antialias.h) runs over all of them; the output is the filter's
	 * value at the last. Without SWL_SYNTH_ANTIALIAS: one reading at t_k. */
	int filtered = (err & SWL_SYNTH_ANTIALIAS) != 0, K = filtered ? s->aa_steps : 1;
	swl_vec3 w = {0, 0, 0}, f = {0, 0, 0}, b = {0, 0, 0};
	for (int j = 0; j < K; j++) {
		double tj = tt - T + (j + 1) * T / K;
		swl_vec3 wj, fj, bj;
		synth_node_truth(s, n, tj, NULL, NULL, &wj, &fj, &bj);
		if (err & SWL_SYNTH_ERR_SHOCK) {
			swl_vec3 sa, sg;
			shock(s, n, tj, &sa, &sg);
			fj = swl_vec3_add(fj, sa);
			wj = swl_vec3_add(wj, sg);
		}
		if (!filtered) {
			w = wj, f = fj, b = bj;
			continue;
		}
		if (!n->aa_started) {
			swl_antialias_reset(&s->aa, &n->aa_w, wj);
			swl_antialias_reset(&s->aa, &n->aa_f, fj);
			swl_antialias_reset(&s->aa, &n->aa_b, bj);
			n->aa_started = 1;
		}
		w = swl_antialias_step(&s->aa, &n->aa_w, wj);
		f = swl_antialias_step(&s->aa, &n->aa_f, fj);
		b = swl_antialias_step(&s->aa, &n->aa_b, bj);
	}

	if (err & SWL_SYNTH_ERR_DRIFT) {
		double sg = p->gyro_drift_dps_rts * DEG * sqrt(T), sa = p->acc_drift_mps2_rts * sqrt(T);
		n->gb = swl_vec3_add(n->gb, swl_vec3_make(sg * swl_rng_normal(r), sg * swl_rng_normal(r), sg * swl_rng_normal(r)));
		n->ab = swl_vec3_add(n->ab, swl_vec3_make(sa * swl_rng_normal(r), sa * swl_rng_normal(r), sa * swl_rng_normal(r)));
	}
	memset(out, 0, sizeof *out);
	out->t = tk;
	out->node = (uint8_t)(i + 1);
	synth_sensor_read(s, n, r, w, f, b, out);
	swl_vec3 pos;
	synth_node_pose(s, n, tk, truth, &pos);
}

int swl_synth_next(swl_synth *s, swl_sample *out, swl_quat *truth)
{
	if (s->k >= s->n_instants)
		return 0;
	if (s->j == 0)
		for (int i = 0; i < s->p.n_nodes; i++)
			make_sample(s, i, s->k, &s->buf[i], &s->buf_q[i]);
	*out = s->buf[s->j];
	if (truth)
		*truth = s->buf_q[s->j];
	if (++s->j == s->p.n_nodes) {
		s->j = 0;
		s->k++;
	}
	return 1;
}
