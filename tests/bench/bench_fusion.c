#include <config.h>

/*
 * bench_fusion: accuracy and speed of core/fusion, printed as markdown.
 *
 *   tests/bench/bench_fusion [--broad DIR] [--golf DIR] [--runs N]
 *                            [--no-speed] [--no-accuracy]
 *
 * Accuracy: BROAD's metric (see SHARED_DATA/broad/README.md) per trial,
 * for core/fusion (9D and 6D, causal, and the offline forward-backward
 * pass) and for a BASELINE in the same run: the standard Madgwick MARG /
 * IMU gradient-descent filter (Madgwick 2010 report, reimplemented below
 * from its published update equations), with one beta for all trials.
 * Golf: RMSE against the .truth quaternions of every recording in DIR
 * (default SRCDIR/recordings) that has one, per node.
 * Speed: ns per update, median of N runs over a BROAD trial.
 */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <stddef.h>

#include "core/fusion.h"
#include "core/quat.h"
#include "core/sample.h"
#include "io/recording.h"

#ifndef SHARED_DATA
#define SHARED_DATA ""
#endif
#ifndef SRCDIR
#define SRCDIR "."
#endif

#define DEG (M_PI / 180.0)

/* ---- baseline: Madgwick's filter ---------------------------------------- */

typedef struct madgwick { double q0, q1, q2, q3, beta, ts; } madgwick;

static void madgwick_imu(madgwick *m, double gx, double gy, double gz, double ax, double ay, double az)
{
	double q0 = m->q0, q1 = m->q1, q2 = m->q2, q3 = m->q3;
	double qd1 = 0.5 * (-q1 * gx - q2 * gy - q3 * gz);
	double qd2 = 0.5 * (q0 * gx + q2 * gz - q3 * gy);
	double qd3 = 0.5 * (q0 * gy - q1 * gz + q3 * gx);
	double qd4 = 0.5 * (q0 * gz + q1 * gy - q2 * gx);
	if (!(ax == 0.0 && ay == 0.0 && az == 0.0)) {
		double r = 1.0 / sqrt(ax * ax + ay * ay + az * az);
		ax *= r; ay *= r; az *= r;
		double _2q0 = 2 * q0, _2q1 = 2 * q1, _2q2 = 2 * q2, _2q3 = 2 * q3;
		double _4q0 = 4 * q0, _4q1 = 4 * q1, _4q2 = 4 * q2, _8q1 = 8 * q1, _8q2 = 8 * q2;
		double q0q0 = q0 * q0, q1q1 = q1 * q1, q2q2 = q2 * q2, q3q3 = q3 * q3;
		double s0 = _4q0 * q2q2 + _2q2 * ax + _4q0 * q1q1 - _2q1 * ay;
		double s1 = _4q1 * q3q3 - _2q3 * ax + 4 * q0q0 * q1 - _2q0 * ay - _4q1 + _8q1 * q1q1 + _8q1 * q2q2 + _4q1 * az;
		double s2 = 4 * q0q0 * q2 + _2q0 * ax + _4q2 * q3q3 - _2q3 * ay - _4q2 + _8q2 * q1q1 + _8q2 * q2q2 + _4q2 * az;
		double s3 = 4 * q1q1 * q3 - _2q1 * ax + 4 * q2q2 * q3 - _2q2 * ay;
		double n = sqrt(s0 * s0 + s1 * s1 + s2 * s2 + s3 * s3);
		if (n > 0) {
			r = 1.0 / n;
			qd1 -= m->beta * s0 * r; qd2 -= m->beta * s1 * r;
			qd3 -= m->beta * s2 * r; qd4 -= m->beta * s3 * r;
		}
	}
	q0 += qd1 * m->ts; q1 += qd2 * m->ts; q2 += qd3 * m->ts; q3 += qd4 * m->ts;
	double r = 1.0 / sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
	m->q0 = q0 * r; m->q1 = q1 * r; m->q2 = q2 * r; m->q3 = q3 * r;
}

static void madgwick_marg(madgwick *m, double gx, double gy, double gz, double ax, double ay, double az,
			  double mx, double my, double mz)
{
	if ((mx == 0.0 && my == 0.0 && mz == 0.0) || (ax == 0.0 && ay == 0.0 && az == 0.0)) {
		madgwick_imu(m, gx, gy, gz, ax, ay, az);
		return;
	}
	double q0 = m->q0, q1 = m->q1, q2 = m->q2, q3 = m->q3;
	double qd1 = 0.5 * (-q1 * gx - q2 * gy - q3 * gz);
	double qd2 = 0.5 * (q0 * gx + q2 * gz - q3 * gy);
	double qd3 = 0.5 * (q0 * gy - q1 * gz + q3 * gx);
	double qd4 = 0.5 * (q0 * gz + q1 * gy - q2 * gx);
	double r = 1.0 / sqrt(ax * ax + ay * ay + az * az);
	ax *= r; ay *= r; az *= r;
	r = 1.0 / sqrt(mx * mx + my * my + mz * mz);
	mx *= r; my *= r; mz *= r;
	double _2q0mx = 2 * q0 * mx, _2q0my = 2 * q0 * my, _2q0mz = 2 * q0 * mz, _2q1mx = 2 * q1 * mx;
	double _2q0 = 2 * q0, _2q1 = 2 * q1, _2q2 = 2 * q2, _2q3 = 2 * q3;
	double _2q0q2 = 2 * q0 * q2, _2q2q3 = 2 * q2 * q3;
	double q0q0 = q0 * q0, q0q1 = q0 * q1, q0q2 = q0 * q2, q0q3 = q0 * q3, q1q1 = q1 * q1;
	double q1q2 = q1 * q2, q1q3 = q1 * q3, q2q2 = q2 * q2, q2q3 = q2 * q3, q3q3 = q3 * q3;
	double hx = mx * q0q0 - _2q0my * q3 + _2q0mz * q2 + mx * q1q1 + _2q1 * my * q2 + _2q1 * mz * q3 - mx * q2q2 - mx * q3q3;
	double hy = _2q0mx * q3 + my * q0q0 - _2q0mz * q1 + _2q1mx * q2 - my * q1q1 + my * q2q2 + _2q2 * mz * q3 - my * q3q3;
	double _2bx = sqrt(hx * hx + hy * hy);
	double _2bz = -_2q0mx * q2 + _2q0my * q1 + mz * q0q0 + _2q1mx * q3 - mz * q1q1 + _2q2 * my * q3 - mz * q2q2 + mz * q3q3;
	double _4bx = 2 * _2bx, _4bz = 2 * _2bz;
	double fx = _2bx * (0.5 - q2q2 - q3q3) + _2bz * (q1q3 - q0q2) - mx;
	double fy = _2bx * (q1q2 - q0q3) + _2bz * (q0q1 + q2q3) - my;
	double fz = _2bx * (q0q2 + q1q3) + _2bz * (0.5 - q1q1 - q2q2) - mz;
	double g1 = 2 * q1q3 - _2q0q2 - ax, g2 = 2 * q0q1 + _2q2q3 - ay, g3 = 1 - 2 * q1q1 - 2 * q2q2 - az;
	double s0 = -_2q2 * g1 + _2q1 * g2 - _2bz * q2 * fx + (-_2bx * q3 + _2bz * q1) * fy + _2bx * q2 * fz;
	double s1 = _2q3 * g1 + _2q0 * g2 - 4 * q1 * g3 + _2bz * q3 * fx + (_2bx * q2 + _2bz * q0) * fy + (_2bx * q3 - _4bz * q1) * fz;
	double s2 = -_2q0 * g1 + _2q3 * g2 - 4 * q2 * g3 + (-_4bx * q2 - _2bz * q0) * fx + (_2bx * q1 + _2bz * q3) * fy + (_2bx * q0 - _4bz * q2) * fz;
	double s3 = _2q1 * g1 + _2q2 * g2 + (-_4bx * q3 + _2bz * q1) * fx + (-_2bx * q0 + _2bz * q2) * fy + _2bx * q1 * fz;
	double n = sqrt(s0 * s0 + s1 * s1 + s2 * s2 + s3 * s3);
	if (n > 0) {
		r = 1.0 / n;
		qd1 -= m->beta * s0 * r; qd2 -= m->beta * s1 * r;
		qd3 -= m->beta * s2 * r; qd4 -= m->beta * s3 * r;
	}
	q0 += qd1 * m->ts; q1 += qd2 * m->ts; q2 += qd3 * m->ts; q3 += qd4 * m->ts;
	r = 1.0 / sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
	m->q0 = q0 * r; m->q1 = q1 * r; m->q2 = q2 * r; m->q3 = q3 * r;
}

/* Madgwick's earth frame has x towards magnetic north, z up (NWU): turn
 * it into ENU by +90 deg about z. */
static swl_quat madgwick_enu(const madgwick *m)
{
	swl_quat q = {m->q0, m->q1, m->q2, m->q3};
	return swl_quat_mul(swl_quat_from_yaw(M_PI / 2), q);
}

/* Start Madgwick from the first sample (gravity + field), not identity,
 * so that its convergence from identity does not count against it. */
static void madgwick_start(madgwick *m, const swl_sample *s, int use_mag)
{
	swl_vec3 up = swl_vec3_normalize(swl_vec3_from(s->acc));
	swl_quat qi = swl_quat_from_two_vectors(up, swl_vec3_make(0, 0, 1)); /* sensor->ENU tilt */
	if (use_mag && !(s->flags & SWL_FLAG_MAG_MISSING)) {
		swl_vec3 me = swl_quat_rotate(qi, swl_vec3_from(s->mag));
		double yaw = atan2(me.x, me.y); /* heading error of the field */
		qi = swl_quat_mul(swl_quat_from_yaw(yaw), qi);
	}
	swl_quat q = swl_quat_mul(swl_quat_from_yaw(-M_PI / 2), qi); /* ENU -> NWU */
	m->q0 = q.w; m->q1 = q.x; m->q2 = q.y; m->q3 = q.z;
}

/* ---- estimators over a whole trial -------------------------------------- */

enum est_kind { EST_OURS, EST_SMOOTH, EST_MADGWICK };

typedef struct est {
	int kind;
	int use_mag;
	double beta;
	const char *label;
	const swl_fusion_params *p; /* NULL: defaults */
} est;

/* --param NAME=VALUE overrides (tuning experiments only; the tables in
 * README use the defaults). */
static int set_param(swl_fusion_params *p, const char *kv)
{
	static const struct { const char *name; size_t off; } tab[] = {
#define P(n) {#n, offsetof(swl_fusion_params, n)}
		P(tau_acc), P(tau_mag), P(bias_sigma_init), P(bias_forget_s), P(bias_clip),
		P(bias_sigma_motion), P(bias_vertical_forget), P(bias_sigma_rest), P(rest_min_s),
		P(rest_tau), P(rest_th_gyr), P(rest_th_acc), P(mag_current_tau), P(mag_ref_tau),
		P(mag_norm_th), P(mag_dip_th), P(mag_new_s), P(mag_new_first_s), P(mag_new_min_gyr),
		P(mag_min_undisturbed_s), P(mag_max_reject_s), P(mag_reject_factor), P(mag_gyr_ref), P(mag_delay_s), P(mag_init_s), P(block_hz), P(sat_fit_s),
		P(sat_max_factor), P(tau_acc_recover), P(recover_s),
#undef P
	};
	const char *eq = strchr(kv, '=');
	if (!eq)
		return -1;
	for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++)
		if (strlen(tab[i].name) == (size_t)(eq - kv) && !strncmp(kv, tab[i].name, eq - kv)) {
			*(double *)(void *)((char *)p + tab[i].off) = atof(eq + 1);
			return 0;
		}
	return -1;
}

/* Run an estimator over one node's samples; q[i] for s[i]. */
static int run_est(const est *e, const swl_session *ses, const swl_sample *s, size_t n, swl_quat *q)
{
	double rate = ses->rate_hz > 0 ? ses->rate_hz : 100.0;
	double range = ses->n_nodes > 0 ? ses->nodes[0].gyro_range_dps : 2000.0;
	swl_fusion_params p;
	swl_fusion_params_default(&p);
	if (e->p)
		p = *e->p;
	p.use_mag = e->use_mag;
	if (e->kind == EST_SMOOTH)
		return swl_fusion_smooth(&p, rate, range, s, n, q, NULL);
	if (e->kind == EST_OURS) {
		swl_fusion *f = NULL;
		int rc = swl_fusion_new(&p, rate, range, &f);
		if (rc)
			return rc;
		for (size_t i = 0; i < n; i++) {
			swl_fusion_update(f, &s[i]);
			q[i] = swl_fusion_get_quat(f);
		}
		swl_fusion_free(f);
		return 0;
	}
	madgwick m = {1, 0, 0, 0, e->beta, 1.0 / rate};
	int started = 0;
	swl_quat last = SWL_QUAT_IDENTITY;
	for (size_t i = 0; i < n; i++) {
		const swl_sample *x = &s[i];
		if (!(x->flags & (SWL_FLAG_ACC_MISSING | SWL_FLAG_GYRO_MISSING))) {
			if (!started) {
				madgwick_start(&m, x, e->use_mag);
				started = 1;
			}
			int mag = e->use_mag && !(x->flags & SWL_FLAG_MAG_MISSING);
			if (mag)
				madgwick_marg(&m, x->gyro[0], x->gyro[1], x->gyro[2], x->acc[0], x->acc[1],
					      x->acc[2], x->mag[0], x->mag[1], x->mag[2]);
			else
				madgwick_imu(&m, x->gyro[0], x->gyro[1], x->gyro[2], x->acc[0], x->acc[1], x->acc[2]);
			last = madgwick_enu(&m);
		}
		q[i] = last;
	}
	return 0;
}

/* ---- BROAD's metric ------------------------------------------------------ */

typedef struct errs { double total, heading, incl; long n; } errs;

/* RMS errors over mask (NULL: all) where the reference is known; with
 * remove_heading, one constant heading offset (circular mean) first. */
static errs broad_metric(const swl_quat *est_q, const double (*ref)[4], const double *mask, size_t n,
			 int remove_heading)
{
	errs r = {0, 0, 0, 0};
	swl_quat off = SWL_QUAT_IDENTITY;
	if (remove_heading) {
		double c = 0, sn = 0;
		for (size_t i = 0; i < n; i++) {
			if ((mask && mask[i] != 1.0) || isnan(ref[i][0]))
				continue;
			swl_quat qr = {ref[i][0], ref[i][1], ref[i][2], ref[i][3]};
			swl_quat e = swl_quat_mul(est_q[i], swl_quat_conj(qr));
			double yaw = 2.0 * atan2(e.z, e.w);
			c += cos(yaw);
			sn += sin(yaw);
		}
		off = swl_quat_from_yaw(-atan2(sn, c));
		if (getenv("BENCH_DIAG"))
			fprintf(stderr, "heading offset %.2f deg\n", atan2(sn, c) / DEG);
	}
	double st = 0, sh = 0, si = 0;
	for (size_t i = 0; i < n; i++) {
		if ((mask && mask[i] != 1.0) || isnan(ref[i][0]))
			continue;
		swl_quat qr = {ref[i][0], ref[i][1], ref[i][2], ref[i][3]};
		swl_quat e = swl_quat_mul(swl_quat_mul(off, est_q[i]), swl_quat_conj(qr));
		double aw = fabs(e.w);
		if (aw > 1.0)
			aw = 1.0;
		double t = 2.0 * acos(aw);
		double h = 2.0 * atan(fabs(e.z / e.w));
		double v = sqrt(e.w * e.w + e.z * e.z);
		if (v > 1.0)
			v = 1.0;
		double in = 2.0 * acos(v);
		st += t * t;
		sh += h * h;
		si += in * in;
		r.n++;
	}
	if (r.n > 0) {
		r.total = sqrt(st / r.n) / DEG;
		r.heading = sqrt(sh / r.n) / DEG;
		r.incl = sqrt(si / r.n) / DEG;
	}
	return r;
}

static const char *broad_trials[] = {
	"01_undisturbed_slow_rotation_A", "06_undisturbed_fast_rotation_A",
	"10_undisturbed_slow_translation_A", "15_undisturbed_fast_translation_A",
	"24_disturbed_tapping_A", "30_disturbed_stationary_magnet_C",
};
#define N_TRIALS 6
#define N_UNDIST 4

typedef struct trial {
	recording *rec;
	truth *tr;
} trial;

static int load_trial(const char *dir, const char *name, trial *t)
{
	char path[1200], err[512];
	snprintf(path, sizeof path, "%s/%s.swrec", dir, name);
	if (recording_load(path, &t->rec, err, sizeof err) != 0) {
		fprintf(stderr, "bench_fusion: %s\n", err);
		return -1;
	}
	snprintf(path, sizeof path, "%s/%s.truth", dir, name);
	if (truth_load(path, &t->tr, err, sizeof err) != 0) {
		fprintf(stderr, "bench_fusion: %s\n", err);
		recording_free(t->rec);
		return -1;
	}
	if (t->tr->n != t->rec->n_samples) {
		fprintf(stderr, "bench_fusion: %s: %zu truth rows for %zu samples\n", name, t->tr->n,
			t->rec->n_samples);
		recording_free(t->rec);
		truth_free(t->tr);
		return -1;
	}
	return 0;
}

static void broad_table(trial *tri, int nt, const est *ests, int ne, int six_d)
{
	printf("\n### BROAD, %s: RMSE in deg over movement samples (total / heading / inclination)\n\n",
	       six_d ? "6D (no magnetometer; one constant heading offset removed)" : "9D");
	printf("| trial |");
	for (int e = 0; e < ne; e++)
		printf(" %s |", ests[e].label);
	printf("\n|---|");
	for (int e = 0; e < ne; e++)
		printf("---|");
	printf("\n");
	double mean[16] = {0}, mean_all[16] = {0};
	for (int k = 0; k < nt; k++) {
		size_t n = tri[k].rec->n_samples;
		swl_quat *q = malloc(n * sizeof *q);
		if (!q)
			exit(1);
		printf("| %s |", broad_trials[k]);
		for (int e = 0; e < ne; e++) {
			run_est(&ests[e], &tri[k].rec->session, tri[k].rec->samples, n, q);
			errs r = broad_metric(q, tri[k].tr->q, tri[k].tr->movement, n, six_d || getenv("BENCH_DIAG"));
			printf(" %.2f / %.2f / %.2f |", r.total, r.heading, r.incl);
			if (k < N_UNDIST)
				mean[e] += r.total / N_UNDIST;
			mean_all[e] += r.total / nt;
		}
		printf("\n");
		free(q);
	}
	printf("| **mean total, undisturbed (01-15)** |");
	for (int e = 0; e < ne; e++)
		printf(" **%.2f** |", mean[e]);
	printf("\n| mean total, all six |");
	for (int e = 0; e < ne; e++)
		printf(" %.2f |", mean_all[e]);
	printf("\n");
}

/* ---- speed ----------------------------------------------------------------- */

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); /* CPU time: less noise on a shared machine */
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static volatile double sink;

/* ns per update of one estimator over samples s, median of runs. */
static double time_est(const est *e, const swl_session *ses, const swl_sample *s, size_t n, int runs)
{
	double t[64];
	if (runs > 64)
		runs = 64;
	double rate = ses->rate_hz, range = ses->nodes[0].gyro_range_dps;
	for (int r = 0; r < runs; r++) {
		double acc = 0.0, t0 = 0, t1 = 0;
		if (e->kind == EST_OURS) {
			swl_fusion_params p;
			swl_fusion_params_default(&p);
			p.use_mag = e->use_mag;
			swl_fusion *f = NULL;
			swl_fusion_new(&p, rate, range, &f);
			t0 = now_s();
			for (size_t i = 0; i < n; i++) {
				swl_fusion_update(f, &s[i]);
				acc += swl_fusion_get_quat(f).x;
			}
			t1 = now_s();
			swl_fusion_free(f);
		} else {
			madgwick m = {1, 0, 0, 0, e->beta, 1.0 / rate};
			t0 = now_s();
			for (size_t i = 0; i < n; i++) {
				const swl_sample *x = &s[i];
				if (e->use_mag)
					madgwick_marg(&m, x->gyro[0], x->gyro[1], x->gyro[2], x->acc[0], x->acc[1],
						      x->acc[2], x->mag[0], x->mag[1], x->mag[2]);
				else
					madgwick_imu(&m, x->gyro[0], x->gyro[1], x->gyro[2], x->acc[0],
						     x->acc[1], x->acc[2]);
				acc += madgwick_enu(&m).x;
			}
			t1 = now_s();
		}
		sink += acc;
		t[r] = (t1 - t0) / (double)n * 1e9;
	}
	qsort(t, runs, sizeof t[0], cmp_d);
	return t[runs / 2];
}

/* Print a trace of one trial (diagnostics): every 0.5 s the heading and
 * inclination error of the causal 9D filter and its flags. */
static void trace_trial(const trial *t)
{
	swl_fusion *f = NULL;
	const swl_session *ses = &t->rec->session;
	swl_fusion_new(NULL, ses->rate_hz, ses->nodes[0].gyro_range_dps, &f);
	long every = (long)(0.5 * ses->rate_hz);
	printf("t_s,head_err_deg,incl_err_deg,mag_dist,rest,movement\n");
	for (size_t i = 0; i < t->rec->n_samples; i++) {
		swl_fusion_update(f, &t->rec->samples[i]);
		if (i % every || isnan(t->tr->q[i][0]))
			continue;
		swl_quat qr = {t->tr->q[i][0], t->tr->q[i][1], t->tr->q[i][2], t->tr->q[i][3]};
		swl_quat e = swl_quat_mul(swl_fusion_get_quat(f), swl_quat_conj(qr));
		double h = 2.0 * atan(e.z / e.w) / DEG;
		double in = 2.0 * acos(fmin(1.0, sqrt(e.w * e.w + e.z * e.z))) / DEG;
		printf("%.1f,%.2f,%.2f,%d,%d,%g\n", t->rec->samples[i].t, h, in, swl_fusion_get_mag_disturbed(f),
		       swl_fusion_get_rest(f), t->tr->movement ? t->tr->movement[i] : 1.0);
	}
	swl_fusion_free(f);
}

/* ---- main ------------------------------------------------------------------ */

static void usage(FILE *fp)
{
	fprintf(fp, "usage: bench_fusion [--broad DIR] [--runs N] [--beta B] [--no-speed] [--no-accuracy]\n"
		    "  --broad DIR   BROAD trials (default " SHARED_DATA "/broad)\n"
		    "  --runs N      timing runs, median reported (default 7)\n"
		    "  --beta B      Madgwick beta of the baseline (default: 0.1 and the best of a scan)\n"
		    "  --param K=V   override a swl_fusion_params field (tuning experiments)\n"
		    "  --quick       only the causal filter (with --param, for tuning)\n"
		    "  --trace K     print a CSV trace of trial K (0-5) instead\n");
}

int main(int argc, char **argv)
{
	char broad_dir[1024];
	snprintf(broad_dir, sizeof broad_dir, "%s/broad", SHARED_DATA);
	int runs = 7, speed = 1, accuracy = 1, trace = -1, quick = 0;
	swl_fusion_params fp;
	swl_fusion_params_default(&fp);
	double beta = -1;
	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--broad") && i + 1 < argc)
			snprintf(broad_dir, sizeof broad_dir, "%s", argv[++i]);
		else if (!strcmp(argv[i], "--runs") && i + 1 < argc)
			runs = atoi(argv[++i]);
		else if (!strcmp(argv[i], "--beta") && i + 1 < argc)
			beta = atof(argv[++i]);
		else if (!strcmp(argv[i], "--param") && i + 1 < argc) {
			if (set_param(&fp, argv[++i]) != 0) {
				fprintf(stderr, "bench_fusion: unknown parameter %s\n", argv[i]);
				return 2;
			}
		} else if (!strcmp(argv[i], "--quick"))
			quick = 1;
		else if (!strcmp(argv[i], "--trace") && i + 1 < argc)
			trace = atoi(argv[++i]);
		else if (!strcmp(argv[i], "--no-speed"))
			speed = 0;
		else if (!strcmp(argv[i], "--no-accuracy"))
			accuracy = 0;
		else if (!strcmp(argv[i], "--help")) {
			usage(stdout);
			return 0;
		} else {
			usage(stderr);
			return 2;
		}
	}
	if (runs < 1)
		runs = 1;
	trial tri[N_TRIALS];
	int nt = 0;
	for (int k = 0; k < N_TRIALS; k++) {
		if (load_trial(broad_dir, broad_trials[k], &tri[k]) != 0)
			break;
		nt++;
	}
	if (nt == 0) {
		fprintf(stderr, "bench_fusion: no BROAD trials in %s\n", broad_dir);
		return 1;
	}
	if (trace >= 0 && trace < nt) {
		trace_trial(&tri[trace]);
		return 0;
	}
	printf("# core/fusion benchmark\n");
	if (accuracy) {
		/* Baseline beta: 0.1 (Madgwick's suggestion) and the best single
		 * value of a scan on the undisturbed trials (9D). */
		double best_beta = 0.1, best = 1e9;
		if (beta > 0 || quick) {
			best_beta = beta;
		} else {
			static const double betas[] = {0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2};
			for (size_t b = 0; b < sizeof betas / sizeof betas[0]; b++) {
				est e = {EST_MADGWICK, 1, betas[b], "", NULL};
				double m = 0;
				for (int k = 0; k < nt && k < N_UNDIST; k++) {
					size_t n = tri[k].rec->n_samples;
					swl_quat *q = malloc(n * sizeof *q);
					run_est(&e, &tri[k].rec->session, tri[k].rec->samples, n, q);
					m += broad_metric(q, tri[k].tr->q, tri[k].tr->movement, n, 0).total;
					free(q);
				}
				if (m < best) {
					best = m;
					best_beta = betas[b];
				}
			}
		}
		char lb1[64], lb2[64];
		snprintf(lb1, sizeof lb1, "BASELINE Madgwick beta 0.1");
		snprintf(lb2, sizeof lb2, "BASELINE Madgwick beta %.3g (best single)", best_beta);
		est e9[] = {
			{EST_OURS, 1, 0, "swinglab fusion (causal)", &fp},
			{EST_SMOOTH, 1, 0, "swinglab forward-backward (offline)", &fp},
			{EST_MADGWICK, 1, 0.1, lb1, NULL},
			{EST_MADGWICK, 1, best_beta, lb2, NULL},
		};
		broad_table(tri, nt, e9, quick ? 1 : 4, 0);
		est e6[] = {
			{EST_OURS, 0, 0, "swinglab fusion 6D (causal)", &fp},
			{EST_SMOOTH, 0, 0, "swinglab forward-backward 6D", &fp},
			{EST_MADGWICK, 0, 0.1, lb1, NULL},
			{EST_MADGWICK, 0, best_beta, lb2, NULL},
		};
		broad_table(tri, nt, e6, quick ? 1 : 4, 1);
		printf("\nLiterature anchors (9D, mean total RMSE of BROAD's undisturbed trials): "
		       "VQF 1.81 deg, Madgwick 3.90 deg.\n");
	}
	if (speed) {
		const trial *t = &tri[nt > 1 ? 1 : 0];
		size_t n = t->rec->n_samples;
		est sp[] = {
			{EST_OURS, 0, 0, "swinglab fusion 6D", NULL},
			{EST_OURS, 1, 0, "swinglab fusion 9D", NULL},
			{EST_MADGWICK, 0, 0.1, "BASELINE Madgwick IMU (6D)", NULL},
			{EST_MADGWICK, 1, 0.1, "BASELINE Madgwick MARG (9D)", NULL},
		};
		printf("\n### Speed: ns per update (median of %d runs over %zu samples of %s)\n\n", runs, n,
		       broad_trials[nt > 1 ? 1 : 0]);
		printf("| filter | ns/update |\n|---|---|\n");
		for (size_t e = 0; e < sizeof sp / sizeof sp[0]; e++)
			printf("| %s | %.0f |\n", sp[e].label, time_est(&sp[e], &t->rec->session, t->rec->samples, n, runs));
	}
	for (int k = 0; k < nt; k++) {
		recording_free(tri[k].rec);
		truth_free(tri[k].tr);
	}
	return 0;
}
